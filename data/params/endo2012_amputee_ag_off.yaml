# hillwalk — the amputee forward walker (data/models/endo2012_amputee_walker.yaml, or its spec
# reading endo2012_amputee_walker_spec_ap.yaml) with its
# artificial gastrocnemius off: the prosthesis never commands the AG clutch (the pilot study's
# "powered ankle, AG off" condition, thesis Appendix C.3, @147800); the controller's machines still
# run.  The base params of data/studies/endo2012_amputee_ag_off.yaml and
# endo2012_amputee_spec_ap_ag_off.yaml.
set:
  prosthesis.params.ag_on: 0
