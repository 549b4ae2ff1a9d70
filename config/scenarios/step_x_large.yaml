# Paper §7.4's claim at the scale where it can show: an 8 m step in x. The vehicle flies the
# first part of the rise at the tilt and thrust limits, where the linear model's small-angle,
# decoupled thrust (eq. 8-9) is wrong and the nonlinear model is not. Same weights as every
# other experiment. The reference governor, which would cut the step to 3 m pieces, is off:
# this experiment is about the controllers, not the safety layer in front of them.
description: 8 m step in x at t = 2 s, reference governor off (paper §7.4 at the limits)
vehicle: ../vehicles/neo.yaml
duration_s: 12
seed: 1
control_rate_hz: 100
reference_preview: false   # a set-point change: not known before it happens
trajectory:
  type: step
  position_m: [0, 0, 1]
  yaw_deg: 0
  amplitude_m: [8, 0, 0]
  step_time_s: 2
sensor:
  rate_hz: 100
  latency_s: 0.005
  position_noise_m: 0.002
  velocity_noise_mps: 0.01
controller:
  reference_governor:
    enabled: false
