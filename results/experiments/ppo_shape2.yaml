name: ppo_shape2
kind: ppo_recipe
purpose: 1000-step training episodes and a distance shaping potential of weight 2
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 1000000 --set training.max_steps=1000
  --set training.shaping=2.0 --out runs/ppo_shape2_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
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
    wall_min: 39.8
    evaluations: 21
    selected_step: 850000
    kept: 17/20
    mean_abs_error_m: 4.39
  - seed: 1
    steps: 1003520
    wall_min: 46.1
    evaluations: 21
    selected_step: 800000
    kept: 17/20
    mean_abs_error_m: 3.71
  - seed: 2
    steps: 1003520
    wall_min: 45.0
    evaluations: 21
    selected_step: 950000
    kept: 19/20
    mean_abs_error_m: 4.82
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 17
    median_mean_abs_error_m: 4.39
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  case_study:
    seed 0:
      projected nominal: 83/100 kept, median avg distance 12.82 m
      projected low_amp: 94/100 kept, median avg distance 7.49 m
      projected high_amp: 19/100 kept, median avg distance 16.72 m
    seed 1:
      projected nominal: 72/100 kept, median avg distance 9.62 m
      projected low_amp: 100/100 kept, median avg distance 6.64 m
      projected high_amp: 16/100 kept, median avg distance 16.18 m
      full nominal: 21/25 kept, median avg distance 11.15 m
      full low_amp: 25/25 kept, median avg distance 7.05 m
    seed 2:
      projected nominal: 92/100 kept, median avg distance 11.10 m
      projected low_amp: 100/100 kept, median avg distance 8.92 m
      projected high_amp: 29/100 kept, median avg distance 18.05 m
  headline: selection kept 17/20, 17/20, 19/20 (mean |d - d*| 3.71-4.82 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --out runs/ppo_shape2_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --out runs/ppo_shape2_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 1000000 --set training.max_steps=1000 --set training.shaping=2.0
    --out runs/ppo_shape2_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/shape2/s<seed>/policy.pt (and policy.json)
