# Every section of a scenario, with an inline vehicle (a fuzz seed).
name: everything
description: circle in gusty wind with every setting given
duration_s: 4
seed: 7
control_rate_hz: 100
reference_preview: true
vehicle:
  name: inline_quad
  mass_kg: 1.0
  inertia_kgm2: [0.0049, 0, 0, 0, 0.0049, 0, 0, 0, 0.0088]
  layout: quad_plus
  arm_length_m: 0.17
  thrust_constant: 8.54858e-6
  moment_constant_m: 0.016
  motor_time_constant_s: 0.0125
  rotor_speed_min_radps: 100
  rotor_speed_max_radps: 838
  rotor_drag_coefficient: 0.012
  body_drag_coefficient: 0.01
  attitude_model: {roll_time_constant_s: 0.12, pitch_time_constant_s: 0.12, roll_gain: 1, pitch_gain: 1}
  limits: {roll_max_deg: 35, pitch_max_deg: 35, yaw_rate_max_deg_s: 120, thrust_min_n: 3, thrust_max_n: 20}
  attitude_controller: {rate_hz: 1000, roll_p: 10, pitch_p: 10, roll_command_scale: 1, pitch_command_scale: 1, rate_p_roll: 35, rate_p_pitch: 35, rate_p_yaw: 12, rate_d: 0.1}
trajectory:
  type: circle
  center_m: [0, 0, 1]
  radius_m: 1.5
  speed_mps: 2
  ramp_time_s: 1
  duration_s: 4
  start_angle_deg: 30
  direction: cw
  yaw_mode: tangent
simulation: {rate_hz: 1000}
wind:
  mean_mps: [3, -1, 0]
  turbulence_intensity_mps: 0.5
  turbulence_correlation_time_s: 2
  gusts:
    - {start_s: 1, duration_s: 0.5, velocity_mps: [0, 4, 0]}
sensor:
  rate_hz: 100
  latency_s: 0.01
  position_noise_m: 0.002
  velocity_noise_mps: 0.01
  attitude_noise_rad: 0.001
  body_rate_noise_radps: 0.01
  position_bias_m: [0.01, 0, 0]
  velocity_bias_mps: [0, 0, 0]
  attitude_bias_rad: [0, 0.01, 0]
  body_rate_bias_radps: [0, 0, 0]
metrics: {start_s: 1}
safety: {max_position_error_m: 5, max_tilt_deg: 70}
disturbance: {force_n: [0.5, 0, 0]}
observer:
  enabled: true
  position_noise_m: 0.01
  velocity_noise_mps: 0.05
  attitude_noise_rad: 0.01
  position_process_noise: 0.001
  velocity_process_noise: 0.01
  attitude_process_noise: 0.001
  force_random_walk_n: 0.5
  initial_force_std_n: 2
  max_force_n: 20
  max_gap_s: 0.1
  calibration_duration_s: 0.5
  force_offset_n: [0, 0, 0]
  estimate_velocity_bias: true
  velocity_bias_random_walk_mps: 0.002
  initial_velocity_bias_std_mps: 0.05
  max_velocity_bias_mps: 0.5
  integral: {enabled: true, gain_per_s2: 0.5, ball_radius_m: 0.3, limit_n: 3}
controller:
  pid:
    position_p: [2, 2, 3]
    velocity_p: [3, 3, 4]
    velocity_i: [0.1, 0.1, 0.2]
    velocity_d: [0, 0, 0]
    integral_limit_mps2: [1, 1, 1]
    max_horizontal_speed_mps: 5
    max_vertical_speed_mps: 2
    tilt_max_deg: 30
    yaw_gain_per_s: 2
    use_feedforward: true
  lmpc:
    horizon_steps: 10
    dt_s: 0.1
    q_position: [20, 20, 30]
    q_velocity: [5, 5, 5]
    q_attitude: [1, 1]
    r_command: [20, 20, 1]
    r_delta_command: [1, 1, 0]
    yaw_gain_per_s: 2
    qp_max_iterations: 50
    qp_tolerance: 1e-8
  nmpc:
    integrator: gauss_legendre4
    integrator_substeps: 2
    sqp_iterations: 2
    sqp_converge: false
    sqp_step_tolerance: 1e-4
    qp_max_iterations: 50
    qp_tolerance: 1e-8
    trust_region_angle_rad: 0.4
