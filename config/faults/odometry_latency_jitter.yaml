# Fault campaign (docs/faults.md): odometry latency and jitter.
description: "Odometry 30 ms later than nominal (35 ms in all) with up to 20 ms of jitter per message (stamps may go backwards; the observer drops those) on a 2 m circle at 1.5 m/s. Expected: keeps flying with a somewhat larger tracking error; the state predictor brings each accepted message forward by its own stamp, so the latency costs little and the jitter (reordered stamps dropped by the observer) the rest."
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
    extra_latency_s: 0.03
    latency_jitter_s: 0.02
  assessment:
    max_error_m: 0.3
    recovery_band_m: 0.15
  expect:
    outcomes: [survived, degraded]
