description: "An evasive target, hard: up to 6 m/s and 6 m/s^2, mostly across the line of sight (aggressiveness 1) and up or down (vertical 0.8), flipping side every 1 to 2.5 s."
target: evasive
parameters:
  max_speed: 6.0
  max_accel: 6.0
  aggressiveness: 1.0
  vertical: 0.8
  switch_min: 1.0
  switch_max: 2.5
