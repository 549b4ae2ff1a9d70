vehicle: ../vehicles/neo.yaml
duration_s: 5
trajectory:
  type: polynomial
  order: jerk
  waypoints:
    - {position_m: [0, 0, 1]}
    - {position_m: [1, 1, 1.5], yaw_deg: 90}
    - {position_m: [2, 0, 1], yaw_deg: 180}
  segment_times_s: [2, 2]
