# Found by review: the same for a CSV trajectory file (see vehicle_is_dev_zero.yaml).
vehicle: ../vehicles/neo.yaml
duration_s: 5
trajectory: {type: csv, file: /dev/zero}
