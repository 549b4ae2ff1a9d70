# Fault campaign (docs/faults.md): the trajectory ends before the run does.
description: "A minimum-snap trajectory through three waypoints that ends at t = 6 s; the run goes on to 12 s. Expected: keeps flying and holds the final point (the reference holds still after its end, with zero velocity and acceleration)."
vehicle: ../vehicles/neo.yaml
duration_s: 12
seed: 1
trajectory:
  type: polynomial
  order: snap
  waypoints:
    - {position_m: [0, 0, 2], yaw_deg: 0}
    - {position_m: [3, 2, 2.5], yaw_deg: 0}
    - {position_m: [5, 0, 2], yaw_deg: 0}
  segment_times_s: [3, 3]
safety:
  min_altitude_m: 0   # the ground
faults:
  assessment:
    max_error_m: 0.3
    recovery_band_m: 0.05
    recovery_from_s: 6   # the end of the trajectory
  expect:
    outcomes: [survived]
