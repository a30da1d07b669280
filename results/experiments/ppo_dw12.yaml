name: ppo_dw12
kind: ppo_recipe
purpose: shape2 with the distance term weighted 12
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 1000000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=12 --out runs/ppo_dw12_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '12'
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
selection_rule: most of the 20 selection episodes kept to the end, then the lowest mean |d - d*|; the earliest of
  ties
selection:
  bar: 1.0
  episodes: 20
  max_steps: 1000
  distribution: nominal
result:
  runs:
  - seed: 0
    steps: 1003520
    wall_min: 40.0
    evaluations: 21
    selected_step: 800000
    kept: 12/20
    mean_abs_error_m: 3.01
  - seed: 1
    steps: 1003520
    wall_min: 41.0
    evaluations: 21
    selected_step: 500000
    kept: 16/20
    mean_abs_error_m: 6.05
  - seed: 2
    steps: 1003520
    wall_min: 41.7
    evaluations: 21
    selected_step: 550000
    kept: 16/20
    mean_abs_error_m: 7.08
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 16
    median_mean_abs_error_m: 6.05
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  case_study:
    seed 0:
      projected nominal: 61/100 kept, median avg distance 10.90 m
      projected low_amp: 97/100 kept, median avg distance 7.34 m
      projected high_amp: 24/100 kept, median avg distance 14.24 m
      full nominal: 15/25 kept, median avg distance 10.97 m
      full low_amp: 25/25 kept, median avg distance 6.64 m
      full high_amp: 3/25 kept, median avg distance 13.64 m
    seed 1:
      projected nominal: 76/100 kept, median avg distance 14.99 m
      projected low_amp: 96/100 kept, median avg distance 7.10 m
      projected high_amp: 36/100 kept, median avg distance 16.48 m
      full nominal: 19/25 kept, median avg distance 17.52 m
      full low_amp: 25/25 kept, median avg distance 11.04 m
      full high_amp: 7/25 kept, median avg distance 15.90 m
    seed 2:
      projected nominal: 75/100 kept, median avg distance 14.47 m
      projected low_amp: 99/100 kept, median avg distance 13.55 m
      projected high_amp: 42/100 kept, median avg distance 16.55 m
      full nominal: 17/25 kept, median avg distance 14.14 m
      full low_amp: 25/25 kept, median avg distance 15.33 m
      full high_amp: 10/25 kept, median avg distance 16.55 m
  headline: selection kept 12/20, 16/20, 16/20 (mean |d - d*| 3.01-7.08 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=12 --out runs/ppo_dw12_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=12 --out runs/ppo_dw12_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=12 --out runs/ppo_dw12_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw12/s<seed>/policy.pt (and policy.json)
