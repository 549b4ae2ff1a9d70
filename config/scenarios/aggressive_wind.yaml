# Paper §7.5, Fig. 7-8: an aggressive minimum-snap trajectory in an 11 m/s wind with turbulence.
description: Aggressive minimum-snap trajectory in an 11 m/s wind (paper Fig. 7-8)
vehicle: ../vehicles/neo.yaml
duration_s: 16
seed: 1
control_rate_hz: 100
trajectory:
  type: polynomial
  order: snap
  waypoints:
    - {position_m: [0, 0, 1], yaw_deg: 0}
    - {position_m: [4, 2, 2], yaw_deg: 0}
    - {position_m: [0, 4, 1.5], yaw_deg: 0}
    - {position_m: [-4, 2, 2], yaw_deg: 0}
    - {position_m: [0, 0, 1], yaw_deg: 0}
  segment_times_s: [2.5, 2.3, 2.3, 2.5]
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
  start_s: 0
