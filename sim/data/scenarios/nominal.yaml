description: "The paper's case study 1: sine amplitude A ~ N(5, 1) m/s, frequency f ~ N(0.1, 0.05) Hz, plane XY or YZ 50/50."
target: sine
parameters:
  amp_mean: 5.0
  amp_std: 1.0
  freq_mean: 0.1
  freq_std: 0.05
