# ArduCopter (SITL or a real vehicle with config/ardupilot/mavmpc.parm) from the ground: take off
# to 1.5 m, hover 20 s, a 2 m step in x (the paper's step, §7.4: no preview of the set point),
# hold 8 s, land; `mavmpc fly --arm --offboard` then disarms. The reference starts where the
# vehicle stands (fly's default --reference start). tests/sitl/ flies it with every controller.
description: ArduCopter take-off, 20 s hover, 2 m step in x, landing
vehicle: sitl_quad.yaml
duration_s: 50
seed: 1
control_rate_hz: 100
controller:
  lmpc:   # both MPCs (they share one cost): the velocity weight lowered for this airframe, which
          # the 2 m step then climbs 0.3 s faster (1.29 vs 1.64 s in `mavmpc run`, no overshoot)
    q_velocity: [12, 12, 25]
reference_preview: false
initial_state:
  on_ground: true
trajectory:
  type: step
  position_m: [0, 0, 1.5]
  yaw_deg: 0
  amplitude_m: [2, 0, 0]
  step_time_s: 20
  takeoff:
    speed_mps: 0.5
    acceleration_mps2: 1.0
    hold_s: 2.0
  land:
    speed_mps: 0.3
    acceleration_mps2: 1.0
    hold_s: 8.0
simulation:
  ground:
    height_m: 0
safety:
  max_position_error_m: 3.0
