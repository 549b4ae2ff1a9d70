# A 1 kg X-configuration quadrotor (450-class frame; rotor constants of a Hummingbird-class
# motor/propeller pair). Shows that nothing in mavmpc is tied to six rotors.
name: quad_x
mass_kg: 1.0
inertia_kgm2: [0.0049, 0.0049, 0.0088]
layout: quad_x
arm_length_m: 0.17
thrust_constant: 8.54858e-6
moment_constant_m: 0.016
motor_time_constant_s: 0.0125
rotor_speed_min_radps: 100.0
rotor_speed_max_radps: 838.0
rotor_drag_coefficient: 0.012
body_drag_coefficient: 0.0

attitude_model:
  roll_time_constant_s: 0.12
  pitch_time_constant_s: 0.12
  roll_gain: 1.0
  pitch_gain: 1.0

limits:
  roll_max_deg: 35
  pitch_max_deg: 35
  yaw_rate_max_deg_s: 120
  thrust_min_n: 3.0
  thrust_max_n: 20.0

attitude_controller:
  rate_hz: 1000
  roll_p: 8.5
  pitch_p: 8.5
  roll_command_scale: 1.0
  pitch_command_scale: 1.0
  rate_p_roll: 40.0
  rate_p_pitch: 40.0
  rate_p_yaw: 12.0
  rate_d: 0.0

mavlink:                      # SET_ATTITUDE_TARGET throttle map (mavmpc fly / mavmpc sim)
  # T/T_full = f u^2 + (1 - f) u (PX4's THR_MDL_FAC = f). ESCs here command rotor speed, thrust
  # grows with its square: f = 1, and the hover throttle is sqrt(m g / max rotor thrust).
  thrust_model_factor: 1.0
  hover_throttle: 0.639       # sqrt(9.81 N / 24.0 N)
