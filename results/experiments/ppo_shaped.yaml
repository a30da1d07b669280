name: ppo_shaped
kind: ppo_recipe
purpose: the authors' recipe with a shaped reward, from scratch
command: python studies/train_ppo.py --recipe shaped --seed {seed} --steps 750000 --out runs/ppo_shaped_s{seed}
command_note: 'reconstructed from the run table: these runs'' cards were not kept'
recipe: shaped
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
    steps: 750000
    wall_min: 32.2
    evaluations: 16
    selected_step: 350000
    kept: 16/20
    mean_abs_error_m: 6.84
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 16
    median_mean_abs_error_m: 6.84
    qualifies: false
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  headline: selection kept 16/20 (mean |d - d*| 6.84 m); did not qualify
regenerate:
  train:
  - python studies/train_ppo.py --recipe shaped --seed {seed} --steps 750000 --out runs/ppo_shaped_s{seed}
  archived: 'not archived: the run folders were not committed'
