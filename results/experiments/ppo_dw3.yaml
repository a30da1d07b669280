name: ppo_dw3
kind: ppo_recipe
purpose: shape2 with the distance term weighted 3
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 550000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=3 --out runs/ppo_dw3_s{seed} --no-tensorboard --quiet
  --resume
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '3'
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
    steps: 550000
    wall_min: 24.5
    evaluations: 11
    selected_step: 100000
    kept: 14/20
    mean_abs_error_m: 6.26
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 14
    median_mean_abs_error_m: 6.26
    qualifies: false
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  headline: selection kept 14/20 (mean |d - d*| 6.26 m); did not qualify
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 550000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=3 --out runs/ppo_dw3_s0 --no-tensorboard --quiet --resume
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw3/s<seed>/policy.pt (and policy.json)
