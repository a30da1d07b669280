name: ppo_ftdw24
kind: ppo_finetune
purpose: fine-tune the shipped policy with the distance term weighted 24
command: python studies/train_ppo.py --recipe authors --init {init} --seed {seed} --steps 120000 --eval-every 20000
  --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=24 --set training.yaw_fraction=1.0
  --out runs/ppo_ftdw24_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '24'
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
    wall_min: 18.3
    evaluations: 8
    selected_step: 0
    kept: 16/20
    mean_abs_error_m: 2.77
  - seed: 1
    steps: 122880
    wall_min: 18.3
    evaluations: 8
    selected_step: 40000
    kept: 12/20
    mean_abs_error_m: 2.52
  - seed: 2
    steps: 122880
    wall_min: 17.6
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
    - run: ppo_ftdw24_s0
      step: '0'
      selection_kept: 16/20
      kept: 80/100
      mean_abs_error_m: 3.02
      ships: true
    - run: ppo_ftdw24_s1
      step: '40000'
      selection_kept: 12/20
      kept: 42/100
      mean_abs_error_m: 2.97
      ships: false
  case_study:
    seed 0:
      projected nominal: 75/100 kept, median avg distance 9.05 m
      projected low_amp: 100/100 kept, median avg distance 5.87 m
      projected high_amp: 13/100 kept, median avg distance 16.07 m
      full nominal: 21/25 kept, median avg distance 10.22 m
      full low_amp: 25/25 kept, median avg distance 5.80 m
      full high_amp: 4/25 kept, median avg distance 16.25 m
    seed 1:
      projected nominal: 52/100 kept, median avg distance 8.97 m
      projected low_amp: 82/100 kept, median avg distance 5.82 m
      projected high_amp: 9/100 kept, median avg distance 15.45 m
      full nominal: 9/25 kept, median avg distance 10.33 m
      full low_amp: 20/25 kept, median avg distance 5.71 m
      full high_amp: 0/25 kept, median avg distance 15.61 m
    seed 2:
      projected nominal: 75/100 kept, median avg distance 9.05 m
      projected low_amp: 100/100 kept, median avg distance 5.87 m
      projected high_amp: 13/100 kept, median avg distance 16.07 m
      full nominal: 21/25 kept, median avg distance 10.22 m
      full low_amp: 25/25 kept, median avg distance 5.80 m
      full high_amp: 4/25 kept, median avg distance 16.25 m
  headline: selection kept 16/20, 12/20, 16/20 (mean |d - d*| 2.52-2.77 m); confirmation best 80/100, kept the start
regenerate:
  first: 'regenerate ppo_ftdw12 seed 1 (its checkpoint at step selected), or take it from git history: git show
    54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftdw12/s1/policy.pt > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 0 --steps 120000
    --eval-every 20000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=24
    --set training.yaw_fraction=1.0 --out runs/ppo_ftdw24_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 1 --steps 120000
    --eval-every 20000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=24
    --set training.yaw_fraction=1.0 --out runs/ppo_ftdw24_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 2 --steps 120000
    --eval-every 20000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=24
    --set training.yaw_fraction=1.0 --out runs/ppo_ftdw24_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftdw24/s<seed>/policy.pt (and policy.json)
