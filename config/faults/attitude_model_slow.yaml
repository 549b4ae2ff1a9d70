# Fault campaign (docs/faults.md): wrong attitude-loop model, believed slower and weaker.
description: "The controllers' attitude-loop model (eq. 5) has tau 30 % longer and k 30 % smaller than the plant's identified values (the observer's model too). Lemniscate 3 m at 2.5 m/s. Expected: keeps flying with larger tracking error (the MPCs over-command attitude); PID does not use the model."
vehicle: ../vehicles/neo.yaml
duration_s: 14
seed: 1
trajectory:
  type: lemniscate
  center_m: [0, 0, 2]
  size_m: 3
  speed_mps: 2.5
  ramp_time_s: 2
safety:
  min_altitude_m: 0   # the ground
faults:
  model:
    time_constant_scale: 1.3
    gain_scale: 0.7
  assessment:
    max_error_m: 0.5
    recovery_band_m: 0.2
  expect:
    outcomes: [survived, degraded]
