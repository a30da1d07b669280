name: perception_ablation
kind: ablation
purpose: the tracker's settings before camera motion against verification every 5th KCF frame, on the evaluation
  sequences
command: python studies/perception_study.py --data data/detector/eval --trackers yolo,yolo_kcf,yolo_kcf_ego --out
  results/ablations/perception_ablation/<setting>
overrides:
  previous_settings: PipelineConfig.previous()
  verify_every5: verify_every=5
seeds:
  training: []
  selection: []
  evaluation:
    evaluation_sequences: data/detector/eval
selection_rule: 'chooses nothing: measured after the choice'
result:
  previous_settings:
    yolo_calls_per_frame: 0.29
    mean_rmse_px: 1.28
    max_rmse_px: 3.3
    frames_lost_pct: 1.85
  verify_every5:
    yolo_calls_per_frame: 0.288
    mean_rmse_px: 1.31
    max_rmse_px: 3.6
    frames_lost_pct: 1.88
  headline: 'previous_settings: RMSE 1.28 px, 0.29 YOLO calls a frame; verify_every5: RMSE 1.31 px, 0.288 YOLO calls
    a frame'
regenerate:
  train:
  - none
