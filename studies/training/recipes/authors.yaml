# The authors' released settings: SB3's PPO with these hyperparameters; the paper's training options.
sb3:
  learning_rate: 3.0e-4
  n_steps: 2048
  batch_size: 64
  ent_coef: 0.0
training: {}
