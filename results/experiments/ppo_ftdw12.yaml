name: ppo_ftdw12
kind: ppo_finetune
purpose: fine-tune dw6yaw seed 0 toward d* (distance term weighted 12)
command: python studies/train_ppo.py --recipe authors --init {init} --seed {seed} --steps 240000 --eval-every 30000
  --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12 --set training.yaw_fraction=1.0
  --out runs/ppo_ftdw12_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '12'
  training.yaw_fraction: '1.0'
init:
  experiment: ppo_dw6yaw
  seed: 0
  step: selected
  archived_policy: docs/results/ppo/dw6yaw/s0/policy.pt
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
    second_look:
    - 10200
    - 10299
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
    wall_min: 32.9
    evaluations: 10
    selected_step: 60000
    kept: 15/20
    mean_abs_error_m: 2.89
  - seed: 1
    steps: 241664
    wall_min: 33.2
    evaluations: 10
    selected_step: 30000
    kept: 16/20
    mean_abs_error_m: 2.77
  - seed: 2
    steps: 241664
    wall_min: 33.1
    evaluations: 10
    selected_step: 241664
    kept: 16/20
    mean_abs_error_m: 2.86
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_ftdw12_s0
      step: '60000'
      selection_kept: 15/20
      kept: 75/100
      mean_abs_error_m: 3.05
      ships: false
    - run: ppo_ftdw12_s1
      step: '30000'
      selection_kept: 16/20
      kept: 80/100
      mean_abs_error_m: 3.02
      ships: false
    - run: ppo_ftdw12_s2
      step: '241664'
      selection_kept: 16/20
      kept: 68/100
      mean_abs_error_m: 3.01
      ships: false
    - run: shipped
      step: 0 (start)
      selection_kept: 12/20
      kept: 67/100
      mean_abs_error_m: 2.62
      ships: true
  second_look:
    rule: 'on 100 fresh nominal episodes (full pipeline): more kept than the shipped policy by an exact McNemar
      test at p < 0.05, at least as many kept as the PID, median average distance <= 10 m'
    flown:
    - controller: pid
      kept: 64/100
      median_avg_distance_m: 8.22
    - controller: shipped
      kept: 68/100
      median_avg_distance_m: 8.87
    - controller: candidate
      kept: 78/100
      median_avg_distance_m: 9.04
    candidate_only: 11
    incumbent_only: 1
    p: 0.0063
    ships: true
  case_study:
    seed 0:
      projected nominal: 72/100 kept, median avg distance 8.85 m
      projected low_amp: 100/100 kept, median avg distance 5.74 m
      projected high_amp: 15/100 kept, median avg distance 15.84 m
      full nominal: 14/25 kept, median avg distance 10.14 m
      full low_amp: 25/25 kept, median avg distance 5.75 m
      full high_amp: 4/25 kept, median avg distance 16.58 m
    seed 1:
      projected nominal: 75/100 kept, median avg distance 9.05 m
      projected low_amp: 100/100 kept, median avg distance 5.87 m
      projected high_amp: 13/100 kept, median avg distance 16.07 m
      full nominal: 21/25 kept, median avg distance 10.22 m
      full low_amp: 25/25 kept, median avg distance 5.80 m
      full high_amp: 4/25 kept, median avg distance 16.25 m
    seed 2:
      projected nominal: 67/100 kept, median avg distance 8.88 m
      projected low_amp: 100/100 kept, median avg distance 5.76 m
      projected high_amp: 11/100 kept, median avg distance 15.87 m
      full nominal: 16/25 kept, median avg distance 9.86 m
      full low_amp: 25/25 kept, median avg distance 5.81 m
      full high_amp: 4/25 kept, median avg distance 15.69 m
  shipped_policy:
    seed: 1
    step: 30000
    path: controllers.ppo.SHIPPED_POLICY
    by: the second look
  headline: 'selection kept 15/20, 16/20, 16/20 (mean |d - d*| 2.77-2.89 m); confirmation best 80/100, kept the
    start; second look 78/100 (p = 0.0063): shipped'
regenerate:
  first: 'regenerate ppo_dw6yaw seed 0 (its checkpoint at step selected), or take it from git history: git show
    54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/dw6yaw/s0/policy.pt > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/dw6yaw/s0/policy.pt --seed 0 --steps 240000
    --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
    --set training.yaw_fraction=1.0 --out runs/ppo_ftdw12_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/dw6yaw/s0/policy.pt --seed 1 --steps 240000
    --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
    --set training.yaw_fraction=1.0 --out runs/ppo_ftdw12_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/dw6yaw/s0/policy.pt --seed 2 --steps 240000
    --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
    --set training.yaw_fraction=1.0 --out runs/ppo_ftdw12_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftdw12/s<seed>/policy.pt (and policy.json)
