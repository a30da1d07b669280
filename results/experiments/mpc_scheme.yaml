name: mpc_scheme
kind: ablation
purpose: the MPC's real-time iteration (one Gauss-Newton QP per step, the default) against the NLP solved to convergence by fatrop each step, projected perception, seeds 0-99 of each distribution
command: python studies/case_study.py --dist <dist> --controllers mpc --perception projected --episodes 100 --no-plots --out results/ablations/mpc_scheme/rti/<dist>
default_source: 'results/ablations/mpc_scheme/nlp/<dist> is the projected case study flown at commit fa9a085, whose MPC solved the NLP to convergence: its MPC episodes are what --set mpc.scheme=nlp flies on this tree (seeds 0-5 of nominal re-flown: every metric equal to the six decimals of episodes.csv)' 
overrides:
  mpc.scheme: rti (variant) | nlp (default)
seeds:
  training: []
  selection: []
  evaluation:
    nominal: [0, 99]
    low_amp: [0, 99]
    high_amp: [0, 99]
selection_rule: 'chooses nothing: an ablation; the rule, fixed before the flights: the real-time iteration stays the default if on no distribution it keeps significantly fewer episodes (exact McNemar, p < 0.05) nor more than 3 fewer'
result:
  nominal:
    mpc:
      variant: 96/100 kept, median avg distance 8.24 m, act() median 1.37 ms
      default: 92/100 kept, median avg distance 8.25 m, act() median 7.52 ms
  low_amp:
    mpc:
      variant: 100/100 kept, median avg distance 8.10 m, act() median 1.18 ms
      default: 100/100 kept, median avg distance 8.10 m, act() median 6.60 ms
  high_amp:
    mpc:
      variant: 53/100 kept, median avg distance 15.35 m, act() median 1.52 ms
      default: 53/100 kept, median avg distance 15.20 m, act() median 3.21 ms
  headline: 'kept 96/100, 100/100, 53/100 (nominal, low_amp, high_amp) against 92, 100, 53: no loss (McNemar p 0.87, 1, 1 after Holm); the act() times were measured on machines under different loads, see the speed comparison'
  chosen: real-time iteration stays the default
regenerate:
  train:
  - none
report:
  block: mpc_scheme
  table: ablation
  label: real-time iteration
  baseline: NLP to convergence
  pairs:
    nominal:
      variant: results/ablations/mpc_scheme/rti/nominal
      default: results/ablations/mpc_scheme/nlp/nominal
    low_amp:
      variant: results/ablations/mpc_scheme/rti/low_amp
      default: results/ablations/mpc_scheme/nlp/low_amp
    high_amp:
      variant: results/ablations/mpc_scheme/rti/high_amp
      default: results/ablations/mpc_scheme/nlp/high_amp
