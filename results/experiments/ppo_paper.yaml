name: ppo_paper
kind: ppo_recipe
purpose: the paper's text as written (its hyperparameters), from scratch
command: python studies/train_ppo.py --recipe paper --seed {seed} --steps 100000 --out runs/ppo_paper_s{seed}
command_note: 'reconstructed from the run table: these runs'' cards were not kept'
recipe: paper
overrides: {}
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
    steps: 100000
    wall_min: 7.3
    evaluations: 2
    selected_step: 50000
    kept: 0/20
    mean_abs_error_m: 8.55
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 0
    median_mean_abs_error_m: 8.55
    qualifies: false
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  headline: selection kept 0/20 (mean |d - d*| 8.55 m); did not qualify
regenerate:
  train:
  - python studies/train_ppo.py --recipe paper --seed {seed} --steps 100000 --out runs/ppo_paper_s{seed}
  archived: 'not archived: the run folders were not committed'
