name: full_flowchart
kind: ablation
purpose: the paper's flowchart pipeline (PipelineConfig.paper()) against the default, full pipeline, nominal
command: python studies/case_study.py --dist <dist> --perception yolo_kcf --set <override> --out results/ablations/full_flowchart/<dist>
overrides:
  env.pipeline: PipelineConfig.paper()
seeds:
  training: []
  selection: []
  evaluation:
    nominal:
    - 0
    - 24
selection_rule: 'chooses nothing: an ablation'
result:
  nominal:
    pid:
      variant: 9/25 kept, median avg distance 9.14 m
      default: 14/25 kept, median avg distance 8.35 m
    ekf_ibvs:
      variant: 11/25 kept, median avg distance 8.39 m
      default: 16/25 kept, median avg distance 8.09 m
    mpc:
      variant: 10/25 kept, median avg distance 9.83 m
      default: 25/25 kept, median avg distance 8.95 m
  headline: 'nominal pid: 9/25 against 14/25; nominal ekf_ibvs: 11/25 against 16/25; nominal mpc: 10/25 against
    25/25'
regenerate:
  train:
  - none
report:
  block: flowchart
  table: ablation
  label: paper's flowchart
  pairs:
    nominal:
      variant: results/ablations/full_flowchart/nominal
      default: results/ablations/full_default_25/nominal
