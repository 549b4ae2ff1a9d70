# Fault campaign (docs/faults.md): a reference far beyond what the vehicle can fly.
description: "A 3 m circle at 12 m/s: 48 m/s^2 of centripetal acceleration, four times what the NEO's thrust limit allows. Expected: detects and holds position: the reference governor sees a feed-forward thrust beyond 1.5 x T_max and replaces the reference by a hold at the point where that was first seen (status reference_limited); the vehicle hovers there, the error is the circle's distance from it (degraded: it cannot track)."
vehicle: ../vehicles/neo.yaml
duration_s: 10
seed: 1
trajectory:
  type: circle
  center_m: [0, 0, 3]
  radius_m: 3
  speed_mps: 12
  ramp_time_s: 1
safety:
  min_altitude_m: 0   # the ground
faults:
  assessment:
    max_error_m: 0.5
    recovery_band_m: 0.2
  expect:
    outcomes: [degraded]
    events: [reference_limited]
