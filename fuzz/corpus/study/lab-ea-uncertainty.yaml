# Monte Carlo study: the 1:1 laboratory rig with its rope EA known only to
# +-20 % (the thesis's Table 6.2 identifies 0.72 to 1.24 MN depending on tension
# and length). How much do the natural frequencies move, and how sure is the
# near resonance of the 2x electrical order with the first elastic mode?
# Run:   liftvib study examples/studies/lab-ea-uncertainty.yaml --out out/ea-study
# Walk-through: docs/study.md.
name: Lab rig - rope EA known to +-20 %
vary:
  rope.axial_stiffness: {lognormal: {mean: 1.0e6, sd: 2.0e5}}
design: lhs
samples: 200
seed: 1
compute: [modes, resonance]
modes: {car_rope: [2.1, 6.6], count: 4}
resonance: {closest_modes: 2}
figures:
  - {histogram: modes.6.6.f2, file: mode2-histogram.png}
  - {histogram: resonance.closest_cruise.2x_electrical.mode_2.separation, file: separation-histogram.png}
  - {x: rope.axial_stiffness, y: resonance.closest_cruise.2x_electrical.mode_2.separation, file: separation-ea.png}
worst: {metric: resonance.closest_cruise.2x_electrical.mode_2.separation, count: 10, smallest: true}
