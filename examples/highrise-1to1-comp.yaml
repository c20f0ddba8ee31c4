# A realistic high-rise 1:1 lift with compensation ropes: 1600 kg / 21
# persons, 120 m of travel at 5.0 m/s, gearless PMSM in a machine room above
# the shaft. Not a measured lift: an illustrative design with every assumption
# stated (catalogue-typical values), for studies of tall lifts where the
# hoist rope's weight must be compensated. Replace values by the data of a
# real installation.
name: High-rise lift 1600 kg, 1:1 with compensation ropes, 120 m, 5.0 m/s
roping: "1:1"
gravity: 9.81
rope:
  # 8 parallel ropes, 13 mm, 8-strand with steel core (EN 12385-5 class):
  # about 0.60 kg/m per rope (catalogue value) -> 8 * 0.60 = 4.8 kg/m.
  # Stiffness as in examples/passenger-1to1.yaml: metallic area from the mass,
  # A = 0.60 / 7850 = 76e-6 m^2, apparent modulus 1.0e11 Pa once bedded in:
  # EA = 7.6e6 N per rope -> 8 * 7.6e6 = 6.1e7 N.
  # Safety factor: car at the bottom with rated load, (2000 + 1600) * 9.81 +
  # 4.8 * 125 * 9.81 = 41 kN against 8 * ~95 kN minimum breaking load: 18,
  # above the EN 81-20 minimum of 12 for three or more ropes.
  linear_density: 4.8
  axial_stiffness: 6.1e7
  # Car at the top floor: 5 m of car rope, counterweight rope 126 m; car at the
  # bottom floor: 125 m and 6 m. Total 131 m (wrap arc neglected).
  length: 131.0
car:
  # Empty car with sling 2000 kg (a large high-rise car) + two persons of 80 kg:
  # ISO 18738-1 measures ride quality with at most two persons in the car.
  mass: 2160
counterweight:
  mass: 2800                # empty car + 50 % of the rated load: 2000 + 0.5 * 1600
sheave:
  radius: 0.26              # D = 520 mm = 40 rope diameters (EN 81-20 minimum D/d)
  # Sheave, rotor and brake of a ~4000 N m gearless machine: assumed 40 kg m^2
  # -> equivalent mass I/r^2 = 592 kg at the rope.
  inertia: 40.0
compensation:
  # 4 compensation ropes, 18 mm, 6-strand with fibre core: about 1.2 kg/m each
  # (catalogue value) -> 4.8 kg/m, equal to the hoist ropes, so that the rope
  # weight is compensated at every car position.
  # EA: A = 1.2 / 7850 = 153e-6 m^2 with a lower apparent modulus 0.9e11 Pa for
  # 6-strand fibre-core ropes: 1.38e7 N per rope -> 4 * 1.38e7 = 5.5e7 N.
  linear_density: 4.8
  axial_stiffness: 5.5e7
  # The tension pulley's centre about 128 m below the sheave contacts (2.5 m
  # under the car's hitch at the bottom floor): length = 2 * 128 - 131 = 125 m.
  # Spans (length +- (counterweight_rope - car_rope)) / 2: car at the top floor
  # 123 m and 2 m, at the bottom floor 3 m and 122 m; valid car_rope (3, 128) m.
  length: 125.0
  pulley:
    # Tension sheave with its guided frame and tension weights, EN 81-20 5.5.6
    # (rated speed above 3.5 m/s: with an anti-rebound device): assumed 1200 kg,
    # so that each compensation span carries about 5.9 kN at rest.
    mass: 1200
    radius: 0.30            # m, D = 600 mm = 33 compensation-rope diameters
    # Cast iron sheave of about 150 kg: I ~ m r^2 / 2 = 6.75 kg m^2; 6 assumed
    # (I/r^2 = 67 kg).
    inertia: 6.0
damping:                    # assumptions: typical orders of magnitude, not measured
  modal_ratio: 0.02         # steel wire ropes, a few per cent
  # Guides: their running resistance is a roughly constant force (Coulomb friction;
  # docs/model-damping.md section 6), not a viscous drag growing with speed. Estimate: the
  # guide normal forces come from the load's eccentricity (EN 81-50 guide-rail calculation:
  # the rated load off centre by 1/8 of the car's depth and width) and the roller preload;
  # rolling friction of rubber-tyred rollers about 0.05-0.08 of the normal force, sliding
  # shoes 0.15-0.2 (roller guide shoe maker's data, e.g. nbfkd.com "Elevator roller guide
  # shoes"). Car: 1600 kg x 9.81 x 0.25 m (1/8 of a 2 m
  # depth) / 5 m between the guide shoes = 780 N per rail pair, with the preload about 5 kN
  # of normal force on 12 rollers: x 0.07 plus the travelling cable and the compensation
  # ropes' guide, 450 N. Counterweight: roller guides too at 5 m/s, 250 N.
  # A small viscous part stands for tyre hysteresis or the shoes' oil film. Replace both by
  # liftvib identify friction on runs at two speeds. (Before: 1200 + 600 kg/s alone, 143 % of the
  # out-of-balance force at rated speed - `check` warns above 50 %.)
  car_guide_friction: 450   # N
  counterweight_guide_friction: 250 # N
  car_guides: 150           # kg/s (750 N at 5 m/s)
  counterweight_guides: 75  # kg/s
  sheave: 40                # kg/s at the rim (bearings, seals)
  compensation_pulley: 1000 # kg/s, guide shoes of the tension-pulley frame
motor:
  # Gearless PMSM, 24 poles. Rated: unbalanced load torque 0.5 * 1600 * 9.81 *
  # 0.26 = 2040 N m plus ~1600 N m to accelerate ~6200 kg (rope-equivalent) at
  # 1.0 m/s^2: rated about 4000 N m at 200 A. At 5.0 m/s: 19.2 rad/s (184 rpm),
  # electrical 36.7 Hz.
  pole_pairs: 12
  slots: 72
  resistance: 0.05          # ohm per phase
  inductance_d: 1.6e-3      # H
  inductance_q: 2.0e-3      # H
  # 4000 N m / 200 A. Flux derived: 20 / (1.5 * 12 * sqrt(2)) = 0.786 Wb rms,
  # back-EMF 256 V peak per phase at 5 m/s; with the q-axis drop 92 V and R i
  # 10 V about 281 V of the 323 V peak available from the DC link.
  torque_constant: 20.0
  dc_link_voltage: 560      # V, 400 V mains rectified
control:
  speed_bandwidth: 8.0      # Hz
  current_bandwidth: 400.0  # Hz
  sample_rate: 8000         # Hz, PWM-synchronous control (20 x current bandwidth)
ripple:
  # Illustrative magnitudes for a gearless machine of this size (about 1.5 % of
  # rated torque for the EM ripple); replace by measured or FEA values.
  - {order: 6,  reference: electrical, per_ampere: 0.3}   # EM ripple, 60 N m at 200 A
  - {order: 12, reference: electrical, amplitude: 4.0}    # cogging
  - {order: 1,  reference: mechanical, amplitude: 15.0}   # sheave eccentricity / imbalance
  - {order: 2,  reference: electrical, amplitude: 10.0}   # radial force / static eccentricity
travel:                     # full travel upwards, bottom floor -> top floor
  from_car_rope: 125.0
  to_car_rope: 5.0
  speed: 5.0                # m/s
  acceleration: 1.0         # m/s^2
  jerk: 1.5                 # m/s^3
  dwell: 0.5                # s
