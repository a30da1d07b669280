name: ppo_dw6lin
kind: ppo_recipe
purpose: dw6bar with a linearly decaying learning rate
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 700000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=6 --set sb3.lr_schedule=linear --out runs/ppo_dw6lin_s{seed}
  --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  sb3.lr_schedule: linear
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
    recipe_choice:
    - 10000
    - 10019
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
    wall_min: 59.2
    evaluations: 15
    selected_step: 550000
    kept: 12/20
    mean_abs_error_m: 2.86
  - seed: 1
    steps: 700416
    wall_min: 60.4
    evaluations: 15
    selected_step: 700000
    kept: 13/20
    mean_abs_error_m: 3.16
  - seed: 2
    steps: 700416
    wall_min: 61.0
    evaluations: 15
    selected_step: 500000
    kept: 13/20
    mean_abs_error_m: 4.99
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 13
    median_mean_abs_error_m: 3.16
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  case_study:
    seed 0:
      projected nominal: 58/100 kept, median avg distance 9.94 m
      projected low_amp: 96/100 kept, median avg distance 4.99 m
      projected high_amp: 22/100 kept, median avg distance 15.18 m
      full nominal: 11/25 kept, median avg distance 9.71 m
      full low_amp: 24/25 kept, median avg distance 4.80 m
      full high_amp: 6/25 kept, median avg distance 13.37 m
    seed 1:
      projected nominal: 59/100 kept, median avg distance 9.72 m
      projected low_amp: 95/100 kept, median avg distance 5.90 m
      projected high_amp: 2/100 kept, median avg distance 15.34 m
      full nominal: 11/25 kept, median avg distance 11.17 m
      full low_amp: 24/25 kept, median avg distance 5.63 m
      full high_amp: 0/25 kept, median avg distance 15.81 m
    seed 2:
      projected nominal: 61/100 kept, median avg distance 12.31 m
      projected low_amp: 97/100 kept, median avg distance 10.08 m
      projected high_amp: 37/100 kept, median avg distance 14.52 m
      full nominal: 13/25 kept, median avg distance 13.26 m
      full low_amp: 24/25 kept, median avg distance 9.84 m
      full high_amp: 6/25 kept, median avg distance 14.12 m
  headline: selection kept 12/20, 13/20, 13/20 (mean |d - d*| 2.86-4.99 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set sb3.lr_schedule=linear --out runs/ppo_dw6lin_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set sb3.lr_schedule=linear --out runs/ppo_dw6lin_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set sb3.lr_schedule=linear --out runs/ppo_dw6lin_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6lin/s<seed>/policy.pt (and policy.json)
