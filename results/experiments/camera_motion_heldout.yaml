name: camera_motion_heldout
kind: ablation
purpose: camera motion against the pipeline before it on the 100 confirmation episodes
command: python studies/case_study.py --dist <dist> --perception yolo_kcf --set <override> --out results/ablations/camera_motion_heldout/<dist>
overrides:
  env.pipeline: PipelineConfig.previous()
seeds:
  training: []
  selection: []
  evaluation:
    nominal:
    - 10100
    - 10199
    high_amp:
    - 10100
    - 10199
selection_rule: 'chooses nothing: an ablation'
result:
  nominal:
    ppo:
      variant: 70/100 kept, median avg distance 9.73 m
      default: 67/100 kept, median avg distance 9.55 m
  high_amp:
    mpc:
      variant: 35/100 kept, median avg distance 15.33 m
      default: 34/100 kept, median avg distance 15.20 m
  headline: 'nominal ppo: 70/100 against 67/100; high_amp mpc: 35/100 against 34/100'
regenerate:
  train:
  - none
report:
  block: camera_motion_heldout
  table: ablation
  label: before camera motion
  pairs:
    nominal:
      variant: results/ablations/camera_motion_heldout/previous/nominal
      default: results/ablations/camera_motion_heldout/default/nominal
    high_amp:
      variant: results/ablations/camera_motion_heldout/previous/high_amp
      default: results/ablations/camera_motion_heldout/default/high_amp
