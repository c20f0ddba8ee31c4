name: "mixed: grid with distributions"
installation: lab-machine.yaml
vary:
  sheave.radius: [0.05, 0.065]
  rope.axial_stiffness: {uniform: {low: 8.0e5, high: 1.2e6}}
  car.mass: {normal: {mean: 70.5, sd: 2}}
design: random
samples: 3
seed: 7
compute: [resonance, simulate]
simulate: {model: dpm, modes: 3, rate: 512}
figures:
  - {x: sheave.radius, y: resonance.min_separation, file: a.png}
worst: {metric: resonance.min_separation, count: 2, smallest: true}
