# The 2:1 laboratory rig of the reference thesis (chapter 7, Table 7.2).
# Values from docs/model-notes.md section 2 and its errata (section 3).
name: Laboratory rig, 2:1 roping
roping: "2:1"
rope:
  linear_density: 0.095       # kg/m, one rope
  axial_stiffness: 1.0e6      # EA, N (printed as "Pa" in the thesis: it is N)
  length: 23.0                # m, anchor to anchor
car:
  mass: 94                    # kg, suspended frame
  pulley: {radius: 0.08, inertia: 0.0029}
counterweight:
  mass: 94                    # kg
  pulley: {radius: 0.08, inertia: 0.0029}
sheave:
  radius: 0.08                # m
  inertia: 0.3385             # kg m^2
  # Sheave centre above the rope anchors. Hoist lengths: l1 + l2 =
  # (23 - 2 * 0.5) / 2 = 11 m, equal at 5.5 m, as the thesis states.
  height_above_anchors: 0.5
damping:
  # Not given for the 2:1 rig; the same rope as the 1:1 rig, so its modal
  # ratio is assumed. No guide dampers are reported.
  modal_ratio: 0.036
motor:                        # Table 7.2
  pole_pairs: 8
  slots: 48
  resistance: 0.7             # ohm
  inductance_d: 7.16e-3       # H
  inductance_q: 9.86e-3       # H
  # Rated 382.5 rpm, 22.28 A, 293 N m. Table 7.2 also prints a flux of 0.56 Wb,
  # which gives 1.5*8*sqrt(2)*0.56 = 9.5 N m/A, not 13.44 (model-notes s. 3):
  # only the torque constant is given here; the flux is derived from it.
  torque_constant: 13.44      # N m/A
control:                      # as for the 1:1 rig (the thesis gives no gains)
  speed_bandwidth: 5.0
  current_bandwidth: 500.0
  sample_rate: 0
ripple:                       # FEA values of Table 7.2
  - {order: 6,  reference: electrical, per_ampere: 0.0781}  # EM ripple, N m/A
  - {order: 12, reference: electrical, amplitude: 0.1}      # cogging, "below 0.1 N m"
travel:
  from_car_rope: 8.5          # l1, m (car goes up)
  to_car_rope: 2.3            # l1, m
  # Section 7.3 prints 1.4 m/s, but its 15 Hz electrical fundamental with 8 pole
  # pairs, r = 0.08 m and 2:1 roping implies 15 * 2 pi * 0.08 / 8 / 2 = 0.47 m/s
  # (model-notes errata).
  speed: 0.47
  acceleration: 0.5
  jerk: 1.0
  dwell: 0.5
