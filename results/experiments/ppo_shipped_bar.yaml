name: ppo_shipped_bar
kind: shipped_policy_bar
purpose: the shipped policy against the project's bar, on the case-study seeds and on three 100-episode held-out
  sets
command: python studies/case_study.py --dist nominal --controllers pid,ppo --seed {first} --episodes 100 --no-plots
  --out results/ppo/heldout/<set>
overrides: {}
seeds:
  training: []
  selection: []
  evaluation:
    case_study:
    - 0
    - 24
    confirmation:
    - 10100
    - 10199
    second_look:
    - 10200
    - 10299
    fresh:
    - 10300
    - 10399
selection_rule: 'chooses nothing: reported beside the bar whatever it shows'
bar:
  median_avg_distance_m:
    nominal: 10.0
    low_amp: 9.0
  kept: at least the PID's on the same episodes
  seeds:
  - 0
  - 24
heldout_sets:
- label: confirmation (took part in choosing it)
  seeds:
  - 10100
  - 10199
  ppo: results/ppo/heldout/confirmation/ppo
  pid: results/ppo/heldout/confirmation/pid
  policy_sha256: e00f96d58bb4e202577071dba9351183448c1d5c46881154eecad69c768dc546
  flown_as: 'docs/results/ppo/confirm_ftd6/ppo_ftd6_s0_0/policy.pt: the same tensors'
- label: second look (took part in choosing it)
  seeds:
  - 10200
  - 10299
  ppo: results/ppo/heldout/second_look/ppo
  pid: results/ppo/heldout/second_look/pid
  policy_sha256: e00f96d58bb4e202577071dba9351183448c1d5c46881154eecad69c768dc546
  flown_as: the default policy (study.json records its sha256)
- label: fresh (chooses nothing)
  seeds:
  - 10300
  - 10399
  ppo: results/ppo/heldout/fresh
  pid: results/ppo/heldout/fresh
  policy_sha256: e00f96d58bb4e202577071dba9351183448c1d5c46881154eecad69c768dc546
  flown_as: the default policy (study.json records its sha256)
result:
  fresh:
    ppo: 81/100 kept, median avg distance 8.83 m
    pid: 70/100 kept, median avg distance 8.20 m
  headline: 'fresh 10300-10399: 81/100 kept, median avg distance 8.83 m against the PID''s 70/100'
regenerate:
  train:
  - 'none: it flies controllers.ppo.SHIPPED_POLICY'
