# Fault campaign (docs/faults.md): a reference far beyond what the vehicle can fly.
description: "A 3 m circle at 12 m/s: 48 m/s^2 of centripetal acceleration against about 10 m/s^2 that the 45 deg tilt limit allows. Expected: degrades gracefully: commands at their limits (never beyond), the vehicle flies a tighter, lagging circle without flipping or leaving the safety box; it cannot track."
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
    known_issues:
      - controller: lmpc
        outcome: crashed
        note: "no vertical priority: chasing the circle with tilt and thrust saturated, the vehicle sinks 3 m into the ground within 2.5 s (PID keeps the vertical thrust first and stays up)"
      - controller: nmpc
        outcome: crashed
        note: "same altitude loss as the LMPC: the cost trades height for horizontal tracking when the thrust saturates"
