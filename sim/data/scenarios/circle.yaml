description: "A horizontal circle: speed U[1.5, 3] m/s, radius U[8, 15] m, left or right 50/50."
target: circle
parameters:
  speed_min: 1.5
  speed_max: 3.0
  radius_min: 8.0
  radius_max: 15.0
