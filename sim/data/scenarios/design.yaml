description: "The design point the baseline's gains are tuned at: A = 5 m/s, f = 0.1 Hz exactly, plane 50/50."
target: sine
parameters:
  amp_mean: 5.0
  amp_std: 0.0
  freq_mean: 0.1
  freq_std: 0.0
