name: ppo_dw6yaw
kind: ppo_recipe
purpose: train from scratch with turns at the full yaw-rate limit
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 700000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=6 --set training.yaw_fraction=1.0 --out runs/ppo_dw6yaw_s{seed}
  --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  training.yaw_fraction: '1.0'
perception: projected
seeds:
  training:
  - 0
  - 1
  - 2
  selection:
  - 10000
  - 10019
  evaluation:
    confirmation:
    - 10100
    - 10199
    case_study:
    - 0
    - 24
selection_rule: episodes kept to the end counted up to 0.6 of the 20 selection episodes (the PID's 12/20), then
  the lowest mean |d - d*|; the earliest of ties
selection:
  bar: 0.6
  episodes: 20
  max_steps: 1000
  distribution: nominal
result:
  runs:
  - seed: 0
    steps: 700416
    wall_min: 68.9
    evaluations: 15
    selected_step: 650000
    kept: 17/20
    mean_abs_error_m: 3.36
  - seed: 1
    steps: 700416
    wall_min: 69.0
    evaluations: 15
    selected_step: 650000
    kept: 12/20
    mean_abs_error_m: 2.95
  - seed: 2
    steps: 700416
    wall_min: 70.0
    evaluations: 15
    selected_step: 500000
    kept: 13/20
    mean_abs_error_m: 2.83
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_dw6yaw_s0
      step: '650000'
      selection_kept: 17/20
      kept: 75/100
      mean_abs_error_m: 3.29
      ships: false
    - run: ppo_dw6yaw_s1
      step: '650000'
      selection_kept: 12/20
      kept: 60/100
      mean_abs_error_m: 3.17
      ships: false
    - run: ppo_dw6yaw_s2
      step: '500000'
      selection_kept: 13/20
      kept: 52/100
      mean_abs_error_m: 2.81
      ships: false
    - run: shipped
      step: 0 (start)
      selection_kept: 12/20
      kept: 67/100
      mean_abs_error_m: 2.62
      ships: true
  case_study:
    seed 0:
      projected nominal: 80/100 kept, median avg distance 8.98 m
      projected low_amp: 100/100 kept, median avg distance 5.73 m
      projected high_amp: 16/100 kept, median avg distance 16.29 m
      full nominal: 21/25 kept, median avg distance 10.60 m
      full low_amp: 25/25 kept, median avg distance 5.60 m
      full high_amp: 4/25 kept, median avg distance 16.29 m
    seed 1:
      projected nominal: 57/100 kept, median avg distance 10.11 m
      projected low_amp: 97/100 kept, median avg distance 6.98 m
      projected high_amp: 18/100 kept, median avg distance 13.92 m
      full nominal: 12/25 kept, median avg distance 11.50 m
      full low_amp: 25/25 kept, median avg distance 6.97 m
      full high_amp: 1/25 kept, median avg distance 13.80 m
    seed 2:
      projected nominal: 53/100 kept, median avg distance 8.89 m
      projected low_amp: 98/100 kept, median avg distance 7.43 m
      projected high_amp: 7/100 kept, median avg distance 13.60 m
      full nominal: 10/25 kept, median avg distance 9.70 m
      full low_amp: 25/25 kept, median avg distance 9.25 m
      full high_amp: 1/25 kept, median avg distance 13.22 m
  headline: selection kept 17/20, 12/20, 13/20 (mean |d - d*| 2.83-3.36 m); confirmation best 75/100, kept the start
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.yaw_fraction=1.0 --out runs/ppo_dw6yaw_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.yaw_fraction=1.0 --out runs/ppo_dw6yaw_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.yaw_fraction=1.0 --out runs/ppo_dw6yaw_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6yaw/s<seed>/policy.pt (and policy.json)
