# Fault campaign (docs/faults.md): loss of one rotor on the hexacopter.
description: "Rotor 0 of the NEO (front left) stops producing thrust at t = 4 s while hovering; 50 ms later the autopilot re-solves its allocation over the five remaining rotors with thrust, roll and pitch ahead of yaw. Expected: stays up (hexacopters can); the opposite rotor must idle at hover, so yaw authority is partial and the heading may drift; position error of a few centimetres to decimetres."
vehicle: ../vehicles/neo.yaml
duration_s: 12
seed: 1
trajectory:
  type: hover
  position_m: [0, 0, 2]
safety:
  min_altitude_m: 0   # the ground
faults:
  rotor_failure:
    time_s: 4
    rotor: 0
    detection_delay_s: 0.05
  assessment:
    max_error_m: 0.5
    recovery_band_m: 0.15
  expect:
    outcomes: [survived, degraded]
