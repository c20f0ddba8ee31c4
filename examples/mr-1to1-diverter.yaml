# A realistic 1:1 machine-room lift with a diverting pulley: 1000 kg / 13
# persons, 45 m of travel at 1.75 m/s, gearless PMSM on the machine-room
# floor. The diverting (deflector) pulley below the machine sets the distance
# between the car's and the counterweight's rope lines, wider than the
# sheave diameter. Not a measured lift: an illustrative design with every
# assumption stated (catalogue-typical values). Replace values by the data of
# a real installation.
name: Passenger lift 1000 kg, 1:1 over a diverting pulley, 45 m travel, 1.75 m/s
roping: "1:1"
gravity: 9.81
rope:
  # 5 parallel ropes, 10 mm, 8x19 Seale with fibre core: 0.35 kg/m per rope
  # (catalogue value) -> 1.75 kg/m; EA 4.5e6 N per rope as in
  # examples/passenger-1to1.yaml (metallic area from the mass, apparent
  # modulus 1.0e11 Pa) -> 5 * 4.5e6 = 2.25e7 N.
  linear_density: 1.75
  axial_stiffness: 2.25e7
  # Car at the top floor: 3.5 m of car rope, counterweight rope 48.5 m; car at
  # the bottom floor: 48.5 m and 3.5 m, so car_rope + counterweight_rope = 52 m;
  # plus the 0.8 m span to the diverting pulley: 52.8 m (wrap arcs neglected).
  length: 52.8
car:
  # Empty car with sling 1200 kg + two persons of 80 kg (ISO 18738-1).
  mass: 1360
counterweight:
  mass: 1700                # empty car + 50 % of the rated load: 1200 + 0.5 * 1000
sheave:
  radius: 0.2               # D = 400 mm = 40 rope diameters (EN 81-20 minimum D/d)
  # Sheave, rotor and brake of a ~1500 N m gearless machine: assumed 10 kg m^2
  # -> equivalent mass I/r^2 = 250 kg at the rope.
  inertia: 10.0
diverting_pulley:
  radius: 0.2               # m, also D/d = 40 (EN 81-20 applies to every pulley)
  # Cast iron deflector sheave with 5 grooves, about 60 kg: I ~ m r^2 / 2 =
  # 1.2 kg m^2 (I/r^2 = 30 kg at the rope).
  inertia: 1.2
  # Rope lines of car and counterweight about 1.2 m apart, sheave and diverter
  # side by side below the machine: an inclined span of about 0.8 m between
  # the contacts. Only its length enters the axial model.
  span: 0.8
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
  # liftvib identify friction on runs at two speeds. (Before: 800 + 400 kg/s alone, 63 % of the
  # out-of-balance force at rated speed - `check` warns above 50 %.)
  car_guide_friction: 300   # N
  counterweight_guide_friction: 200 # N
  car_guides: 100           # kg/s (175 N at 1.75 m/s)
  counterweight_guides: 50  # kg/s
  sheave: 20                # kg/s at the rim (bearings, seals)
  diverting_pulley: 5       # kg/s at the rim (two rolling bearings)
motor:
  # Gearless PMSM, 20 poles. Rated: unbalanced load torque 0.5 * 1000 * 9.81 *
  # 0.2 = 981 N m plus ~560 N m to accelerate ~3500 kg (rope-equivalent) at
  # 0.8 m/s^2: rated about 1500 N m at 80 A. At 1.75 m/s: 8.75 rad/s (84 rpm),
  # electrical 13.9 Hz.
  pole_pairs: 10
  slots: 60
  resistance: 0.15          # ohm per phase
  inductance_d: 5.0e-3      # H
  inductance_q: 6.0e-3      # H
  # 1500 N m / 80 A. Flux derived: 18.75 / (1.5 * 10 * sqrt(2)) = 0.884 Wb rms.
  torque_constant: 18.75
  dc_link_voltage: 560      # V, 400 V mains rectified
control:
  speed_bandwidth: 8.0      # Hz
  current_bandwidth: 400.0  # Hz
  sample_rate: 8000         # Hz
ripple:
  # Illustrative magnitudes (about 1 % of rated torque for the EM ripple).
  - {order: 6,  reference: electrical, per_ampere: 0.18}  # EM ripple, 14 N m at 80 A
  - {order: 12, reference: electrical, amplitude: 2.0}    # cogging
  - {order: 1,  reference: mechanical, amplitude: 6.0}    # sheave eccentricity / imbalance
  - {order: 2,  reference: electrical, amplitude: 4.0}    # radial force / static eccentricity
travel:                     # full travel upwards, bottom floor -> top floor
  from_car_rope: 48.5
  to_car_rope: 3.5
  speed: 1.75               # m/s
  acceleration: 0.8         # m/s^2
  jerk: 1.2                 # m/s^3
  dwell: 0.5                # s
