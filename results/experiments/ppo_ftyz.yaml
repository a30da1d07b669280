name: ppo_ftyz
kind: ppo_finetune
purpose: fine-tune the shipped policy on more vertical (yz) maneuvers
command: python studies/train_ppo.py --recipe authors --init {init} --seed {seed} --steps 240000 --eval-every 30000
  --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6 --set training.yz_fraction=0.8
  --out runs/ppo_ftyz_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  training.yz_fraction: '0.8'
init:
  experiment: ppo_ft
  seed: 1
  step: 60000
  archived_policy: docs/results/ppo/confirm_ft/ppo_ft_s1_60000/policy.pt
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
    confirmation:
    - 10100
    - 10199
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
    steps: 241664
    wall_min: 18.2
    evaluations: 10
    selected_step: 30000
    kept: 15/20
    mean_abs_error_m: 2.4
  - seed: 1
    steps: 241664
    wall_min: 18.0
    evaluations: 10
    selected_step: 90000
    kept: 12/20
    mean_abs_error_m: 2.47
  - seed: 2
    steps: 241664
    wall_min: 17.9
    evaluations: 10
    selected_step: 90000
    kept: 15/20
    mean_abs_error_m: 2.48
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_ftyz_s0
      step: '30000'
      selection_kept: 15/20
      kept: 65/100
      mean_abs_error_m: 2.83
      ships: false
    - run: ppo_ftyz_s0
      step: '0'
      selection_kept: 15/20
      kept: 70/100
      mean_abs_error_m: 2.78
      ships: false
    - run: ppo_ftyz_s1
      step: '90000'
      selection_kept: 12/20
      kept: 67/100
      mean_abs_error_m: 2.62
      ships: true
    - run: ppo_ftyz_s2
      step: '90000'
      selection_kept: 15/20
      kept: 71/100
      mean_abs_error_m: 2.73
      ships: false
  case_study:
    seed 0:
      projected nominal: 66/100 kept, median avg distance 9.24 m
      projected low_amp: 100/100 kept, median avg distance 7.77 m
      projected high_amp: 3/100 kept, median avg distance 14.09 m
      full nominal: 12/25 kept, median avg distance 9.46 m
      full low_amp: 25/25 kept, median avg distance 7.99 m
      full high_amp: 1/25 kept, median avg distance 13.68 m
    seed 1:
      projected nominal: 62/100 kept, median avg distance 9.02 m
      projected low_amp: 100/100 kept, median avg distance 7.66 m
      projected high_amp: 3/100 kept, median avg distance 13.79 m
      full nominal: 12/25 kept, median avg distance 9.86 m
      full low_amp: 25/25 kept, median avg distance 8.02 m
      full high_amp: 0/25 kept, median avg distance 13.24 m
    seed 2:
      projected nominal: 67/100 kept, median avg distance 9.33 m
      projected low_amp: 100/100 kept, median avg distance 7.86 m
      projected high_amp: 3/100 kept, median avg distance 14.08 m
      full nominal: 14/25 kept, median avg distance 10.09 m
      full low_amp: 25/25 kept, median avg distance 8.14 m
      full high_amp: 0/25 kept, median avg distance 13.77 m
  headline: selection kept 15/20, 12/20, 15/20 (mean |d - d*| 2.40-2.48 m); confirmation best 71/100, chose ppo_ftyz_s1
    at 90000 steps
regenerate:
  first: 'regenerate ppo_ft seed 1 (its checkpoint at step 60000), or take it from git history: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/confirm_ft/ppo_ft_s1_60000/policy.pt
    > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ft/ppo_ft_s1_60000/policy.pt --seed
    0 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yz_fraction=0.8 --out runs/ppo_ftyz_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ft/ppo_ft_s1_60000/policy.pt --seed
    1 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yz_fraction=0.8 --out runs/ppo_ftyz_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ft/ppo_ft_s1_60000/policy.pt --seed
    2 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yz_fraction=0.8 --out runs/ppo_ftyz_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftyz/s<seed>/policy.pt (and policy.json)
