name: ppo_ftxy
kind: ppo_finetune
purpose: fine-tune the shipped policy on more horizontal (xy) maneuvers
command: python studies/train_ppo.py --recipe authors --init {init} --seed {seed} --steps 240000 --eval-every 30000
  --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6 --set training.yz_fraction=0.2
  --out runs/ppo_ftxy_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  training.yz_fraction: '0.2'
init:
  experiment: ppo_ftyz
  seed: 1
  step: 90000
  archived_policy: docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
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
    wall_min: 34.0
    evaluations: 10
    selected_step: 150000
    kept: 15/20
    mean_abs_error_m: 2.44
  - seed: 1
    steps: 241664
    wall_min: 33.6
    evaluations: 10
    selected_step: 30000
    kept: 12/20
    mean_abs_error_m: 2.26
  - seed: 2
    steps: 241664
    wall_min: 34.0
    evaluations: 10
    selected_step: 0
    kept: 12/20
    mean_abs_error_m: 2.47
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_ftxy_s0
      step: '150000'
      selection_kept: 15/20
      kept: 73/100
      mean_abs_error_m: 2.79
      ships: false
    - run: ppo_ftxy_s0
      step: '0'
      selection_kept: 12/20
      kept: 67/100
      mean_abs_error_m: 2.62
      ships: true
    - run: ppo_ftxy_s1
      step: '30000'
      selection_kept: 12/20
      kept: 53/100
      mean_abs_error_m: 2.71
      ships: false
  case_study:
    seed 0:
      projected nominal: 67/100 kept, median avg distance 9.32 m
      projected low_amp: 100/100 kept, median avg distance 6.80 m
      projected high_amp: 5/100 kept, median avg distance 14.22 m
      full nominal: 17/25 kept, median avg distance 10.84 m
      full low_amp: 25/25 kept, median avg distance 6.95 m
      full high_amp: 2/25 kept, median avg distance 13.92 m
    seed 1:
      projected nominal: 49/100 kept, median avg distance 8.86 m
      projected low_amp: 98/100 kept, median avg distance 7.65 m
      projected high_amp: 2/100 kept, median avg distance 13.51 m
      full nominal: 10/25 kept, median avg distance 9.19 m
      full low_amp: 25/25 kept, median avg distance 8.04 m
      full high_amp: 0/25 kept, median avg distance 13.47 m
    seed 2:
      projected nominal: 62/100 kept, median avg distance 9.02 m
      projected low_amp: 100/100 kept, median avg distance 7.66 m
      projected high_amp: 3/100 kept, median avg distance 13.79 m
      full nominal: 12/25 kept, median avg distance 9.86 m
      full low_amp: 25/25 kept, median avg distance 8.02 m
      full high_amp: 0/25 kept, median avg distance 13.24 m
  headline: selection kept 15/20, 12/20, 12/20 (mean |d - d*| 2.26-2.47 m); confirmation best 73/100, kept the start
regenerate:
  first: 'regenerate ppo_ftyz seed 1 (its checkpoint at step 90000), or take it from git history: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 0 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yz_fraction=0.2 --out runs/ppo_ftxy_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 1 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yz_fraction=0.2 --out runs/ppo_ftxy_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 2 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yz_fraction=0.2 --out runs/ppo_ftxy_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftxy/s<seed>/policy.pt (and policy.json)
