# The shipped student's recipe: DAgger from the oracle on the paper's three distributions and the
# new targets, projected perception, 1000-step episodes (as the case studies).
seed: 0
iterations: 12
mixture:            # episodes per iteration, by distribution
  nominal: 10
  low_amp: 4
  high_amp: 16
  evasive_medium: 4
  figure_eight: 3
  helix: 3
  smooth_random: 4
beta:               # the expert's share of the flown commands: initial * decay ** iteration
  initial: 1.0
  decay: 0.5
max_steps: 1000
perception: projected
observation:
  history: 10
  unseen_cap: 3.0
network:
  hidden: [256, 256]
  activation: relu
fit:
  epochs: 4
  batch_size: 512
  learning_rate: 5.0e-4
selection:
  seed: 50000         # seeds 50000.. : apart from the case studies' 0-99 and the held-out 40000-40099
  episodes: 30        # per distribution
  distributions: [nominal, low_amp, high_amp]
  candidates: 6       # the last iterations' students, flown and compared by the rule below
