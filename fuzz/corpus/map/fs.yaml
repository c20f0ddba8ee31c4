sampling_rate: 16384
columns:
  a_car: "Acc car"
  i_a: {column: Ia, unit: A, scale: -1, offset: 0.02}
