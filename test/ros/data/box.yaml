# 3 m x 2 m room (60 x 40 cells of 0.05 m) with a one-cell wall all round: the inner faces
# of the walls are x = 0.05, x = 2.95, y = 0.05, y = 1.95 in the map frame.
image: box.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
