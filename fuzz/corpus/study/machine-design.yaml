# Design study: which motor pole count and sheave radius keep the 2x and 6x
# electrical orders of the 1:1 laboratory rig away from its two lowest
# elastic modes over the whole travel? (The thesis's future work: a machine
# whose excitation avoids the natural frequencies.) The car speed stays
# 0.4 m/s, so the shaft turns at v / (2 pi r) and an order k of the electrical
# frequency lies at k p v / (2 pi r).
# Run:   liftvib study examples/studies/machine-design.yaml --out out/machine-study
# Walk-through: docs/study.md.
name: Lab rig machine design - orders 2x and 6x electrical
installation: lab-machine.yaml
vary:
  motor.pole_pairs: {from: 2, to: 12, steps: 11}
  sheave.radius: {from: 0.04, to: 0.12, steps: 9}
compute: [resonance]
# every mode up to 60 Hz: the two lowest elastic modes (9-24 Hz) are always in
resonance: {closest_modes: 2, fmax: 60, points: 400}
figures:
  - {x: motor.pole_pairs, y: sheave.radius, z: resonance.min_separation_cruise, file: separation-cruise.png}
  - {x: motor.pole_pairs, y: sheave.radius, z: resonance.min_separation, file: separation-travel.png}
  - {x: motor.pole_pairs, y: resonance.min_separation_cruise, file: separation-poles.png}
worst: {metric: resonance.min_separation_cruise, count: 10, smallest: true}
