# Paper §7.4, Fig. 5-6: a step of the set point in x.
description: 2 m step in x at t = 2 s (paper Fig. 5-6)
vehicle: ../vehicles/neo.yaml
duration_s: 12
seed: 1
control_rate_hz: 100
reference_preview: false   # a set-point change: not known before it happens
trajectory:
  type: step
  position_m: [0, 0, 1]
  yaw_deg: 0
  amplitude_m: [2, 0, 0]
  step_time_s: 2
sensor:
  rate_hz: 100
  latency_s: 0.005
  position_noise_m: 0.002
  velocity_noise_mps: 0.01
