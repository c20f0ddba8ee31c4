time_column: time_ms
time_unit: ms
columns:
  a_car: {column: AccZ, unit: g}
  omega_m: {column: Enc, unit: rpm}
