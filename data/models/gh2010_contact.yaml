# hillwalk — GH2010 ground contact, a `contact:` fragment (read by contact/contact_load.c,
# hw_contact_from_doc; schema in that file's header comment).
#
# Source of the numbers: Geyer H, Herr H (2010) IEEE TNSRE 18(3):263-273, the published Simulink
# initialisation files as collected in the shared gh2010/README.md: vertical stiffness m·g/0.01
# (78 480 N/m for 80 kg), relaxation speed 0.03 m/s; horizontal stiction stiffness m·g/0.1, relaxation
# speed 0.03 m/s; stiction -> sliding when |F_x| > 0.9 F_y; sliding coefficient 0.8; sliding ->
# stiction below 0.01 m/s.  These are the built-in defaults (scaled by the skeleton's total mass),
# written out here for reference.  Figures only; cite Geyer & Herr 2010.
contact:
  law: gh2010
  gh2010: {v_y: 0.03, v_x: 0.03, mu_stick: 0.9, mu_slide: 0.8, v_stick: 0.01}
  points:
    - {point: heel_l, foot: left}
    - {point: ball_l, foot: left}
    - {point: heel_r, foot: right}
    - {point: ball_r, foot: right}
