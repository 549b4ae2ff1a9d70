# ArduPilot SITL's built-in X quadrotor (`arducopter --model quad`, libraries/SITL/SIM_Frame.cpp:
# 1.5 kg, 0.4 m diagonal, hover at 0.39 of throttle output) as `mavmpc fly` sees it through
# ArduCopter's attitude controller. The attitude model is the one `mavmpc sysid` identifies on
# it from its own dataflash log (k 1.014, tau 0.146 s, delay 0.040 s; docs/sysid.md). The
# rotor section only matters to `mavmpc run`/`sim` on this file.
name: arducopter_sitl_quad
mass_kg: 1.5
inertia_kgm2: [0.015, 0.015, 0.027]
layout: quad_x
arm_length_m: 0.2
thrust_constant: 8.54858e-6
moment_constant_m: 0.016
motor_time_constant_s: 0.02
rotor_speed_min_radps: 100.0
rotor_speed_max_radps: 1000.0
rotor_drag_coefficient: 0.012
body_drag_coefficient: 0.0

attitude_model:
  roll_time_constant_s: 0.146
  pitch_time_constant_s: 0.146
  roll_gain: 1.014
  pitch_gain: 1.014
  delay_s: 0.04

limits:
  roll_max_deg: 25
  pitch_max_deg: 25
  yaw_rate_max_deg_s: 90
  thrust_min_n: 3.0
  thrust_max_n: 30.0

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

mavlink:
  # ArduPilot linearises its thrust curve (MOT_THST_EXPO), so the set-point's throttle is
  # proportional to thrust: factor 0. The hover throttle is what ArduPilot learns in flight
  # (MOT_THST_HOVER after a hover; `mavmpc fly` reads it and warns when it differs by > 20 %).
  thrust_model_factor: 0.0
  hover_throttle: 0.36
