name: perception_ego_tuning
kind: tuning_sweep
purpose: the YOLO-KCF tracker's camera-motion settings, chosen on the development sequences only
command: python studies/perception_study.py --data data/detector/dev --trackers yolo,yolo_kcf,yolo_kcf_ego --ego-set
  KEY=VALUE [--kcf-set KEY=VALUE] --out results/ablations/ego_tuning/<setting>
overrides:
  app07: appearance_min=0.7
  app08: appearance_min=0.8
  default: the default thresholds, no verification
  lost1: lost_search_every=1
  lost2: lost_search_every=2
  lost3: lost_search_every=3
  lost4: lost_search_every=4
  max_window_64: kcf max_window=64
  min_window_64: kcf min_window=64
  p12_f1: physics_px=12, physics_box_factor=1.0
  p6_f05: physics_px=6, physics_box_factor=0.5
  p8_f075: physics_px=8, physics_box_factor=0.75
  p8_pred: physics_px=8, physics_box_factor=0.75, search_at_prediction=true
  pred: search_at_prediction=true
  scale_102: kcf scale_step=1.02
  scale_105: kcf scale_step=1.05
  side96_v5: verify_side=96, verify_every=5
  side96_v6: verify_side=96, verify_every=6
  side96_v7: verify_side=96, verify_every=7
  side96_v8: verify_side=96, verify_every=8
  v10: verify_every=10
  v5: verify_every=5
  v6: verify_every=6
  v7: verify_every=7
  v8: verify_every=8
  verify_side64: verify_side=64
  verify_side96: verify_side=96
  window_base: kcf windows as before
seeds:
  training: []
  selection:
  - 800000
  evaluation:
    development_sequences:
    - 800000
selection_rule: keep the development mean RMSE at or below 2.5 px and lose no more frames than YOLO alone; among
  those, the setting that saves the most YOLO calls
result:
  yolo_alone:
    yolo_calls_per_frame: 1.0
    mean_rmse_px: 0.56
    max_rmse_px: 0.6
    frames_lost_pct: 1.58
  settings:
    app07:
      setting: appearance_min=0.7
      yolo_calls_per_frame: 0.256
      mean_rmse_px: 9.65
      max_rmse_px: 38.9
      frames_lost_pct: 0.46
    app08:
      setting: appearance_min=0.8
      yolo_calls_per_frame: 0.431
      mean_rmse_px: 4.99
      max_rmse_px: 39.2
      frames_lost_pct: 0.62
    default:
      setting: the default thresholds, no verification
      yolo_calls_per_frame: 0.16
      mean_rmse_px: 11.12
      max_rmse_px: 50.9
      frames_lost_pct: 0.15
    lost1:
      setting: lost_search_every=1
      yolo_calls_per_frame: 0.287
      mean_rmse_px: 1.7
      max_rmse_px: 6.4
      frames_lost_pct: 0.15
    lost2:
      setting: lost_search_every=2
      yolo_calls_per_frame: 0.288
      mean_rmse_px: 1.61
      max_rmse_px: 5.5
      frames_lost_pct: 0.23
    lost3:
      setting: lost_search_every=3
      yolo_calls_per_frame: 0.288
      mean_rmse_px: 1.68
      max_rmse_px: 6.4
      frames_lost_pct: 0.23
    lost4:
      setting: lost_search_every=4
      yolo_calls_per_frame: 0.288
      mean_rmse_px: 1.61
      max_rmse_px: 5.5
      frames_lost_pct: 0.23
    max_window_64:
      setting: kcf max_window=64
      yolo_calls_per_frame: 0.289
      mean_rmse_px: 1.61
      max_rmse_px: 5.5
      frames_lost_pct: 0.25
    min_window_64:
      setting: kcf min_window=64
      yolo_calls_per_frame: 0.292
      mean_rmse_px: 1.75
      max_rmse_px: 6.1
      frames_lost_pct: 0.27
    p12_f1:
      setting: physics_px=12, physics_box_factor=1.0
      yolo_calls_per_frame: 0.154
      mean_rmse_px: 13.67
      max_rmse_px: 50.9
      frames_lost_pct: 0.15
    p6_f05:
      setting: physics_px=6, physics_box_factor=0.5
      yolo_calls_per_frame: 0.16
      mean_rmse_px: 11.31
      max_rmse_px: 58.3
      frames_lost_pct: 0.23
    p8_f075:
      setting: physics_px=8, physics_box_factor=0.75
      yolo_calls_per_frame: 0.156
      mean_rmse_px: 12.96
      max_rmse_px: 58.3
      frames_lost_pct: 0.17
    p8_pred:
      setting: physics_px=8, physics_box_factor=0.75, search_at_prediction=true
      yolo_calls_per_frame: 0.157
      mean_rmse_px: 7.37
      max_rmse_px: 41.5
      frames_lost_pct: 0.12
    pred:
      setting: search_at_prediction=true
      yolo_calls_per_frame: 0.152
      mean_rmse_px: 7.88
      max_rmse_px: 42.3
      frames_lost_pct: 0.17
    scale_102:
      setting: kcf scale_step=1.02
      yolo_calls_per_frame: 0.289
      mean_rmse_px: 1.69
      max_rmse_px: 6.6
      frames_lost_pct: 0.21
    scale_105:
      setting: kcf scale_step=1.05
      yolo_calls_per_frame: 0.295
      mean_rmse_px: 1.7
      max_rmse_px: 6.5
      frames_lost_pct: 0.21
    side96_v5:
      setting: verify_side=96, verify_every=5
      yolo_calls_per_frame: 0.29
      mean_rmse_px: 1.6
      max_rmse_px: 5.5
      frames_lost_pct: 0.25
    side96_v6:
      setting: verify_side=96, verify_every=6
      yolo_calls_per_frame: 0.263
      mean_rmse_px: 1.91
      max_rmse_px: 7.0
      frames_lost_pct: 0.31
    side96_v7:
      setting: verify_side=96, verify_every=7
      yolo_calls_per_frame: 0.244
      mean_rmse_px: 2.21
      max_rmse_px: 8.4
      frames_lost_pct: 0.29
    side96_v8:
      setting: verify_side=96, verify_every=8
      yolo_calls_per_frame: 0.229
      mean_rmse_px: 2.71
      max_rmse_px: 11.2
      frames_lost_pct: 0.35
    v10:
      setting: verify_every=10
      yolo_calls_per_frame: 0.211
      mean_rmse_px: 3.27
      max_rmse_px: 14.4
      frames_lost_pct: 0.17
    v5:
      setting: verify_every=5
      yolo_calls_per_frame: 0.287
      mean_rmse_px: 1.7
      max_rmse_px: 6.4
      frames_lost_pct: 0.15
    v6:
      setting: verify_every=6
      yolo_calls_per_frame: 0.26
      mean_rmse_px: 1.96
      max_rmse_px: 7.0
      frames_lost_pct: 0.31
    v7:
      setting: verify_every=7
      yolo_calls_per_frame: 0.243
      mean_rmse_px: 2.28
      max_rmse_px: 9.3
      frames_lost_pct: 0.25
    v8:
      setting: verify_every=8
      yolo_calls_per_frame: 0.228
      mean_rmse_px: 2.65
      max_rmse_px: 11.2
      frames_lost_pct: 0.29
    verify_side64:
      setting: verify_side=64
      yolo_calls_per_frame: 0.287
      mean_rmse_px: 1.7
      max_rmse_px: 6.9
      frames_lost_pct: 0.42
    verify_side96:
      setting: verify_side=96
      yolo_calls_per_frame: 0.289
      mean_rmse_px: 1.6
      max_rmse_px: 5.5
      frames_lost_pct: 0.23
    window_base:
      setting: kcf windows as before
      yolo_calls_per_frame: 0.288
      mean_rmse_px: 1.61
      max_rmse_px: 5.5
      frames_lost_pct: 0.23
  headline: 28 settings; verify_every 5-7 qualify (RMSE 1.7-2.28 px at 0.287-0.243 YOLO calls a frame); lost_search_every
    2
regenerate:
  train:
  - 'none: a tuning sweep; the detector is perception/data/yolo_tiny.pt'
