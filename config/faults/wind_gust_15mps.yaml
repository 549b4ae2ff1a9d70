# Fault campaign (docs/faults.md): a 15 m/s wind gust.
description: "A 1-cos gust peaking at 15 m/s in x (t = 3-5 s) on a hovering NEO, acting through the rotor-drag model. Expected: keeps flying, pushed off the set point while the observer's F_ext catches up, back within 15 cm after the gust."
vehicle: ../vehicles/neo.yaml
duration_s: 10
seed: 1
trajectory:
  type: hover
  position_m: [0, 0, 2]
safety:
  min_altitude_m: 0   # the ground
faults:
  gusts:
    - {start_s: 3, duration_s: 2, speed_mps: 15, direction: [1, 0, 0]}
  assessment:
    max_error_m: 0.5
    recovery_band_m: 0.15
  expect:
    outcomes: [survived, degraded]
