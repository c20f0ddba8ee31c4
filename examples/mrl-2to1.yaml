# A realistic 2:1 machine-room-less (MRL) lift: 630 kg / 8 persons, 30 m of
# travel at 1.0 m/s, a small gearless PMSM at the top of the shaft, both rope
# anchors at the top as well. Not a measured lift: an illustrative design with
# every assumption stated. Replace values by the data of a real installation.
name: MRL lift 630 kg, 2:1, 30 m travel, 1.0 m/s
roping: "2:1"
gravity: 9.81
rope:
  # 6 parallel ropes, 6.5 mm, 8-strand fibre core. Scaled from the 10 mm rope
  # of passenger-1to1.yaml by (6.5/10)^2 = 0.4225: 0.148 kg/m and
  # EA = 1.90e6 N per rope -> 6 ropes: 0.887 kg/m, EA = 1.14e7 N.
  linear_density: 0.887
  axial_stiffness: 1.14e7
  # Hoist lengths: car at the top floor l1 = 2.5 m (car pulley to anchor),
  # counterweight then at the bottom with l2 = 33.5 m; l1 + l2 = 36 m.
  # Rope = 2 (l1 + l2) + 2 h = 72 + 0.6 = 72.6 m (wrap arcs neglected).
  length: 72.6
car:
  mass: 860                 # empty car 700 kg + two persons (ISO 18738-1 conditions)
  # Two underslung diverter pulleys of D = 300 mm lumped into one: about 25 kg
  # each as solid discs, 0.5 * 25 * 0.15^2 = 0.28 kg m^2 each -> 0.5 kg m^2.
  pulley: {radius: 0.15, inertia: 0.5}
counterweight:
  mass: 1015                # 700 + 0.5 * 630
  pulley: {radius: 0.15, inertia: 0.25}
sheave:
  radius: 0.13              # D = 260 mm = 40 rope diameters
  inertia: 1.2              # kg m^2 incl. rotor and brake: assumed; I/r^2 = 71 kg
  height_above_anchors: 0.3 # m, sheave centre above the rope anchors
damping:                    # assumptions, not measured
  modal_ratio: 0.02
  # Guides: their running resistance is a roughly constant force (Coulomb friction;
  # docs/model-damping.md section 6), not a viscous drag growing with speed. Estimate: the
  # guide normal forces come from the load's eccentricity (EN 81-50 guide-rail calculation:
  # the rated load off centre by 1/8 of the car's depth and width) and the roller preload;
  # rolling friction of rubber-tyred rollers about 0.05-0.08 of the normal force, sliding
  # shoes 0.15-0.2 (roller guide shoe maker's data, e.g. nbfkd.com "Elevator roller guide
  # shoes"). Car: 630 kg x 9.81 x 0.16 m (1/8 of a 1.3 m
  # depth) / 3 m between the guide shoes = 330 N per rail pair: four sliding shoes on
  # lubricated rails (MRL, 1 m/s) x 0.15 plus the travelling cable, 150 N. Counterweight:
  # four sliding shoes, lightly loaded: 100 N.
  # A small viscous part stands for tyre hysteresis or the shoes' oil film. Replace both by
  # liftvib identify friction on runs at two speeds. (Before: 500 + 300 kg/s alone, 53 % of the
  # out-of-balance force at rated speed - `check` warns above 50 %.)
  car_guide_friction: 150   # N
  counterweight_guide_friction: 100 # N
  car_guides: 80            # kg/s (80 N at the car's 1 m/s)
  counterweight_guides: 40  # kg/s
  sheave: 10                # kg/s
motor:
  # Small gearless PMSM, 24 poles. Rope speed 2.0 m/s (2:1) -> 15.4 rad/s
  # (147 rpm), electrical 29.4 Hz. Unbalanced torque 0.5 * 630 * 9.81 / 2 * 0.13
  # = 201 N m, plus acceleration: rated about 350 N m at 20 A.
  pole_pairs: 12
  slots: 36
  resistance: 0.9           # ohm
  inductance_d: 12.0e-3     # H
  inductance_q: 14.0e-3     # H
  torque_constant: 17.5     # N m/A; flux derived: 0.687 Wb rms, 179 V peak back-EMF
  dc_link_voltage: 560      # V
control:
  speed_bandwidth: 10.0     # Hz
  current_bandwidth: 500.0  # Hz
  sample_rate: 10000        # Hz
ripple:                     # illustrative magnitudes; replace by measured or FEA values
  - {order: 6,  reference: electrical, per_ampere: 0.1}  # EM ripple, 2 N m at 20 A
  - {order: 12, reference: electrical, amplitude: 0.5}   # cogging
  - {order: 1,  reference: mechanical, amplitude: 1.5}   # imbalance / eccentricity
  - {order: 2,  reference: electrical, amplitude: 1.0}
travel:                     # full travel upwards: l1 from 32.5 m to 2.5 m
  from_car_rope: 32.5
  to_car_rope: 2.5
  speed: 1.0                # m/s, car
  acceleration: 0.6         # m/s^2
  jerk: 1.0                 # m/s^3
  dwell: 0.5
