# The authors' hyperparameters, 1000-step training episodes, a distance shaping term and
# normalised observations and rewards (VecNormalize).
sb3:
  learning_rate: 3.0e-4
  n_steps: 2048
  batch_size: 64
  ent_coef: 0.0
training:
  max_steps: 1000
  shaping: 0.5
  normalize_observation: true
  normalize_reward: true
