# no installation key: the built-in default; a list, a range and a key absent from the base
vary:
  car.mass: [70.5, 90.0]
  travel.speed: {from: 0.3, to: 0.5, steps: 3}
  damping.modal_modes: [2]
compute: [modes]
modes: {car_rope: [2.1], count: 3}
