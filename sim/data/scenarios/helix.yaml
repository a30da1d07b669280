description: "A climbing helix: speed U[1.5, 3] m/s, radius U[8, 15] m, left or right, climbing U[0.3, 1] m/s."
target: helix
parameters:
  speed_min: 1.5
  speed_max: 3.0
  radius_min: 8.0
  radius_max: 15.0
  climb_min: 0.3
  climb_max: 1.0
