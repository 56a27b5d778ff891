# Crafted test map (test_map_io.cpp): the 4 x 2 grey8.png with an offset, rotated origin.
image: grey8.png
resolution: 0.1
origin: [1.5, -2.0, 0.3]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
