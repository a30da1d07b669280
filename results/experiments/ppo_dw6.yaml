name: ppo_dw6
kind: ppo_recipe
purpose: shape2 with the distance term weighted 6
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 1000000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=6 --out runs/ppo_dw6_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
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
    wall_min: 45.1
    evaluations: 21
    selected_step: 550000
    kept: 16/20
    mean_abs_error_m: 3.65
  - seed: 1
    steps: 1003520
    wall_min: 46.5
    evaluations: 21
    selected_step: 1000000
    kept: 17/20
    mean_abs_error_m: 3.29
  - seed: 2
    steps: 1003520
    wall_min: 56.4
    evaluations: 21
    selected_step: 1000000
    kept: 17/20
    mean_abs_error_m: 3.18
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 17
    median_mean_abs_error_m: 3.29
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  case_study:
    seed 0:
      projected nominal: 74/100 kept, median avg distance 9.88 m
      projected low_amp: 100/100 kept, median avg distance 7.14 m
      projected high_amp: 15/100 kept, median avg distance 16.32 m
      full nominal: 17/25 kept, median avg distance 11.13 m
      full low_amp: 25/25 kept, median avg distance 7.05 m
      full high_amp: 3/25 kept, median avg distance 16.06 m
    seed 1:
      projected nominal: 79/100 kept, median avg distance 10.60 m
      projected low_amp: 100/100 kept, median avg distance 7.50 m
      projected high_amp: 9/100 kept, median avg distance 15.87 m
      full nominal: 23/25 kept, median avg distance 11.59 m
      full low_amp: 25/25 kept, median avg distance 7.55 m
      full high_amp: 4/25 kept, median avg distance 17.30 m
    seed 2:
      projected nominal: 72/100 kept, median avg distance 9.57 m
      projected low_amp: 99/100 kept, median avg distance 7.73 m
      projected high_amp: 12/100 kept, median avg distance 15.86 m
      full nominal: 20/25 kept, median avg distance 11.15 m
      full low_amp: 24/25 kept, median avg distance 7.86 m
      full high_amp: 4/25 kept, median avg distance 14.33 m
  headline: selection kept 16/20, 17/20, 17/20 (mean |d - d*| 3.18-3.65 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --out runs/ppo_dw6_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --out runs/ppo_dw6_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --out runs/ppo_dw6_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6/s<seed>/policy.pt (and policy.json)
