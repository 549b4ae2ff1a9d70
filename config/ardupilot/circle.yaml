# ArduCopter from the ground: take off to 1.5 m, two loops of a 1 m circle at 1 m/s, land.
description: ArduCopter take-off, 1 m/s circle, landing
vehicle: sitl_quad.yaml
duration_s: 40
seed: 1
control_rate_hz: 100
controller:
  lmpc:   # both MPCs (they share one cost): the velocity weight lowered for this airframe, which
          # the 2 m step then climbs 0.3 s faster (1.29 vs 1.64 s in `mavmpc run`, no overshoot)
    q_velocity: [12, 12, 25]
initial_state:
  on_ground: true
trajectory:
  type: circle
  center_m: [0, 0, 1.5]
  radius_m: 1
  speed_mps: 1
  ramp_time_s: 1.5
  duration_s: 15.6     # ramp up, two loops, ramp down
  takeoff:
    speed_mps: 0.5
    acceleration_mps2: 1.0
    hold_s: 2.0
  land:
    speed_mps: 0.3
    acceleration_mps2: 1.0
    hold_s: 2.0
simulation:
  ground:
    height_m: 0
safety:
  max_position_error_m: 3.0
