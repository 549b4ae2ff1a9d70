# From the ground and back (docs/simulator.md, "Ground contact"; docs/trajectories.md, "Take-off
# and landing"): the NEO rests on the ground with its rotors idle, takes off to 1.5 m at 0.5 m/s,
# flies one loop of a 1 m circle at 1 m/s, and lands at 0.3 m/s; the land detector then cuts the
# thrust to idle. Every controller must touch down below 0.5 m/s without a crash (CI checks it).
description: Take off to 1.5 m, fly a 1 m circle, land (ground contact)
vehicle: ../vehicles/neo.yaml
duration_s: 24
seed: 1
control_rate_hz: 100
initial_state:
  on_ground: true     # at rest below the trajectory's start; the take-off starts here anyway
trajectory:
  type: circle
  center_m: [0, 0, 1.5]
  radius_m: 1
  speed_mps: 1
  ramp_time_s: 1.5
  duration_s: 8.3     # ramp up, about one loop, ramp down
  takeoff:
    speed_mps: 0.5
    acceleration_mps2: 1.0
    hold_s: 1.0
  land:
    speed_mps: 0.3
    acceleration_mps2: 1.0
    hold_s: 1.0
simulation:
  ground:
    height_m: 0
    friction: 0.5
    max_touchdown_speed_mps: 2.0
    max_touchdown_tilt_deg: 30
sensor:
  rate_hz: 100
  latency_s: 0.005
  position_noise_m: 0.002
  velocity_noise_mps: 0.01
