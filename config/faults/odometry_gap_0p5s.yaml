# Fault campaign (docs/faults.md): a 0.5 s odometry gap in flight.
description: "No odometry for 0.5 s (t = 5.0-5.5 s) on a 2 m circle at 1.5 m/s. Expected: the stale-state watchdog detects it after 0.2 s and holds a level safe hover (status stale_state) for the rest of the gap, the vehicle coasts on its momentum, and the controllers restart cleanly when data returns and fly back onto the circle."
vehicle: ../vehicles/neo.yaml
duration_s: 12
seed: 1
trajectory:
  type: circle
  center_m: [0, 0, 2]
  radius_m: 2
  speed_mps: 1.5
  ramp_time_s: 2
controller:
  stale_state_timeout_s: 0.2
safety:
  min_altitude_m: 0   # the ground
faults:
  odometry:
    gaps:
      - {start_s: 5.0, duration_s: 0.5}
  assessment:
    max_error_m: 0.6
    recovery_band_m: 0.15
  expect:
    outcomes: [survived, degraded]
    events: [stale_state]
