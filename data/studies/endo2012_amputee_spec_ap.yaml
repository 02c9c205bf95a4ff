# hillwalk — data/studies/endo2012_amputee.yaml (its base: every entry below is a difference from
# it) on data/models/endo2012_amputee_walker_spec_ap.yaml, the spec's reading of the AP reference:
# NSGA-II over the right leg's prosthesis controller (prosthesis/prosthesis.h) and the AG spring,
# with the AG on, for net metabolic economy (Eq. 3.13) and human-like joint angles (Eq. 3.14) at
# 1.2–1.35 m/s.  This study is NOT in the thesis (spec §6.6: the forward amputee walker is the
# project's extension); the intact leg, the hips and the right knee's other clutches keep the
# Chapter 3 walker's values.
#
#   nice hillwalk optimize --study data/studies/endo2012_amputee_spec_ap.yaml --out out/endo2012_amputee_spec_ap \
#        --workers 2
#
# The bounds are the base's (its notes apply); the reflex starts are this model file's values;
# the detector's hysteresis flex_hyst is not free (the model file's); the AG spring starts at the
# thesis's k_ag 120 N·m/rad (@145362: the walker falls at 2.19 s with it).
base: endo2012_amputee.yaml
name: endo2012_amputee_spec_ap
description: "Endo 2012 Appendix C, forward extension: prosthesis reflex, swing PD and AG spring, AG on"

model: ../models/endo2012_amputee_walker_spec_ap.yaml

remove_parameters: [prosthesis.params.flex_hyst]
parameters:   # the base's, with this model file's starts
  - {name: prosthesis.params.g_f,  start: 1.6775}        # G_F
  - {name: prosthesis.params.g_l,  start: 1.5542}        # G_l
  - {name: prosthesis.params.g_v,  start: 1.6489}        # G_v
  - {name: prosthesis.params.f0,   start: 0.17882}       # F̂0
  - {name: prosthesis.params.l0,   start: 0.97956}       # l̂0
  - {name: prosthesis.params.k_ad, start: 51.107}        # N·m/rad

robust: {trials: 0}   # off: the first choice (the robust choice is not yet run on this walker)
