# An office lift written from catalogue values: 1:1 roping, machine room above the shaft,
# rated load 1000 kg / 13 persons (ISO 4190-1 office-building series), 45 m of travel
# (about 12 floors of 3.75 m) at 2.5 m/s, gearless PMSM. Not a measured lift: each value
# says where it comes from; replace them by the data of the real installation.
name: Office lift 1000 kg, 1:1, 45 m travel, 2.5 m/s
roping: "1:1"
gravity: 9.81
rope:
  # 5 parallel ropes of 10 mm, 8x19 Seale with fibre core (EN 12385-5 lift rope; the
  # catalogue mass of 10 mm 8-strand fibre-core lift rope is about 0.35 kg/m per rope)
  # -> 5 * 0.35 = 1.75 kg/m. Safety factor: 5 ropes of ~45 kN minimum breaking force
  # against ~1.7 t static load give about 13, above the EN 81-20 minimum of 12 for 5 ropes.
  linear_density: 1.75
  # Metallic area from the mass, 0.35 / 7850 = 44.6e-6 m^2, and an apparent modulus of
  # 1.0e11 Pa (8-strand fibre-core ropes lie around 0.8e11-1.0e11 Pa once bedded in):
  # EA = 4.5e6 N per rope -> 5 * 4.5e6 = 2.25e7 N.
  axial_stiffness: 2.25e7
  # Car at the top floor: 3.5 m of car rope (machine room over the shaft), counterweight
  # rope 49.5 m; car at the bottom floor: 48.5 m and 4.5 m. Total 53 m (wrap arc neglected).
  length: 53.0
car:
  # Car and sling of a 1000 kg office lift about 1200 kg (typical catalogue ratio of car
  # weight to rated load 1.1-1.3) plus two persons of 80 kg (ISO 18738-1 measures with at
  # most two persons in the car).
  mass: 1360
counterweight:
  mass: 1650                # car and sling + 45 % of the rated load: 1200 + 0.45 * 1000
sheave:
  radius: 0.2               # D = 400 mm = 40 rope diameters (EN 81-20 minimum D/d)
  # Sheave, rotor and brake of a ~1500 N m gearless machine: assumed 10 kg m^2 ->
  # equivalent mass I/r^2 = 250 kg at the rope.
  inertia: 10.0
damping:                    # assumptions: typical orders of magnitude, not measured
  modal_ratio: 0.02         # steel wire ropes, a few per cent
  # Guides: their running resistance is a roughly constant force (Coulomb friction;
  # docs/model-damping.md section 6), not a viscous drag growing with speed. Estimate: the
  # guide normal forces come from the load's eccentricity (EN 81-50 guide-rail calculation:
  # the rated load off centre by 1/8 of the car's depth and width) and the roller preload;
  # rolling friction of rubber-tyred rollers about 0.05-0.08 of the normal force, sliding
  # shoes 0.15-0.2 (roller guide shoe maker's data, e.g. nbfkd.com "Elevator roller guide
  # shoes"). Car: 1000 kg x 9.81 x 0.19 m (1/8 of a 1.5 m
  # depth) / 4 m between the guide shoes = 470 N per rail pair, with the preload about
  # 3 kN of normal force on 12 rollers: x 0.07 plus the travelling cable, 300 N. Counterweight:
  # four sliding shoes on lubricated rails, lightly loaded: 200 N.
  # A small viscous part stands for tyre hysteresis or the shoes' oil film. Replace both by
  # liftvib identify friction on runs at two speeds. (Before: 800 + 400 kg/s alone, 105 % of the
  # out-of-balance force at rated speed - `check` warns above 50 %.)
  car_guide_friction: 300   # N
  counterweight_guide_friction: 200 # N
  car_guides: 100           # kg/s (250 N at 2.5 m/s)
  counterweight_guides: 50  # kg/s
  sheave: 20                # kg/s at the rim (bearings, seals)
motor:
  # Gearless PMSM with 20 poles (catalogue gearless machines for 1000 kg at 2.5 m/s:
  # 16-32 poles). Rated: unbalanced torque 0.55 * 1000 * 9.81 * 0.2 = 1080 N m (full car)
  # plus ~480 N m to accelerate ~3000 kg rope-equivalent at 0.8 m/s^2: about 1500 N m at
  # 100 A. At 2.5 m/s: 12.5 rad/s (119 rpm), electrical 19.9 Hz, 6x electrical 119 Hz,
  # 12x electrical 239 Hz.
  pole_pairs: 10
  slots: 60
  resistance: 0.15          # ohm per phase
  inductance_d: 4.5e-3      # H
  inductance_q: 5.5e-3      # H
  torque_constant: 15.0     # N m/A: 1500 N m at 100 A
  dc_link_voltage: 560      # V, 400 V mains rectified
control:
  speed_bandwidth: 8.0      # Hz
  current_bandwidth: 400.0  # Hz
  sample_rate: 8000         # Hz, PWM-synchronous control (20 x current bandwidth)
ripple:
  # Magnitudes of about 1 % of rated torque for the electromagnetic ripple, as published
  # for gearless lift machines; replace by measured or FEA values.
  - {order: 6,  reference: electrical, per_ampere: 0.15}  # EM ripple, 15 N m at 100 A
  - {order: 12, reference: electrical, amplitude: 2.0}    # cogging
  - {order: 1,  reference: mechanical, amplitude: 6.0}    # sheave eccentricity / imbalance
  - {order: 2,  reference: electrical, amplitude: 4.0}    # radial force / static eccentricity
travel:                     # full travel upwards, bottom floor -> top floor
  from_car_rope: 48.5
  to_car_rope: 3.5
  speed: 2.5                # m/s
  acceleration: 0.8         # m/s^2 (office lifts: 0.8-1.0 m/s^2 for comfort)
  jerk: 1.2                 # m/s^3
  dwell: 0.5                # s
