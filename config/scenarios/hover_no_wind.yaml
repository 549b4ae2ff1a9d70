# Paper §7.3, Fig. 3 / Table 1: hovering without external wind.
description: Hover at 1 m without wind (paper Fig. 3, Table 1)
vehicle: ../vehicles/neo.yaml
duration_s: 30
seed: 1
control_rate_hz: 100
trajectory:
  type: hover
  position_m: [0, 0, 1]
  yaw_deg: 0
sensor:          # motion capture fused by an EKF, as in the paper's experiments
  rate_hz: 100
  latency_s: 0.005
  position_noise_m: 0.002
  velocity_noise_mps: 0.01
metrics:
  start_s: 5     # RMSE after the start-up transient
