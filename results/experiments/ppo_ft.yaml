name: ppo_ft
kind: ppo_finetune
purpose: fine-tune the shipped policy on the full pipeline (rendered frames, YOLO-KCF)
command: python studies/train_ppo.py --recipe authors --perception yolo_kcf --init {init} --seed {seed} --steps
  150000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
  --out runs/ppo_ft_s{seed} --no-tensorboard --quiet
recipe: authors
overrides:
  training.max_steps: '1000'
  training.shaping: '2.0'
  training.distance_weight: '6'
init:
  experiment: ppo_dw6bar
  seed: 2
  step: 650000
  archived_policy: docs/results/ppo/confirm/ppo_dw6bar_s2_650000/policy.pt
perception: yolo_kcf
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
    steps: 151552
    wall_min: 52.7
    evaluations: 7
    selected_step: 0
    kept: 15/20
    mean_abs_error_m: 2.56
  - seed: 1
    steps: 151552
    wall_min: 52.6
    evaluations: 7
    selected_step: 60000
    kept: 12/20
    mean_abs_error_m: 2.51
  - seed: 2
    steps: 151552
    wall_min: 52.2
    evaluations: 7
    selected_step: 30000
    kept: 15/20
    mean_abs_error_m: 2.48
  confirmation:
    rule: 'each seed''s selected checkpoint (with the start, for a fine-tune) flown on the 100 confirmation episodes,
      full pipeline; kept counted up to the PID''s 49/100, then the lowest mean |d - d*| ships; ties: earliest step,
      lowest seed'
    baseline: pid kept 49/100, mean |d - d*| 1.06 m
    candidates:
    - run: ppo_ft_s0
      step: '0'
      selection_kept: 15/20
      kept: 71/100
      mean_abs_error_m: 2.79
      ships: false
    - run: ppo_ft_s1
      step: '60000'
      selection_kept: 12/20
      kept: 70/100
      mean_abs_error_m: 2.78
      ships: true
    - run: ppo_ft_s2
      step: '30000'
      selection_kept: 15/20
      kept: 73/100
      mean_abs_error_m: 2.98
      ships: false
  case_study:
    seed 0:
      projected nominal: 67/100 kept, median avg distance 9.54 m
      projected low_amp: 99/100 kept, median avg distance 8.17 m
      projected high_amp: 6/100 kept, median avg distance 13.76 m
      full nominal: 13/25 kept, median avg distance 9.30 m
      full low_amp: 25/25 kept, median avg distance 7.97 m
      full high_amp: 0/25 kept, median avg distance 13.57 m
    seed 1:
      projected nominal: 66/100 kept, median avg distance 9.19 m
      projected low_amp: 99/100 kept, median avg distance 7.44 m
      projected high_amp: 3/100 kept, median avg distance 13.91 m
      full nominal: 13/25 kept, median avg distance 9.64 m
      full low_amp: 25/25 kept, median avg distance 7.29 m
      full high_amp: 0/25 kept, median avg distance 13.81 m
    seed 2:
      projected nominal: 65/100 kept, median avg distance 9.38 m
      projected low_amp: 99/100 kept, median avg distance 7.91 m
      projected high_amp: 5/100 kept, median avg distance 14.01 m
      full nominal: 14/25 kept, median avg distance 9.94 m
      full low_amp: 25/25 kept, median avg distance 7.83 m
      full high_amp: 1/25 kept, median avg distance 14.05 m
  headline: selection kept 15/20, 12/20, 15/20 (mean |d - d*| 2.48-2.56 m); confirmation best 73/100, chose ppo_ft_s1
    at 60000 steps
regenerate:
  first: 'regenerate ppo_dw6bar seed 2 (its checkpoint at step 650000), or take it from git history: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/confirm/ppo_dw6bar_s2_650000/policy.pt
    > start.pt, and pass it as --init'
  train:
  - python studies/train_ppo.py --recipe authors --perception yolo_kcf --init docs/results/ppo/confirm/ppo_dw6bar_s2_650000/policy.pt
    --seed 0 --steps 150000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --out runs/ppo_ft_s0 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --perception yolo_kcf --init docs/results/ppo/confirm/ppo_dw6bar_s2_650000/policy.pt
    --seed 1 --steps 150000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --out runs/ppo_ft_s1 --no-tensorboard --quiet
  - python studies/train_ppo.py --recipe authors --perception yolo_kcf --init docs/results/ppo/confirm/ppo_dw6bar_s2_650000/policy.pt
    --seed 2 --steps 150000 --eval-every 30000 --set training.max_steps=1000 --set training.shaping=2.0 --set training.distance_weight=6
    --out runs/ppo_ft_s2 --no-tensorboard --quiet
  archived: git show 54e76b574a6aae1f73e9d544dd90ecd0832f38e8:docs/results/ppo/ft/s<seed>/policy.pt (and policy.json)
