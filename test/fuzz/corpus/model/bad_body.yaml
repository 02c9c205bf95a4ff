bodies: [{name: a, mass: 0, length: -1}]
