description: "The paper's case study 2, low amplitude: A ~ N(1, 1) m/s, f ~ N(0.1, 0.05) Hz."
target: sine
parameters:
  amp_mean: 1.0
  amp_std: 1.0
  freq_mean: 0.1
  freq_std: 0.05
