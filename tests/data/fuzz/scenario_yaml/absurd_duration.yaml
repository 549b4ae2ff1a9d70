# Found by review, not by the fuzzer: loaded silently, then a run reserved 1e302 log entries
# (after a float-to-long overflow). Now refused: at most 1e6 control ticks.
vehicle: ../vehicles/neo.yaml
duration_s: 1e300
trajectory: {type: hover, position_m: [0, 0, 1]}
