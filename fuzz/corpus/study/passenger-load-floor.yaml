# Design study: the passenger lift (../passenger-1to1.yaml) from empty to full
# car and from four start floors, each travel going up to the top floor.
# Questions: where is the car vibration at constant speed largest, how do the
# natural frequencies move with the load, and how close do the machine orders
# come to the two lowest elastic modes? (The ISO 18738-1 A95 is in the results
# too, but it is empty in most cases: the weighted vibration of this lift stays
# below the 0.005 m/s^2 level a half-period must pass to count; docs/study.md.)
# Run:   liftvib study examples/studies/passenger-load-floor.yaml --out out/passenger-study
# Walk-through: docs/study.md.
name: Passenger lift 1275 kg - car load and start floor
installation: ../passenger-1to1.yaml
vary:
  # empty car with sling 1400 kg to full (+ rated load 1275 kg), 5 steps
  car.mass: {from: 1400, to: 2675, steps: 6}
  # start: bottom floor (car rope 53.5 m), then 11.7 m, 23.3 m and 35 m higher
  travel.from_car_rope: {from: 53.5, to: 18.5, steps: 4}
design: grid
compute: [modes, resonance, simulate]
modes: {car_rope: [3.5, 28.5, 53.5], count: 4}   # top, middle and bottom floor
resonance: {closest_modes: 2}
simulate: {model: lpm, lpm_masses: 1, rate: 2048}
figures:
  - {x: car.mass, y: simulate.car_acceleration_rms, file: accel-load.png}
  - {x: car.mass, y: travel.from_car_rope, z: simulate.car_acceleration_max, file: accel-map.png}
  - {x: car.mass, y: modes.28.5.f2, file: mode2-load.png}
  - {x: car.mass, y: travel.from_car_rope, z: resonance.min_separation_cruise, file: separation-map.png}
worst: {metric: simulate.car_acceleration_max, count: 5}
