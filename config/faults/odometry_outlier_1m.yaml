# Fault campaign (docs/faults.md): a 1 m position spike in one odometry message.
description: "One odometry message at t = 4 s reports the position 1 m off in x (hover at 2 m). Expected: the observer's innovation gate rejects it (event odometry_outlier), the controllers never see it and the vehicle does not move."
vehicle: ../vehicles/neo.yaml
duration_s: 8
seed: 1
trajectory:
  type: hover
  position_m: [0, 0, 2]
safety:
  min_altitude_m: 0   # the ground
faults:
  odometry:
    outliers:
      - {time_s: 4.0, offset_m: [1, 0, 0]}
  assessment:
    max_error_m: 0.05
    recovery_band_m: 0.02
  expect:
    outcomes: [survived]
    events: [odometry_outlier]
