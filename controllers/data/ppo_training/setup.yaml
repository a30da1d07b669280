perception: projected
distribution: nominal
max_steps: 500
seed: 0
n_envs: 4
vec_env: subproc
ppo:
  learning_rate: 0.0001
  batch_size: 256
  gae_lambda: 0.95
  n_steps: 1024
  gamma: 0.99
  ent_coef: 0.05
  n_epochs: 10
  clip_range: 0.2
  net_arch:
  - 128
  - 128
env: {}
