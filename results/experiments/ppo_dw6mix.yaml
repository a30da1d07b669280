name: ppo_dw6mix
kind: ppo_recipe
purpose: dw6bar trained on a mix of the nominal, low_amp and high_amp distributions
command: python studies/train_ppo.py --recipe authors --seed {seed} --steps 700000 --set training.max_steps=1000
  --set training.shaping=2.0 --set training.distance_weight=6 --set training.mix=nominal,low_amp,high_amp --out
  runs/ppo_dw6mix_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  training.mix: nominal,low_amp,high_amp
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
    wall_min: 63.2
    evaluations: 15
    selected_step: 700416
    kept: 10/20
    mean_abs_error_m: 4.97
  - seed: 1
    steps: 700416
    wall_min: 64.3
    evaluations: 15
    selected_step: 400000
    kept: 13/20
    mean_abs_error_m: 5.72
  - seed: 2
    steps: 700416
    wall_min: 66.1
    evaluations: 15
    selected_step: 700000
    kept: 13/20
    mean_abs_error_m: 3.14
  recipe_choice:
    rule: a recipe qualifies with a median held-out kept at least the PID's 12/20 over at least 3 seeds; the qualifying
      recipe with the lowest median mean |d - d*| is chosen
    median_kept: 13
    median_mean_abs_error_m: 4.97
    qualifies: true
    chosen: false
    baseline: pid kept 12/20, mean |d - d*| 1.18 m
  case_study:
    seed 0:
      projected nominal: 52/100 kept, median avg distance 10.98 m
      projected low_amp: 97/100 kept, median avg distance 10.52 m
      projected high_amp: 12/100 kept, median avg distance 14.55 m
      full nominal: 15/25 kept, median avg distance 13.24 m
      full low_amp: 25/25 kept, median avg distance 11.15 m
      full high_amp: 4/25 kept, median avg distance 14.83 m
    seed 1:
      projected nominal: 51/100 kept, median avg distance 13.45 m
      projected low_amp: 99/100 kept, median avg distance 14.30 m
      projected high_amp: 11/100 kept, median avg distance 15.28 m
      full nominal: 17/25 kept, median avg distance 13.68 m
      full low_amp: 24/25 kept, median avg distance 14.44 m
      full high_amp: 4/25 kept, median avg distance 15.48 m
    seed 2:
      projected nominal: 60/100 kept, median avg distance 10.66 m
      projected low_amp: 97/100 kept, median avg distance 8.40 m
      projected high_amp: 5/100 kept, median avg distance 15.81 m
      full nominal: 13/25 kept, median avg distance 12.20 m
      full low_amp: 25/25 kept, median avg distance 8.28 m
      full high_amp: 1/25 kept, median avg distance 14.89 m
  headline: selection kept 10/20, 13/20, 13/20 (mean |d - d*| 3.14-5.72 m); qualified, not chosen
regenerate:
  train:
  - python studies/train_ppo.py --recipe authors --seed 0 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.mix=nominal,low_amp,high_amp --out runs/ppo_dw6mix_s0 --no-tensorboard
    --quiet
  - python studies/train_ppo.py --recipe authors --seed 1 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.mix=nominal,low_amp,high_amp --out runs/ppo_dw6mix_s1 --no-tensorboard
    --quiet
  - python studies/train_ppo.py --recipe authors --seed 2 --steps 700000 --set training.max_steps=1000 --set training.shaping=2.0
    --set training.distance_weight=6 --set training.mix=nominal,low_amp,high_amp --out runs/ppo_dw6mix_s2 --no-tensorboard
    --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6mix/s<seed>/policy.pt (and policy.json)
