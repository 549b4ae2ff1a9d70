# AscTec NEO hexacopter, the vehicle of Kamel, Burri & Siegwart (IFAC 2017).
# Attitude-loop model and limits: the paper's Table 2. Geometry: NEO-class values.
# Units are SI; angles only in degrees under keys ending in _deg.
name: neo
mass_kg: 3.42
# Principal moments [kg m^2]. The widely copied NEO value I_zz = 0.1489 breaks the triangle
# inequality I_xx + I_yy >= I_zz that every rigid body satisfies, so it is not used.
inertia_kgm2: [0.0609, 0.0688, 0.129]
layout: hexa_x              # quad_x | quad_plus | hexa_x | hexa_plus
arm_length_m: 0.2895
thrust_constant: 1.269e-5   # k_n [N s^2/rad^2]: F_i = k_n n_i^2 (eq. 2a)
moment_constant_m: 0.016754 # k_m [m]: M_i = (-1)^(i-1) k_m F_i (eq. 2b)
motor_time_constant_s: 0.0182
rotor_speed_min_radps: 100.0
rotor_speed_max_radps: 1047.2
rotor_drag_coefficient: 0.01  # k_D [s/m]: F_aero = f_T diag(k_D, k_D, 0) R^T v_rel (eq. 3b)
body_drag_coefficient: 0.0    # optional quadratic body drag [N s^2/m^2]

attitude_model:               # first-order closed-loop response, eq. (5), Table 2
  roll_time_constant_s: 0.1901
  pitch_time_constant_s: 0.1721
  roll_gain: 0.91
  pitch_gain: 0.96

limits:                       # the input set U of eq. (7), Table 2
  roll_max_deg: 45
  pitch_max_deg: 45
  yaw_rate_max_deg_s: 90
  thrust_min_n: 13.5
  thrust_max_n: 40.3

attitude_controller:          # the vehicle's own low-level controller (simulated autopilot)
  rate_hz: 1000
  roll_p: 5.45                # desired rate per rad of attitude error [1/s]
  pitch_p: 6.0
  roll_command_scale: 0.91    # steady-state attitude per commanded attitude
  pitch_command_scale: 0.96
  rate_p_roll: 30.0           # rate-loop bandwidth [1/s]
  rate_p_pitch: 30.0
  rate_p_yaw: 10.0
  rate_d: 0.0

mavlink:                      # SET_ATTITUDE_TARGET throttle map (mavmpc fly / mavmpc sim)
  # T/T_full = f u^2 + (1 - f) u (PX4's THR_MDL_FAC = f). ESCs here command rotor speed, thrust
  # grows with its square: f = 1, and the hover throttle is sqrt(m g / max rotor thrust).
  thrust_model_factor: 1.0
  hover_throttle: 0.634       # sqrt(33.55 N / 83.5 N)
