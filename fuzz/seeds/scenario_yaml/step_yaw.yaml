vehicle: ../vehicles/neo.yaml
duration_s: 5
reference_preview: false
trajectory: {type: step, position_m: [0, 0, 1], amplitude_m: [0, 0, 0.5], step_time_s: 1, yaw_deg: 10, yaw_step_deg: 30}
