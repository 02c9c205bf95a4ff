base: model.yaml
set: {run.duration: 1}
