# Seed 000 (Zelek 1999), Figure 1's 64x64 world as far as the OCR allows: a square room with
# border walls and two rectangular obstacles; the same layout as bench_harmonic's seedFigures()
# (16^2 / 32^2 / 64^2). The goal of the figure is cell (61, 61), i.e. (6.15, 6.15) m.
image: figure1_64.pgm
resolution: 0.1
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
