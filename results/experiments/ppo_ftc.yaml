name: ppo_ftc
kind: ppo_finetune
purpose: fine-tune the shipped policy with a centring potential
command: python studies/train_ppo.py --recipe authors --init {init} --seed {seed} --steps 240000 --eval-every 30000
  --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6 --set training.centring=16
  --out runs/ppo_ftc_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
  training.centring: '16'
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
    wall_min: 31.1
    evaluations: 10
    selected_step: 0
    kept: 12/20
    mean_abs_error_m: 2.47
  - seed: 1
    steps: 241664
    wall_min: 31.5
    evaluations: 10
    selected_step: 60000
    kept: 14/20
    mean_abs_error_m: 2.4
  - seed: 2
    steps: 241664
    wall_min: 31.4
    evaluations: 10
    selected_step: 150000
    kept: 13/20
    mean_abs_error_m: 2.46
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_ftc_s0
      step: '0'
      selection_kept: 12/20
      kept: 67/100
      mean_abs_error_m: 2.62
      ships: true
    - run: ppo_ftc_s1
      step: '60000'
      selection_kept: 14/20
      kept: 68/100
      mean_abs_error_m: 2.78
      ships: false
    - run: ppo_ftc_s2
      step: '150000'
      selection_kept: 13/20
      kept: 72/100
      mean_abs_error_m: 3.05
      ships: false
  case_study:
    seed 0:
      projected nominal: 62/100 kept, median avg distance 9.02 m
      projected low_amp: 100/100 kept, median avg distance 7.66 m
      projected high_amp: 3/100 kept, median avg distance 13.79 m
    seed 1:
      projected nominal: 61/100 kept, median avg distance 9.35 m
      projected low_amp: 97/100 kept, median avg distance 7.93 m
      projected high_amp: 3/100 kept, median avg distance 13.99 m
      full nominal: 10/25 kept, median avg distance 9.85 m
      full low_amp: 25/25 kept, median avg distance 8.20 m
      full high_amp: 1/25 kept, median avg distance 14.01 m
    seed 2:
      projected nominal: 61/100 kept, median avg distance 9.60 m
      projected low_amp: 100/100 kept, median avg distance 7.79 m
      projected high_amp: 6/100 kept, median avg distance 14.15 m
      full nominal: 16/25 kept, median avg distance 10.40 m
      full low_amp: 25/25 kept, median avg distance 8.22 m
      full high_amp: 1/25 kept, median avg distance 15.30 m
  headline: selection kept 12/20, 14/20, 13/20 (mean |d - d*| 2.40-2.47 m); confirmation best 72/100, kept the start
regenerate:
  first: 'regenerate ppo_ftyz seed 1 (its checkpoint at step 90000), or take it from git history: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 0 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.centring=16 --out runs/ppo_ftc_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 1 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.centring=16 --out runs/ppo_ftc_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --init docs/results/ppo/confirm_ftyz/ppo_ftyz_s1_90000/policy.pt
    --seed 2 --steps 240000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --set training.centring=16 --out runs/ppo_ftc_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ftc/s<seed>/policy.pt (and policy.json)
