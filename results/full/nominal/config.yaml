study:
  controllers:
  - pid
  - ekf_ibvs
  - mpc
  - ppo
  - distilled
  distribution: nominal
  episodes: 100
  max_steps: 1000
  perception: yolo_kcf
  hardware: none
  seed: 0
  workers: 2
  env: {}
  controller_config: {}
  save_episodes: none
  step_budget_s: 1.0
  executor: local
  ray_address: null
env:
  scenario:
    distribution: nominal
    altitude: 50.0
    target_ahead: 8.0
    desired_distance: 8.0
    max_steps: 1000
    lost_steps: 25
    dt: 0.1
    physics_hz: 240.0
    range_noise: 0.02
    limits:
      vx: 3.0
      vy: 3.0
      vz: 3.0
      yaw_rate_deg: 60.0
  camera:
    width: 400
    height: 300
    hfov_deg: 80.0
    mount_offset:
    - 0.1
    - 0.0
    - 0.0
    uptilt_deg: 0.0
    near: 0.3
    far: 1500.0
    renderer: tiny
    roi: true
  wind:
    enabled: true
    mean:
    - 0.0
    - 0.0
    - 0.0
    sigma_xy: 0.5
    sigma_z: 0.2
    tau: 3.0
  scenery:
    trees: 120
    bushes: 200
    radius: 320.0
    center:
    - 60.0
    - 0.0
    tree_height:
    - 4.0
    - 11.0
    ground_tile: 24.0
    ground_blur_distance: 150.0
    haze_distance: 1500.0
    sky_horizon:
    - 200
    - 214
    - 228
    sky_zenith:
    - 96
    - 142
    - 206
  sensing:
    size50_px: 3.63
    size_scale_px: 0.317
    p_max: 0.956
    border_power: 0.078
    occlusion_power: 0.078
    jitter_px: 0.52
    jitter_frac: 0.018
    false_positive_rate: 0.0089
    false_positive_size_px:
    - 6.0
    - 30.0
    confidence_threshold: 0.75
  reward:
    alpha_1: 1.0
    alpha_2: 0.5
    alignment_norm: half_diagonal
  observation:
    history: 5
    normalize: true
    range_scale: 50.0
  perception: yolo_kcf
  detector:
    name: yolo
    weights: ''
    backend: torch
    threads: 1
    threshold: 0.75
    options: {}
  pipeline:
    threshold: 0.75
    physics_px: 16.0
    physics_box_factor: 1.5
    apce_ratio: 0.4
    apce_min: 5.0
    apce_warmup: 3
    apce_window: 10
    appearance_min: 0.5
    appearance_pad: 2
    redetect_side: 96
    redetect_factor: 3.0
    velocity_smoothing: 0.0
    search_at_prediction: false
    ego_motion: true
    verify_every: 7
    verify_side: 96
    lost_search_after: 3
    lost_search_every: 2
  airframe: x450
  hardware: none
controllers:
  pid:
    class: controllers.pid:IbvsPid
    config:
      k_psi: 1.29
      ki_psi: 0.1
      kd_psi: 0.0458
      k_y: 2.38
      ki_y: 0.05
      kd_y: 0.1
      k_z: 2.47
      ki_z: 0.05
      kd_z: 0.0623
      k_x: 0.82
      ki_x: 0.05
      kd_x: 0.0912
      derivative_tau: 0.2
      hold_steps: 3
      search_yaw_fraction: 0.5
      search_climb_fraction: 0.5
      target_width: 0.57
  ekf_ibvs:
    class: controllers.ekf_ibvs:EkfIbvs
    config:
      k_psi: 1.5
      k_y: 0.8
      k_z: 1.5
      k_x: 0.8
      feedforward: 1.0
      search_yaw_fraction: 0.5
      estimator:
        accel_std: 2.5
        pixel_std: 1.0
        range_std_frac: 0.03
        range_std_min: 0.1
        box_range_std_frac: 0.12
        target_width: 0.57
        init_velocity_std: 4.0
        gate_probability: 0.999
        max_position_var: 25.0
        reinit_after: 3
        history_steps: 20
        latency: retrodiction
  mpc:
    class: controllers.mpc:Mpc
    config:
      horizon: 15
      step: 0.1
      tau_velocity: 0.32
      w_range: 1.0
      w_bearing: 20.0
      w_elevation: 20.0
      w_effort: 0.05
      w_rate: 0.5
      w_slack: 1000.0
      fov_margin: 0.8
      scheme: rti
      cold_iterations: 3
      solver: fatrop
      max_iter: 30
      tolerance: 0.001
      mu_init: 0.001
      budget_ms: 50.0
      realtime: false
      search_yaw_fraction: 0.5
      estimator:
        accel_std: 2.5
        pixel_std: 1.0
        range_std_frac: 0.03
        range_std_min: 0.1
        box_range_std_frac: 0.12
        target_width: 0.57
        init_velocity_std: 4.0
        gate_probability: 0.999
        max_position_var: 25.0
        reinit_after: 3
        history_steps: 20
        latency: retrodiction
  ppo:
    class: controllers.ppo:PpoPolicy
    config:
      policy: ''
      sample: false
  distilled:
    class: controllers.distilled:Distilled
    config:
      policy: ''
merged:
- controllers:
  - pid
  - ekf_ibvs
  - mpc
  - ppo
  distribution: nominal
  episodes: 100
  max_steps: 1000
  perception: yolo_kcf
  hardware: none
  seed: 0
  workers: 2
  env: {}
  controller_config: {}
  save_episodes: none
  step_budget_s: 1.0
  executor: local
  ray_address: null
- controllers:
  - distilled
  distribution: nominal
  episodes: 100
  max_steps: 1000
  perception: yolo_kcf
  hardware: none
  seed: 0
  workers: 2
  env: {}
  controller_config: {}
  save_episodes: none
  step_budget_s: 1.0
  executor: local
  ray_address: null
  metrics: []
