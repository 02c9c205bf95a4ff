include: [skeleton7.yaml, skeleton7.yaml]
run: {duration: 1}
