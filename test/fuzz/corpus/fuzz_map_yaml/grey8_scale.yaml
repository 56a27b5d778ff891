image: grey8.png
resolution: 0.25
origin: [0.0, 0.0, 0.0]
negate: false
occupied_thresh: 0.65
free_thresh: 0.196
mode: scale
