perception: projected
distribution: nominal
seed: 2
n_envs: 2
vec_env: dummy
recipe: authors
sb3:
  learning_rate: 0.0003
  batch_size: 64
  gae_lambda: 0.95
  n_steps: 2048
  gamma: 0.99
  ent_coef: 0.0
  n_epochs: 10
  clip_range: 0.2
  net_arch:
  - 128
  - 128
  target_kl: 0.0
  lr_schedule: constant
training:
  max_steps: 1000
  shaping: 2.0
  centring: 0.0
  distance_weight: 12.0
  normalize_observation: false
  normalize_reward: false
  mix: ''
  yz_fraction: 0.5
  jitter_scale: 1.0
  yaw_fraction: 1.0
  desired_distance: 6.0
env: {}
init: docs/results/ppo/ftdw12/s1/policy.pt
init_sha256: 4d2a865dd7f9cf1320d2f684597cdc5166a7cbb631b0fde44fc08da3ed51d306
