name: ppo_authors
kind: ppo_recipe
purpose: the authors' PPO recipe (SB3 defaults, 500-step training episodes), from scratch
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 1003520 --out runs/ppo_authors_s{seed}
command_note: 'reconstructed from the run table: these runs'' cards were not kept'
recipe: authors
overrides: {}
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
    wall_min: 70.1
    evaluations: 22
    selected_step: 950000
    kept: 20/20
    mean_abs_error_m: 7.02
  - seed: 1
    steps: 500000
    wall_min: 72.5
    evaluations: 10
    selected_step: 450000
    kept: 20/20
    mean_abs_error_m: 7.5
  - seed: 2
    steps: 500000
    wall_min: 72.1
    evaluations: 10
    selected_step: 500000
    kept: 14/20
    mean_abs_error_m: 7.42
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 20
    median_mean_abs_error_m: 7.42
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  headline: selection kept 20/20, 20/20, 14/20 (mean |d - d*| 7.02-7.50 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed {seed} --steps 1003520 --out runs/ppo_authors_s{seed}
  archived: 'not archived: the run folders were not committed'
