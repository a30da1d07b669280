name: ppo_ftd6
kind: ppo_finetune
purpose: fine-tune the shipped policy toward a 6 m training d* (selection keeps the task's 8 m)
command: python studies/train_ppo.py --recipe authors --init {init} --seed {seed} --steps 120000 --eval-every 20000
  --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12 --set training.yaw_fraction=1.0
  --set training.desired_distance=6 --out runs/ppo_ftd6_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '12'
  training.yaw_fraction: '1.0'
  training.desired_distance: '6'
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
    wall_min: 20.6
    evaluations: 8
    selected_step: 0
    kept: 16/20
    mean_abs_error_m: 2.77
  - seed: 1
    steps: 122880
    wall_min: 20.5
    evaluations: 8
    selected_step: 0
    kept: 16/20
    mean_abs_error_m: 2.77
  - seed: 2
    steps: 122880
    wall_min: 20.4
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
    - run: ppo_ftd6_s0
      step: '0'
      selection_kept: 16/20
      kept: 80/100
      mean_abs_error_m: 3.02
      ships: true
  probe: 'the two checkpoints closest to d* (seed 0 at 60000, seed 2 at 100000 steps) flown on the 20 selection
    episodes, full pipeline: 8.1 m, keeping 8 and 10 of 20 (the start: 9.1 m, 16 kept)'
  headline: selection kept 16/20, 16/20, 16/20 (mean |d - d*| 2.77 m); confirmation best 80/100, kept the start
regenerate:
  first: 'regenerate ppo_ftdw12 seed 1 (its checkpoint at step selected), or take it from git history: git show
    54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftdw12/s1/policy.pt > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 0 --steps 120000
    --eval-every 20000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
    --set training.yaw_fraction=1.0 --set training.desired_distance=6 --out runs/ppo_ftd6_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 1 --steps 120000
    --eval-every 20000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
    --set training.yaw_fraction=1.0 --set training.desired_distance=6 --out runs/ppo_ftd6_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/ftdw12/s1/policy.pt --seed 2 --steps 120000
    --eval-every 20000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=12
    --set training.yaw_fraction=1.0 --set training.desired_distance=6 --out runs/ppo_ftd6_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftd6/s<seed>/policy.pt (and policy.json)
