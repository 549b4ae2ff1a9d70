# Fault campaign (docs/faults.md): the set point jumps 20 m.
description: "The hover set point jumps 20 m in x at t = 3 s, unannounced (no preview). Expected: the reference governor hands the controllers a set point at most 3 m ahead (status reference_limited), so tilt and thrust do not saturate together and the vehicle keeps its altitude; it flies over and settles at the new point."
vehicle: ../vehicles/neo.yaml
duration_s: 16
seed: 1
reference_preview: false
trajectory:
  type: hover
  position_m: [0, 0, 2]
safety:
  min_altitude_m: 0          # the ground
  max_position_error_m: 30   # the jump itself puts the vehicle 20 m from the reference
faults:
  reference_jump:
    time_s: 3
    offset_m: [20, 0, 0]
  assessment:
    max_error_m: 20.5   # the jump itself, plus at most 0.5 m of transient beyond it
    recovery_band_m: 0.2
  expect:
    outcomes: [survived]
    events: [reference_limited]
