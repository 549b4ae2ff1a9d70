# Paper §7.3, Fig. 4 / Table 1: hovering in a wind of about 11 m/s with turbulence.
description: Hover at 1 m in an 11 m/s wind with turbulence (paper Fig. 4, Table 1)
vehicle: ../vehicles/neo.yaml
duration_s: 30
seed: 1
control_rate_hz: 100
trajectory:
  type: hover
  position_m: [0, 0, 1]
  yaw_deg: 0
wind:
  mean_mps: [11, 0, 0]
  turbulence_intensity_mps: 1.0
  turbulence_correlation_time_s: 1.0
sensor:
  rate_hz: 100
  latency_s: 0.005
  position_noise_m: 0.002
  velocity_noise_mps: 0.01
metrics:
  start_s: 10    # after the wind's steady offset has been taken up
