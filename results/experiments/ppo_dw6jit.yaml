name: ppo_dw6jit
kind: ppo_recipe
purpose: dw6bar with 2.6x the detector's box jitter while training
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 700000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=6 --set training.jitter_scale=2.6 --out runs/ppo_dw6jit_s{seed}
  --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  training.jitter_scale: '2.6'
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
    wall_min: 44.3
    evaluations: 15
    selected_step: 650000
    kept: 13/20
    mean_abs_error_m: 2.46
  - seed: 1
    steps: 700416
    wall_min: 43.5
    evaluations: 15
    selected_step: 700416
    kept: 14/20
    mean_abs_error_m: 2.93
  - seed: 2
    steps: 700416
    wall_min: 44.5
    evaluations: 15
    selected_step: 700000
    kept: 14/20
    mean_abs_error_m: 4.91
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 14
    median_mean_abs_error_m: 2.93
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  case_study:
    seed 0:
      projected nominal: 57/100 kept, median avg distance 10.29 m
      projected low_amp: 95/100 kept, median avg distance 6.90 m
      projected high_amp: 5/100 kept, median avg distance 13.62 m
      full nominal: 10/25 kept, median avg distance 10.57 m
      full low_amp: 24/25 kept, median avg distance 6.88 m
      full high_amp: 0/25 kept, median avg distance 13.19 m
    seed 1:
      projected nominal: 66/100 kept, median avg distance 9.34 m
      projected low_amp: 98/100 kept, median avg distance 5.78 m
      projected high_amp: 11/100 kept, median avg distance 16.41 m
      full nominal: 15/25 kept, median avg distance 10.56 m
      full low_amp: 24/25 kept, median avg distance 5.51 m
      full high_amp: 2/25 kept, median avg distance 16.13 m
    seed 2:
      projected nominal: 75/100 kept, median avg distance 12.66 m
      projected low_amp: 99/100 kept, median avg distance 15.02 m
      projected high_amp: 12/100 kept, median avg distance 17.44 m
      full nominal: 17/25 kept, median avg distance 12.89 m
      full low_amp: 25/25 kept, median avg distance 21.10 m
      full high_amp: 4/25 kept, median avg distance 17.64 m
  headline: selection kept 13/20, 14/20, 14/20 (mean |d - d*| 2.46-4.91 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.jitter_scale=2.6 --out runs/ppo_dw6jit_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.jitter_scale=2.6 --out runs/ppo_dw6jit_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.jitter_scale=2.6 --out runs/ppo_dw6jit_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6jit/s<seed>/policy.pt (and policy.json)
