name: ppo_ftyaw
kind: ppo_finetune
purpose: fine-tune the shipped policy with turns at the full 60 deg/s yaw-rate limit
command: python studies/train_ppo.py --recipe authors --init {init} --seed {seed} --steps 240000 --eval-every 30000
  --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6 --set training.yaw_fraction=1.0
  --out runs/ppo_ftyaw_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  training.yaw_fraction: '1.0'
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
    wall_min: 26.5
    evaluations: 10
    selected_step: 30000
    kept: 12/20
    mean_abs_error_m: 2.34
  - seed: 1
    steps: 241664
    wall_min: 26.9
    evaluations: 10
    selected_step: 0
    kept: 12/20
    mean_abs_error_m: 2.37
  - seed: 2
    steps: 241664
    wall_min: 26.9
    evaluations: 10
    selected_step: 60000
    kept: 12/20
    mean_abs_error_m: 2.29
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_ftyaw_s0
      step: '30000'
      selection_kept: 12/20
      kept: 54/100
      mean_abs_error_m: 2.81
      ships: false
    - run: ppo_ftyaw_s0
      step: 0 (start)
      selection_kept: '-'
      kept: 67/100
      mean_abs_error_m: 2.62
      ships: true
    - run: ppo_ftyaw_s1
      step: '0'
      selection_kept: 12/20
      kept: 42/100
      mean_abs_error_m: 2.88
      ships: false
    - run: ppo_ftyaw_s2
      step: '60000'
      selection_kept: 12/20
      kept: 57/100
      mean_abs_error_m: 2.9
      ships: false
  case_study:
    seed 0:
      projected nominal: 57/100 kept, median avg distance 9.40 m
      projected low_amp: 97/100 kept, median avg distance 7.25 m
      projected high_amp: 18/100 kept, median avg distance 14.26 m
      full nominal: 11/25 kept, median avg distance 10.81 m
      full low_amp: 25/25 kept, median avg distance 7.44 m
      full high_amp: 3/25 kept, median avg distance 15.41 m
    seed 1:
      projected nominal: 55/100 kept, median avg distance 9.45 m
      projected low_amp: 98/100 kept, median avg distance 7.78 m
      projected high_amp: 15/100 kept, median avg distance 13.98 m
      full nominal: 11/25 kept, median avg distance 11.00 m
      full low_amp: 25/25 kept, median avg distance 7.54 m
      full high_amp: 3/25 kept, median avg distance 14.22 m
    seed 2:
      projected nominal: 56/100 kept, median avg distance 9.59 m
      projected low_amp: 99/100 kept, median avg distance 8.06 m
      projected high_amp: 15/100 kept, median avg distance 14.23 m
      full nominal: 13/25 kept, median avg distance 9.81 m
      full low_amp: 25/25 kept, median avg distance 7.99 m
      full high_amp: 4/25 kept, median avg distance 13.58 m
  headline: selection kept 12/20, 12/20, 12/20 (mean |d - d*| 2.29-2.37 m); confirmation best 67/100, kept the start
regenerate:
  first: 'regenerate ppo_ftyz seed 1 (its checkpoint at step 90000), or take it from git history: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 0 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yaw_fraction=1.0 --out runs/ppo_ftyaw_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 1 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yaw_fraction=1.0 --out runs/ppo_ftyaw_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 2 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.yaw_fraction=1.0 --out runs/ppo_ftyaw_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftyaw/s<seed>/policy.pt (and policy.json)
