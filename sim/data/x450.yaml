# A 450-class quadrotor (about 1 kg, 0.45 m motor-to-motor diagonal), X configuration.
# Physical constants of the model in sim/quadrotor.py, and the gains of its onboard autopilot.
# Sources: typical F450 frame with 10" props on 920 kV motors and a 3S battery
# (hover near 6100 rpm, thrust-to-weight about 2.2); inertia of a 1 kg frame of this span.
airframe:
  mass: 1.0                 # kg
  diagonal: 0.45            # m, motor to motor
  inertia: [0.0082, 0.0082, 0.0149]   # kg m^2, body x, y, z
  thrust_coeff: 6.0e-6      # N / (rad/s)^2
  torque_coeff: 1.0e-7      # N m / (rad/s)^2 (rotor drag torque)
  motor_speed_max: 950.0    # rad/s -> 5.4 N per motor, thrust-to-weight 2.2
  motor_speed_min: 100.0    # rad/s, idle
  motor_time_constant: 0.03 # s, first-order lag of rotor speed
  drag_linear: 0.05         # N / (m/s), body drag, linear part
  drag_quadratic: 0.03      # N / (m/s)^2, body drag, 0.5 rho Cd A
  rotor_radius: 0.127       # m (10" props), drawn and used for the projected box
  body_half_extents: [0.07, 0.07, 0.04]  # m, central hub
autopilot:
  velocity_rate_hz: 48.0    # outer loop, as PX4 runs position control at tens of Hz
  vel_p_xy: 2.2             # 1/s
  vel_i_xy: 0.6             # 1/s^2
  vel_p_z: 3.0
  vel_i_z: 1.0
  vel_i_limit: 2.0          # m/s^2, integrator clamp
  tilt_max_deg: 35.0
  att_p_rp: 7.0             # 1/s, roll/pitch
  att_p_yaw: 2.0             # 1/s
  rate_p_rp: 22.0           # 1/s (scaled by inertia)
  rate_p_yaw: 15.0
  rate_max_rp_deg: 220.0
  rate_max_yaw_deg: 120.0
