file: run-07.csv          # optional; relative to the YAML file; then FILE.csv is left out
time_column: Time         # or: sampling_rate: 16384 (Hz), not both
time_unit: ms             # optional, default s
columns:
  a_car:   {column: "Acc car", unit: g}
  a_cw:    {column: Acc2, unit: m/s2, scale: -1}     # sensor mounted upside down
  omega_m: {column: Encoder, unit: rpm}
  i_a:     {column: Ia, unit: A, offset: 0.02}       # SI = unit * scale * (raw - offset)
  i_b: Ib                                            # short form: the column, SI already
  i_c: Ic
