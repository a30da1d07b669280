description: "A straight line away from the chaser: speed U[1, 3] m/s, heading within 30 deg of the view axis, climb within 0.3 m/s."
target: line
parameters:
  speed_min: 1.0
  speed_max: 3.0
  heading_max_deg: 30.0
  climb_max: 0.3
