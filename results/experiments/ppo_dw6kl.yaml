name: ppo_dw6kl
kind: ppo_recipe
purpose: dw6bar with a KL target of 0.005 per update
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 700000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=6 --set sb3.target_kl=0.005 --out runs/ppo_dw6kl_s{seed}
  --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  sb3.target_kl: '0.005'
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
    wall_min: 36.3
    evaluations: 15
    selected_step: 700000
    kept: 18/20
    mean_abs_error_m: 7.25
  - seed: 1
    steps: 700416
    wall_min: 35.2
    evaluations: 15
    selected_step: 700416
    kept: 12/20
    mean_abs_error_m: 4.03
  - seed: 2
    steps: 700416
    wall_min: 36.7
    evaluations: 15
    selected_step: 250000
    kept: 12/20
    mean_abs_error_m: 4.52
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 12
    median_mean_abs_error_m: 4.52
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  headline: selection kept 18/20, 12/20, 12/20 (mean |d - d*| 4.03-7.25 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set sb3.target_kl=0.005 --out runs/ppo_dw6kl_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set sb3.target_kl=0.005 --out runs/ppo_dw6kl_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set sb3.target_kl=0.005 --out runs/ppo_dw6kl_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6kl/s<seed>/policy.pt (and policy.json)
