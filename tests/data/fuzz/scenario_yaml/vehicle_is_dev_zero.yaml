# Found by review: a vehicle "file" that is a device was read until memory ran out (/dev/zero)
# or blocked (/dev/stdin). Now refused: the loaders read regular files only.
vehicle: /dev/zero
duration_s: 5
trajectory: {type: hover, position_m: [0, 0, 1]}
