# The latency experiment of `mavmpc compare` (docs/simulator.md, "Latency and the state
# predictor"): a 2 m/s circle of radius 2 m on the NEO. compare flies it at 0, 20 and 40 ms of
# odometry latency with the predictor on and off; the closed-loop tests assert its targets.
description: 2 m/s circle of radius 2 m (latency experiment)
vehicle: ../vehicles/neo.yaml
duration_s: 15
seed: 1
control_rate_hz: 100
trajectory:
  type: circle
  center_m: [0, 0, 1]
  radius_m: 2
  speed_mps: 2
  ramp_time_s: 2
sensor:
  rate_hz: 100
  latency_s: 0.0
  position_noise_m: 0.002
  velocity_noise_mps: 0.01
metrics:
  start_s: 4      # after the ramp-up
