description: "A smooth random velocity: knots N(0, 1.5) m/s per axis (vertical x 0.3) every 3 s, plus 0.5 m/s forward."
target: smooth_random
parameters:
  speed: 1.5
  knot_dt: 3.0
  vertical_scale: 0.3
  forward_speed: 0.5
  duration: 110.0
