description: "Trajectory replay of climb_turn.csv: 2 m/s straight, then a climbing 90 deg left turn on a 20 m radius."
target: replay
parameters:
  path: climb_turn.csv
  start_min: 0.0
  start_max: 5.0
  gain: 1.0
  max_speed: 6.0
