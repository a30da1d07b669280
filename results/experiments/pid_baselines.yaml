name: pid_baselines
kind: baseline
purpose: 'the PID on the PPO selection and confirmation seeds: the bars the selection rules use'
command: python studies/case_study.py --dist nominal --controllers pid --seed {seed} --episodes {episodes} --perception
  {perception} --no-plots --out runs/<name>
overrides: {}
seeds:
  training: []
  selection:
  - 10000
  - 10019
  evaluation:
    confirmation:
    - 10100
    - 10199
selection_rule: 'none: a baseline'
result:
  heldout_pid:
    label: selection seeds, projected
    seed: 10000
    episodes: 20
    perception: projected
    pid: 12/20 kept, median avg distance 8.21 m
    ppo: 15/20 kept, median avg distance 9.54 m
    pid_kept: 12
    pid_mean_abs_error_m: 1.184
  heldout_full:
    label: selection seeds, full
    seed: 10000
    episodes: 20
    perception: yolo_kcf
    pid: 11/20 kept, median avg distance 8.21 m
    ppo: 15/20 kept, median avg distance 9.46 m
    pid_kept: 11
    pid_mean_abs_error_m: 1.082
  confirm_pid:
    label: confirmation seeds, projected
    seed: 10100
    episodes: 100
    perception: projected
    pid: 48/100 kept, median avg distance 8.41 m
    pid_kept: 48
    pid_mean_abs_error_m: 1.117
  confirm_pid_full:
    label: confirmation seeds, full
    seed: 10100
    episodes: 100
    perception: yolo_kcf
    pid: 49/100 kept, median avg distance 8.54 m
    pid_kept: 49
    pid_mean_abs_error_m: 1.058
  headline: the PID keeps 12/20 selection episodes (the selection bar 0.6) and 49/100 confirmation episodes, full
    pipeline
regenerate:
  train:
  - 'none: the PID is not trained'
