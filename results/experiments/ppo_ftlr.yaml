name: ppo_ftlr
kind: ppo_finetune
purpose: fine-tune the shipped policy with the paper's learning rate (1e-4)
command: python studies/train_ppo.py --recipe authors --init {init} --seed {seed} --steps 120000 --eval-every 20000
  --set sb3.learning_rate=0.0001 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
  --set training.yaw_fraction=1.0 --out runs/ppo_ftlr_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  sb3.learning_rate: '0.0001'
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '12'
  training.yaw_fraction: '1.0'
init:
  experiment: ppo_ftdw12
  seed: 1
  step: selected
  archived_policy: docs/results/ppo/ftdw12/s1/policy.pt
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
    steps: 122880
    wall_min: 29.5
    evaluations: 8
    selected_step: 120000
    kept: 17/20
    mean_abs_error_m: 2.72
  - seed: 1
    steps: 122880
    wall_min: 29.4
    evaluations: 8
    selected_step: 0
    kept: 16/20
    mean_abs_error_m: 2.77
  - seed: 2
    steps: 122880
    wall_min: 29.7
    evaluations: 8
    selected_step: 0
    kept: 16/20
    mean_abs_error_m: 2.77
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_ftlr_s0
      step: '120000'
      selection_kept: 17/20
      kept: 84/100
      mean_abs_error_m: 3.08
      ships: false
    - run: ppo_ftlr_s0
      step: '0'
      selection_kept: 16/20
      kept: 80/100
      mean_abs_error_m: 3.02
      ships: true
  second_look:
    rule: 'on 100 fresh nominal episodes (full pipeline): more kept than the shipped policy by an exact McNemar
      test at p < 0.05, at least as many kept as the PID, median average distance <= 10 m'
    flown:
    - controller: pid
      kept: 64/100
      median_avg_distance_m: 8.22
    - controller: shipped
      kept: 78/100
      median_avg_distance_m: 9.04
    - controller: candidate
      kept: 81/100
      median_avg_distance_m: 9.12
    candidate_only: 6
    incumbent_only: 3
    p: 0.51
    ships: false
  case_study:
    seed 0:
      projected nominal: 82/100 kept, median avg distance 9.30 m
      projected low_amp: 100/100 kept, median avg distance 5.91 m
      projected high_amp: 20/100 kept, median avg distance 15.79 m
      full nominal: 24/25 kept, median avg distance 10.35 m
      full low_amp: 25/25 kept, median avg distance 5.93 m
      full high_amp: 4/25 kept, median avg distance 15.86 m
  headline: 'selection kept 17/20, 16/20, 16/20 (mean |d - d*| 2.72-2.77 m); confirmation best 84/100, kept the
    start; second look 81/100 (p = 0.51): not shipped'
regenerate:
  first: 'regenerate ppo_ftdw12 seed 1 (its checkpoint at step selected), or take it from git history: git show
    54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftdw12/s1/policy.pt > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 0 --steps 120000
    --eval-every 20000 --set sb3.learning_rate=0.0001 --set training.max_steps=1000 --set training.shaping=2.0 --set
    training.distance_weight=12 --set training.yaw_fraction=1.0 --out runs/ppo_ftlr_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 1 --steps 120000
    --eval-every 20000 --set sb3.learning_rate=0.0001 --set training.max_steps=1000 --set training.shaping=2.0 --set
    training.distance_weight=12 --set training.yaw_fraction=1.0 --out runs/ppo_ftlr_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 2 --steps 120000
    --eval-every 20000 --set sb3.learning_rate=0.0001 --set training.max_steps=1000 --set training.shaping=2.0 --set
    training.distance_weight=12 --set training.yaw_fraction=1.0 --out runs/ppo_ftlr_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftlr/s<seed>/policy.pt (and policy.json)
