# A realistic 1:1 passenger lift (machine room above the shaft), 1275 kg /
# 17 persons, 50 m of travel at 2.0 m/s, gearless PMSM. Not a measured lift:
# an illustrative design with every assumption stated, for studies at full
# scale. Replace values by the data of a real installation.
name: Passenger lift 1275 kg, 1:1, 50 m travel, 2.0 m/s
roping: "1:1"
gravity: 9.81
rope:
  # 6 parallel ropes, 10 mm, 8x19 Seale with fibre core (EN 12385-5 class).
  # Mass: about 0.35 kg/m per rope (catalogue value for 10 mm 8-strand lift
  # rope) -> 6 * 0.35 = 2.1 kg/m.
  # Stiffness: metallic area from the mass, A = 0.35 / 7850 = 44.6e-6 m^2
  # (slightly high: the fibre core and the lay add mass), with an apparent rope
  # modulus E = 1.0e11 Pa referred to that area (8-strand fibre-core ropes lie
  # around 0.8e11-1.0e11 Pa once bedded in): EA = 4.5e6 N per rope ->
  # 6 * 4.5e6 = 2.7e7 N. Measure EA on site (liftvib identify ea) when it matters.
  linear_density: 2.1
  axial_stiffness: 2.7e7
  # Car at the top floor: 3.5 m of car rope, counterweight rope 54.5 m;
  # car at the bottom floor: 53.5 m and 4.5 m. Total 58 m (wrap arc neglected).
  length: 58.0
car:
  # Empty car with sling 1400 kg + two persons of 80 kg: ISO 18738-1 measures
  # ride quality with at most two persons in the car.
  mass: 1560
counterweight:
  mass: 2037.5              # empty car + 50 % of the rated load: 1400 + 0.5 * 1275
sheave:
  radius: 0.2               # D = 400 mm = 40 rope diameters (EN 81-20 minimum D/d)
  # Sheave, rotor and brake discs of a ~1800 N m gearless machine: assumed
  # 12 kg m^2 -> equivalent mass I/r^2 = 300 kg at the rope.
  inertia: 12.0
damping:                    # assumptions: typical orders of magnitude, not measured
  modal_ratio: 0.02         # steel wire ropes, a few per cent
  # Guides: the running resistance of guide shoes and rollers is a roughly
  # constant force (Coulomb friction; its stick-slip and velocity dependence on
  # slide guides: Zhang, Li, Meng, J. Phys. Conf. Ser. 96 (2008) 012074).
  # Assumed: 300 N on the car (four roller guides with preloaded rubber tyres
  # and the travelling cable), 200 N on the counterweight (four sliding shoes on
  # lubricated rails) - the "few hundred newtons" of issue 16. Replace by
  # liftvib identify friction on runs at two speeds. The small viscous part
  # stands for the rubber tyres' rolling hysteresis: at 2 m/s it adds 300 N.
  # (Before: 800 and 400 kg/s alone, 2.4 kN of drag at 2 m/s, 51 % of the
  # out-of-balance force - `check` warns above 50 %.)
  car_guide_friction: 300   # N
  counterweight_guide_friction: 200 # N
  car_guides: 100           # kg/s
  counterweight_guides: 50  # kg/s
  sheave: 20                # kg/s at the rim (bearings, seals)
motor:
  # Gearless outer-rotor PMSM, 20 poles. Rated: unbalanced load torque
  # 0.5 * 1275 * 9.81 * 0.2 = 1251 N m plus ~640 N m to accelerate ~4000 kg
  # (rope-equivalent) at 0.8 m/s^2: rated about 1800 N m at 100 A.
  # At 2.0 m/s: 10 rad/s (95.5 rpm), electrical 15.9 Hz.
  pole_pairs: 10
  slots: 60
  resistance: 0.12          # ohm per phase
  inductance_d: 4.0e-3      # H
  inductance_q: 5.0e-3      # H
  # 1800 N m / 100 A. Flux derived: 18 / (1.5 * 10 * sqrt(2)) = 0.849 Wb rms,
  # back-EMF 120 V peak per phase at rated speed.
  torque_constant: 18.0
  dc_link_voltage: 560      # V, 400 V mains rectified (323 V peak phase available)
control:
  speed_bandwidth: 8.0      # Hz
  current_bandwidth: 400.0  # Hz
  sample_rate: 8000         # Hz, PWM-synchronous control (20 x current bandwidth)
ripple:
  # Illustrative magnitudes for a gearless machine of this size (about 1 % of
  # rated torque for the EM ripple); replace by measured or FEA values.
  - {order: 6,  reference: electrical, per_ampere: 0.15}  # EM ripple, 15 N m at 100 A
  - {order: 12, reference: electrical, amplitude: 2.0}    # cogging
  - {order: 1,  reference: mechanical, amplitude: 8.0}    # sheave eccentricity / imbalance
  - {order: 2,  reference: electrical, amplitude: 5.0}    # radial force / static eccentricity
travel:                     # full travel upwards, bottom floor -> top floor
  from_car_rope: 53.5
  to_car_rope: 3.5
  speed: 2.0                # m/s
  acceleration: 0.8         # m/s^2
  jerk: 1.2                 # m/s^3
  dwell: 0.5                # s
