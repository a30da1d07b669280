vx:
  gain: 1.05081
  wn: 4.40384
  zeta: 0.8843
  delay: 0.04597
vy:
  gain: 1.05081
  wn: 4.40384
  zeta: 0.8843
  delay: 0.04597
vz:
  gain: 1.04699
  wn: 8.97996
  zeta: 1.44866
  delay: 0.0
yaw_rate:
  gain: 1.01951
  wn: 19.02569
  zeta: 0.54381
  delay: 0.0
