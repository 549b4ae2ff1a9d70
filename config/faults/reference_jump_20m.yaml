# Fault campaign (docs/faults.md): the set point jumps 20 m.
description: "The hover set point jumps 20 m in x at t = 3 s, unannounced (no preview). Expected: degrades gracefully: the commands saturate at their limits (never beyond), the vehicle flies over without flipping and settles at the new point."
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
    outcomes: [survived, degraded]
    known_issues:
      - controller: lmpc
        outcome: crashed
        note: "no vertical priority: pitch saturates at 45 deg with the thrust at its limit (1.2 x hover on the NEO), the tilted thrust cannot carry the weight and the vehicle sinks 2 m into the ground; the linear model does not see the loss of lift"
      - controller: nmpc
        outcome: crashed
        note: "same altitude loss, faster; the RTI's roll command also jumps between its bounds every tick while saturated"
