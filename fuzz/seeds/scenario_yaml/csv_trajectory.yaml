vehicle: ../vehicles/neo.yaml
duration_s: 3
trajectory: {type: csv, file: ../../tests/data/trajectory/line.csv}
