# no installation key: the built-in default; nd a key absent from the base
vary:
  car.mmpute: [modes]
modes: {car_rope: [2.1], count:o3}
