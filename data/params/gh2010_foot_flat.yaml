# GH2010 published gains with the other reading of GH2010's unstated initial trunk angle: 5 deg forward
# lean (theta = -5 deg), which puts the stance foot flat (data/models/skeleton7.yaml).  It walks 20 s
# (1.36 m/s, stride 1.14 s); with the earlier, wrong reading of the stance trunk PD (gated positive and
# on in double support) it fell after 6.2 s.
set:
  initial.q.theta: -0.0872664626
