# hillwalk — the control of data/studies/endo2012_amputee.yaml (its base: every entry below is a
# difference from it): the same study of the amputee forward walker's prosthesis with its
# artificial gastrocnemius OFF (base params data/params/endo2012_amputee_ag_off.yaml), so the AG
# on / off contrast compares two walkers each tuned for its own condition, not one tuned with the
# AG and run without it.  The free parameters, bounds, starts, objectives, budget and seed are the
# AG-on study's, less the AG spring and the detector's flex_arm and flex_hyst (no clutch engages,
# so none acts).  NOT in the thesis (spec §6.6).  data/studies/endo2012_amputee_spec_ap_ag_off.yaml
# is this study on the spec's reading of the AP reference
# (data/models/endo2012_amputee_walker_spec_ap.yaml).
#
#   nice hillwalk optimize --study data/studies/endo2012_amputee_ag_off.yaml \
#        --out out/endo2012_amputee_ag_off --workers 2
base: endo2012_amputee.yaml
name: endo2012_amputee_ag_off
description: "Endo 2012 Appendix C, forward extension: prosthesis reflex and swing PD, AG off"

params: ../params/endo2012_amputee_ag_off.yaml

remove_parameters:
  - "secs.AG_r.stiffness+prosthesis.params.k_ag"
  - prosthesis.params.flex_arm
  - prosthesis.params.flex_hyst
