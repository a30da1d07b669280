name: camera_motion_losses
kind: ablation
purpose: why the high_amp MPC lost its targets, before camera motion and after (episode logs)
command: python -m studies.tools.why_lost <episode logs> --out results/ablations/camera_motion_losses
overrides: {}
seeds:
  training: []
  selection: []
  evaluation:
    case_study:
    - 0
    - 24
selection_rule: 'chooses nothing: a diagnosis'
result:
  previous:
    kept: '10'
    lost_left_view: '15'
    lost_missed_in_view: '0'
  default:
    kept: '8'
    lost_left_view: '17'
    lost_missed_in_view: '0'
  headline: 'previous: 10/25 kept, 15 lost by leaving the view; default: 8/25 kept, 17 lost by leaving the view'
regenerate:
  train:
  - none
report:
  block: camera_motion_losses
  table: loss_summary
  source: results/ablations/camera_motion_losses/why_lost.json
