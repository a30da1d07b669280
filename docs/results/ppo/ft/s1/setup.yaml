perception: yolo_kcf
distribution: nominal
seed: 1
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
  distance_weight: 6.0
  normalize_observation: false
  normalize_reward: false
  mix: ''
  jitter_scale: 1.0
env: {}
init: docs/results/ppo/confirm/ppo_dw6bar_s2_650000/policy.pt
init_sha256: eb913e3ba64e9c171926563d05bca97a3c516eda0d21550fb4a09fdfebd0db66
