# The 1:1 laboratory rig of the reference thesis (chapters 4-6), the built-in
# default of liftvib: `liftvib check` without a file shows exactly this.
# Values from docs/model-notes.md section 2 (thesis chapters 4-6, Tables 5.1, 6.2).
# A test compares this file with lv_installation_default() field by field:
# change both together.
name: Laboratory rig, 1:1 roping
roping: "1:1"
gravity: 9.81
rope:
  linear_density: 0.095     # kg/m, one rope (thesis ch. 4)
  axial_stiffness: 1.0e6    # EA, N: identified from suspended-mass tests (Table 6.2)
  length: 8.6               # m, car hitch over the sheave to the counterweight hitch
car:
  mass: 70.5                # kg (tests also used 33, 45.5 and 58 kg)
counterweight:
  mass: 33.0                # kg
sheave:
  radius: 0.065             # m
  inertia: 0.3385           # kg m^2, sheave + rotor: I/r^2 = 80.1 kg equivalent mass
damping:
  modal_ratio: 0.036        # all DPM modes (thesis ch. 5, from free-decay tests)
  car_guides: 148           # kg/s, guide dampers c_c
  counterweight_guides: 148 # kg/s, c_w
  sheave: 3.0               # kg/s at the sheave rim, c_sh
motor:                      # FEA parameters of the rig's PMSM (Table 5.1)
  pole_pairs: 6
  slots: 72
  resistance: 0.33          # ohm
  inductance_d: 8.5e-3      # H
  inductance_q: 11.7e-3     # H
  torque_constant: 10.44    # N m/A, used for the torque
  flux_linkage_rms: 0.83    # Wb rms; 1.5*6*sqrt(2)*0.83 = 10.56: agrees within 1.2 %
  dc_link_voltage: 540      # V, not in the thesis: a 400 V mains inverter (interfaces.md)
control:                    # the thesis gives no gains; bandwidths per model-notes s. 4
  speed_bandwidth: 5.0      # Hz
  current_bandwidth: 500.0  # Hz
  sample_rate: 0            # continuous-time controllers
# Torque ripple: the harmonics MEASURED on the rig at constant speed
# (model-notes s. 2), not the FEA constants (EM ripple 0.1354 N m/A at order 6,
# cogging 1.25 N m at order 12): the measured values are what excited the car.
# The measured 3x and 4x electrical components have no amplitude in the text
# and are left out.
ripple:
  - {order: 1,  reference: mechanical, amplitude: 2.0}   # shaft rotation (imbalance)
  - {order: 1,  reference: electrical, amplitude: 0.3}
  - {order: 2,  reference: electrical, amplitude: 3.5}   # radial force
  - {order: 6,  reference: electrical, amplitude: 0.3}
  - {order: 12, reference: electrical, amplitude: 0.5}
travel:                     # car goes up: car rope 6.6 m -> 2.1 m, 4.5 m of travel
  from_car_rope: 6.6        # m
  to_car_rope: 2.1          # m
  speed: 0.4                # m/s, rated rig speed
  acceleration: 0.5         # m/s^2
  jerk: 1.0                 # m/s^3
  dwell: 0.5                # s at rest before the start and after the stop
