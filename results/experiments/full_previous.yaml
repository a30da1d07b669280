name: full_previous
kind: ablation
purpose: the pipeline before camera motion (PipelineConfig.previous()) against the default, full pipeline
command: python studies/case_study.py --dist <dist> --perception yolo_kcf --set <override> --out results/ablations/full_previous/<dist>
overrides:
  env.pipeline: PipelineConfig.previous()
seeds:
  training: []
  selection: []
  evaluation:
    nominal:
    - 0
    - 24
    low_amp:
    - 0
    - 24
    high_amp:
    - 0
    - 24
selection_rule: 'chooses nothing: an ablation'
result:
  nominal:
    pid:
      variant: 14/25 kept, median avg distance 8.35 m
      default: 14/25 kept, median avg distance 8.35 m
    ekf_ibvs:
      variant: 16/25 kept, median avg distance 8.08 m
      default: 16/25 kept, median avg distance 8.09 m
    mpc:
      variant: 21/25 kept, median avg distance 8.94 m
      default: 25/25 kept, median avg distance 8.95 m
    ppo:
      variant: 21/25 kept, median avg distance 10.48 m
      default: 21/25 kept, median avg distance 10.22 m
  low_amp:
    pid:
      variant: 25/25 kept, median avg distance 8.20 m
      default: 25/25 kept, median avg distance 8.20 m
    ekf_ibvs:
      variant: 25/25 kept, median avg distance 8.11 m
      default: 25/25 kept, median avg distance 8.11 m
    mpc:
      variant: 25/25 kept, median avg distance 8.10 m
      default: 25/25 kept, median avg distance 8.10 m
    ppo:
      variant: 25/25 kept, median avg distance 5.81 m
      default: 25/25 kept, median avg distance 5.80 m
  high_amp:
    pid:
      variant: 6/25 kept, median avg distance 13.10 m
      default: 6/25 kept, median avg distance 13.22 m
    ekf_ibvs:
      variant: 8/25 kept, median avg distance 11.38 m
      default: 8/25 kept, median avg distance 11.31 m
    mpc:
      variant: 10/25 kept, median avg distance 15.48 m
      default: 8/25 kept, median avg distance 15.65 m
    ppo:
      variant: 4/25 kept, median avg distance 16.24 m
      default: 4/25 kept, median avg distance 16.25 m
  headline: 'nominal pid: 14/25 against 14/25; nominal ekf_ibvs: 16/25 against 16/25; nominal mpc: 21/25 against
    25/25; nominal ppo: 21/25 against 21/25; low_amp pid: 25/25 against 25/25; low_amp ekf_ibvs: 25/25 against 25/25;
    low_amp mpc: 25/25 against 25/25; low_amp ppo: 25/25 against 25/25; high_amp pid: 6/25 against 6/25; high_amp
    ekf_ibvs: 8/25 against 8/25; high_amp mpc: 10/25 against 8/25; high_amp ppo: 4/25 against 4/25'
regenerate:
  train:
  - none
report:
  block: before_camera_motion
  table: ablation
  label: before camera motion
  pairs:
    nominal:
      variant: results/ablations/full_previous/nominal
      default: results/ablations/full_default_25/nominal
    low_amp:
      variant: results/ablations/full_previous/low_amp
      default: results/ablations/full_default_25/low_amp
    high_amp:
      variant: results/ablations/full_previous/high_amp
      default: results/ablations/full_default_25/high_amp
