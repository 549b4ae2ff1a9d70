# Fault campaign (docs/faults.md): wrong attitude-loop model, believed faster and stronger.
description: "The controllers' attitude-loop model (eq. 5) has tau 30 % shorter and k 30 % larger than the plant's (observer too). Lemniscate 3 m at 2.5 m/s. Expected: keeps flying; the MPCs under-command attitude and lag the reference."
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
    time_constant_scale: 0.7
    gain_scale: 1.3
  assessment:
    max_error_m: 0.5
    recovery_band_m: 0.2
  expect:
    outcomes: [survived, degraded]
