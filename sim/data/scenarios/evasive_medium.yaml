description: "An evasive target, medium: up to 3 m/s and 2 m/s^2, crossing the line of sight as much as it flies away (aggressiveness 0.6)."
target: evasive
parameters:
  max_speed: 3.0
  max_accel: 2.0
  aggressiveness: 0.6
  vertical: 0.3
  switch_min: 4.0
  switch_max: 9.0
