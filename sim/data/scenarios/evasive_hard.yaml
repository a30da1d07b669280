description: "An evasive target, hard: up to 4 m/s and 3 m/s^2, mostly across the line of sight (aggressiveness 1), flipping side every 3 to 6 s."
target: evasive
parameters:
  max_speed: 4.0
  max_accel: 3.0
  aggressiveness: 1.0
  vertical: 0.4
  switch_min: 3.0
  switch_max: 6.0
