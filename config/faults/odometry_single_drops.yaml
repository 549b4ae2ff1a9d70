# Fault campaign (docs/faults.md): random loss of single odometry messages.
description: "20 % of odometry messages lost at random on a 2 m circle at 1.5 m/s. Expected: keeps flying; the observer predicts over the missing messages and the controllers use the last state (never older than a few ticks, far below the watchdog's 0.2 s)."
vehicle: ../vehicles/neo.yaml
duration_s: 12
seed: 1
trajectory:
  type: circle
  center_m: [0, 0, 2]
  radius_m: 2
  speed_mps: 1.5
  ramp_time_s: 2
safety:
  min_altitude_m: 0   # the ground
faults:
  odometry:
    drop_probability: 0.2
  assessment:
    max_error_m: 0.3
    recovery_band_m: 0.15
  expect:
    outcomes: [survived]
