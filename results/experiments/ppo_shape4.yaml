name: ppo_shape4
kind: ppo_recipe
purpose: as shape2 with a shaping weight of 4
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 1000000 --set training.max_steps=1000
  --set training.shaping=4.0 --out runs/ppo_shape4_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '4.0'
perception: projected
seeds:
  training:
  - 0
  selection:
  - 10000
  - 10019
  evaluation:
    recipe_choice:
    - 10000
    - 10019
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
    wall_min: 66.2
    evaluations: 21
    selected_step: 650000
    kept: 16/20
    mean_abs_error_m: 3.58
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 16
    median_mean_abs_error_m: 3.58
    qualifies: false
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  headline: selection kept 16/20 (mean |d - d*| 3.58 m); did not qualify
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 1000000 --set training.max_steps=1000 --set training.shaping=4.0
    --out runs/ppo_shape4_s0 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/shape4/s<seed>/policy.pt (and policy.json)
