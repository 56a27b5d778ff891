"""An independent reading of map_server maps for the rostests: a PGM (P5) parser and
map_server's trinary thresholding (image_loader.cpp), in numpy. Not used by the nodes."""
import re

import numpy as np


def read_pgm(path):
    """Grey values of a P5 PGM, rows top first."""
    data = open(path, 'rb').read()
    tokens, pos = [], 0
    while len(tokens) < 4:
        m = re.match(rb'(\s|#[^\n]*\n)*(\S+)', data[pos:])
        tokens.append(m.group(2))
        pos += m.end()
    assert tokens[0] == b'P5', 'only binary PGM'
    width, height, maxval = int(tokens[1]), int(tokens[2]), int(tokens[3])
    assert maxval < 256
    pos += 1  # the single whitespace after maxval
    img = np.frombuffer(data[pos:pos + width * height], dtype=np.uint8)
    return img.reshape(height, width)


def trinary(img, occupied_thresh=0.65, free_thresh=0.196, negate=False):
    """map_server trinary mode: OccupancyGrid values, row 0 at the bottom, row-major."""
    p = (img.astype(np.float64) / 255.0) if negate else (255.0 - img.astype(np.float64)) / 255.0
    out = np.full(img.shape, -1, dtype=np.int8)
    out[p > occupied_thresh] = 100
    out[p < free_thresh] = 0
    return out[::-1, :].reshape(-1)
