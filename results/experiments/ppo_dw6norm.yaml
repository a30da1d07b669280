name: ppo_dw6norm
kind: ppo_recipe
purpose: dw6bar with running observation normalisation
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 700000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=6 --set training.normalize_observation=true --out runs/ppo_dw6norm_s{seed}
  --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  training.normalize_observation: 'true'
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
    wall_min: 124.2
    evaluations: 15
    selected_step: 650000
    kept: 12/20
    mean_abs_error_m: 2.78
  - seed: 1
    steps: 700416
    wall_min: 123.5
    evaluations: 15
    selected_step: 450000
    kept: 14/20
    mean_abs_error_m: 2.47
  - seed: 2
    steps: 700416
    wall_min: 124.0
    evaluations: 15
    selected_step: 550000
    kept: 14/20
    mean_abs_error_m: 3.14
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 14
    median_mean_abs_error_m: 2.78
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  headline: selection kept 12/20, 14/20, 14/20 (mean |d - d*| 2.47-3.14 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.normalize_observation=true --out runs/ppo_dw6norm_s0 --no-tensorboard
    --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.normalize_observation=true --out runs/ppo_dw6norm_s1 --no-tensorboard
    --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.normalize_observation=true --out runs/ppo_dw6norm_s2 --no-tensorboard
    --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6norm/s<seed>/policy.pt (and policy.json)
