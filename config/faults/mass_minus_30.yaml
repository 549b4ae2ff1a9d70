# Fault campaign (docs/faults.md): the controllers' and the observer's mass 30 % lighter than the plant's.
description: "Controllers and observer believe the vehicle 30 % lighter than it is (mass_scale 0.7); the plant keeps the vehicle file. Quadrotor on a 1.5 m circle at 1.5 m/s (the NEO's thrust limit, 1.2 x hover, makes a 30 % heavier model infeasible: its controllers refuse it at set-up). Expected: keeps flying; the thrust error appears as a vertical force that the observer's F_ext (and the PID's integrator) absorbs after a transient."
vehicle: ../vehicles/quad_x.yaml
duration_s: 12
seed: 1
trajectory:
  type: circle
  center_m: [0, 0, 2]
  radius_m: 1.5
  speed_mps: 1.5
  ramp_time_s: 2
safety:
  min_altitude_m: 0   # the ground
faults:
  model:
    mass_scale: 0.7
  assessment:
    max_error_m: 0.5
    recovery_band_m: 0.15
  expect:
    outcomes: [survived, degraded]
