name: distilled_dagger
kind: distillation
purpose: 'a student that sees only the perceived box, range and odometry, trained with DAgger from the privileged oracle, against the MPC on held-out episodes (seeds 40000-40099, flown once after the choice)'
command: 'chasebench train-distilled --out runs/distilled; chasebench evaluate-distilled runs/distilled; chasebench ship-distilled runs/distilled; then chasebench case-study --dist <dist> --episodes 100 --seed 40000 --perception projected --controllers mpc,distilled --out results/distilled/projected/<dist> and the same with --episodes 25 --perception yolo_kcf --out results/distilled/full/<dist>'
overrides:
  recipe: studies/distill/recipes/dagger.yaml (seed 0, 12 iterations of 44 episodes, beta 1 halving per iteration, MLP 256-256 ReLU, 10-step history)
seeds:
  training: [0]
  selection: [50000, 50029]
  evaluation:
    nominal: [40000, 40099]
    low_amp: [40000, 40099]
    high_amp: [40000, 40099]
selection_rule: 'fixed in studies/distill/recipe.py before any candidate flew: the last 6 iterations each fly 30 projected episodes per distribution (nominal, low_amp, high_amp) from seed 50000; most kept summed wins, ties to the lower mean of the median mean |d - d*|, then the later iteration. Done-when fixed by the issue before the held-out flights: nominal and high_amp kept >= the MPC''s minus 2 and exact McNemar p >= 0.05; low_amp >= 98 of 100; median average distance within 1.0 m of the MPC''s'
result:
  training: '12 iterations, 457311 labelled states, 854 s of DAgger on 2 cores (rollouts and fitting) plus about 4 min of selection; the oracle''s QP failed on 98 of the labelled states (labelled with a zero command)'
  selection: 'iterations 6-11 kept 78, 82, 79, 80, 75, 75 of 90; iteration 7 chosen (nominal 30, low_amp 30, high_amp 22 of 30); the MPC on the same seeds kept 29, 30, 17'
  nominal: 'distilled 100/100, mpc 99/100 (only mpc 0, only distilled 1, McNemar p 1.0); median avg distance 8.28 m against 8.22 m'
  low_amp: 'distilled 100/100, mpc 100/100; median avg distance 8.09 m against 8.09 m'
  high_amp: 'distilled 65/100, mpc 62/100 (only mpc 8, only distilled 11, exact McNemar p 0.65, 0.97 after Holm over the study''s tests); median avg distance 13.8 m against 14.7 m'
  headline: 'held-out projected, 100 episodes each: distilled kept 100, 100, 65 against the MPC''s 99, 100, 62 (nominal, low_amp, high_amp), no difference significant'
regenerate:
  train:
  - chasebench train-distilled --out runs/distilled
  - chasebench evaluate-distilled runs/distilled
  - chasebench ship-distilled runs/distilled
