include: [model.yaml]
