description: "An evasive target, mild: up to 2 m/s and 1 m/s^2, mostly flying away (aggressiveness 0.3)."
target: evasive
parameters:
  max_speed: 2.0
  max_accel: 1.0
  aggressiveness: 0.3
  vertical: 0.2
  switch_min: 6.0
  switch_max: 12.0
