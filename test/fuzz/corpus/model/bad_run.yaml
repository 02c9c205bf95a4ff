include: [skeleton7.yaml]
run: {duration: 2, fall_height: -1}
integrator: {rtol: -1}
