description: "Trajectory replay of weave.csv: 0.8 m/s forward, a 10 m lateral weave every 24 s, 3 m of altitude swing; started 0 to 20 s into it."
target: replay
parameters:
  path: weave.csv
  start_min: 0.0
  start_max: 20.0
  gain: 1.0
  max_speed: 6.0
