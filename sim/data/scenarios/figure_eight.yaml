description: "A figure-eight across the view: peak lateral speed U[1.5, 3] m/s, period U[15, 25] s, XY or YZ plane 50/50."
target: figure_eight
parameters:
  speed_min: 1.5
  speed_max: 3.0
  period_min: 15.0
  period_max: 25.0
  plane: either
  forward_speed: 0.3
