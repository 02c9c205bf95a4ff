# The published GH2010 initial state (nms_model_ControlInit.m), written out: the left ball at the
# origin with the left foot flat, which puts the HAT at 5 deg forward lean (theta = -5 deg), and no
# ground sink.  It is data/models/gh2010.yaml's default; this file states it explicitly for tools that
# must start from it whatever the model file's default (bench/bench_gh2010_deviation).  It walks
# 20 s (docs/RESULTS.md, "GH2010 walker").
set:
  initial.q.theta_deg: -5
  run.ground_sink: 0.0
