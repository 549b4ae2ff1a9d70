vehicle: ../vehicles/quad_x.yaml
duration_s: 6
trajectory: {type: lemniscate, shape: bernoulli, center_m: [0, 0, 1], size_m: 2, speed_mps: 1.5, ramp_time_s: 1, duration_s: 6, yaw_mode: fixed, yaw_deg: 45}
observer: {enabled: false}
