name: ppo_dw6bar
kind: ppo_recipe
purpose: dw6 selected by kept up to the PID's share (bar 0.6), then closeness to d*
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 1000000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=6 --out runs/ppo_dw6bar_s{seed} --no-tensorboard --quiet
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
    steps: 1003520
    wall_min: 88.4
    evaluations: 21
    selected_step: 450000
    kept: 13/20
    mean_abs_error_m: 3.13
  - seed: 1
    steps: 1003520
    wall_min: 87.2
    evaluations: 21
    selected_step: 650000
    kept: 14/20
    mean_abs_error_m: 2.2
  - seed: 2
    steps: 1003520
    wall_min: 88.2
    evaluations: 21
    selected_step: 650000
    kept: 15/20
    mean_abs_error_m: 2.67
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 14
    median_mean_abs_error_m: 2.67
    qualifies: true
    chosen: true
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_dw6bar_s0
      step: '450000'
      selection_kept: 13/20
      kept: 67/100
      mean_abs_error_m: 3.56
      ships: false
    - run: ppo_dw6bar_s0
      step: '400000'
      selection_kept: 14/20
      kept: 71/100
      mean_abs_error_m: 3.92
      ships: false
    - run: ppo_dw6bar_s0
      step: '900000'
      selection_kept: 15/20
      kept: 81/100
      mean_abs_error_m: 3.39
      ships: false
    - run: ppo_dw6bar_s1
      step: '650000'
      selection_kept: 14/20
      kept: 56/100
      mean_abs_error_m: 3.14
      ships: false
    - run: ppo_dw6bar_s1
      step: '550000'
      selection_kept: 14/20
      kept: 60/100
      mean_abs_error_m: 3.02
      ships: false
    - run: ppo_dw6bar_s1
      step: '500000'
      selection_kept: 12/20
      kept: 65/100
      mean_abs_error_m: 2.94
      ships: false
    - run: ppo_dw6bar_s2
      step: '650000'
      selection_kept: 15/20
      kept: 74/100
      mean_abs_error_m: 2.93
      ships: true
    - run: ppo_dw6bar_s2
      step: '500000'
      selection_kept: 12/20
      kept: 36/100
      mean_abs_error_m: 3.29
      ships: false
    - run: ppo_dw6bar_s2
      step: '550000'
      selection_kept: 13/20
      kept: 54/100
      mean_abs_error_m: 3.21
      ships: false
  case_study:
    seed 0:
      projected nominal: 65/100 kept, median avg distance 10.04 m
      projected low_amp: 88/100 kept, median avg distance 6.57 m
      projected high_amp: 8/100 kept, median avg distance 15.01 m
      full nominal: 16/25 kept, median avg distance 10.87 m
      full low_amp: 23/25 kept, median avg distance 5.70 m
      full high_amp: 1/25 kept, median avg distance 16.15 m
    seed 1:
      projected nominal: 59/100 kept, median avg distance 9.27 m
      projected low_amp: 97/100 kept, median avg distance 5.84 m
      projected high_amp: 4/100 kept, median avg distance 13.84 m
      full nominal: 15/25 kept, median avg distance 10.22 m
      full low_amp: 25/25 kept, median avg distance 6.19 m
      full high_amp: 0/25 kept, median avg distance 13.20 m
    seed 2:
      projected nominal: 67/100 kept, median avg distance 9.54 m
      projected low_amp: 99/100 kept, median avg distance 8.17 m
      projected high_amp: 6/100 kept, median avg distance 13.76 m
      full nominal: 13/25 kept, median avg distance 9.30 m
      full low_amp: 25/25 kept, median avg distance 7.97 m
      full high_amp: 0/25 kept, median avg distance 13.57 m
  headline: selection kept 13/20, 14/20, 15/20 (mean |d - d*| 2.20-3.13 m); chosen recipe; confirmation best 81/100,
    chose ppo_dw6bar_s2 at 650000 steps
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --out runs/ppo_dw6bar_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --out runs/ppo_dw6bar_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --out runs/ppo_dw6bar_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6bar/s<seed>/policy.pt (and policy.json)
