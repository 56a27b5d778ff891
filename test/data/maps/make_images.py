#!/usr/bin/python3
"""Writes the small crafted test images of test_map_io.cpp with nothing but zlib and struct,
independently of the project's own PNG/PGM code. Run from anywhere:
    /usr/bin/python3 test/data/maps/make_images.py
Every image is 4 x 2 pixels; the pixel values are chosen so that each branch of map_server's
formula is hit, and test_map_io.cpp works the expected cells out by hand."""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def chunk(kind, data):
    c = struct.pack(">I", len(data)) + kind + data
    return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(name, width, height, bit_depth, colour_type, rows, plte=None, trns=None):
    """rows: list of bytes objects, each one row already packed (no filter byte)."""
    raw = b"".join(b"\x00" + r for r in rows)
    data = b"\x89PNG\r\n\x1a\n"
    data += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0))
    if plte is not None:
        data += chunk(b"PLTE", bytes(v for rgb in plte for v in rgb))
    if trns is not None:
        data += chunk(b"tRNS", bytes(trns))
    data += chunk(b"IDAT", zlib.compress(raw, 9))
    data += chunk(b"IEND", b"")
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
    return data


GREY_TOP = [0, 89, 90, 128]
GREY_BOTTOM = [205, 206, 254, 255]

# colour type 0, 8 bit
png("grey8.png", 4, 2, 8, 0, [bytes(GREY_TOP), bytes(GREY_BOTTOM)])
# colour type 0, 1 bit: top 0 1 0 1, bottom 1 1 0 0 (MSB first, padded)
png("grey1.png", 4, 2, 1, 0, [bytes([0b01010000]), bytes([0b11000000])])
# colour type 0, 16 bit: the high bytes are GREY_*; low bytes chosen so that rounding
# (v * 255 / 65535) would differ from libpng's strip_16 for 0x59FF (89 vs 90).
g16_top = [0x0000, 0x59FF, 0x5A00, 0x80FF]
g16_bottom = [0xCD00, 0xCEFF, 0xFE00, 0xFFFF]
png("grey16.png", 4, 2, 16, 0, [b"".join(struct.pack(">H", v) for v in g16_top),
                                b"".join(struct.pack(">H", v) for v in g16_bottom)])
# colour type 4 (grey + alpha), 8 bit: (grey, alpha) pairs
ga_top = [(255, 255), (0, 255), (0, 0), (255, 120)]
ga_bottom = [(128, 255), (128, 0), (200, 0), (100, 255)]
png("grey_alpha8.png", 4, 2, 8, 4, [bytes(v for p in ga_top for v in p),
                                    bytes(v for p in ga_bottom for v in p)])
# colour type 2 (RGB), 8 bit
rgb_top = [(255, 255, 255), (0, 0, 0), (255, 0, 0), (10, 20, 30)]
rgb_bottom = [(200, 210, 0), (128, 128, 128), (90, 90, 90), (100, 200, 50)]
png("rgb8.png", 4, 2, 8, 2, [bytes(v for p in rgb_top for v in p),
                             bytes(v for p in rgb_bottom for v in p)])
# colour type 6 (RGBA), 8 bit
rgba_top = [(255, 255, 255, 255), (0, 0, 0, 255), (0, 0, 0, 0), (255, 255, 255, 0)]
rgba_bottom = [(128, 128, 128, 255), (128, 128, 128, 0), (60, 90, 120, 255), (200, 100, 0, 128)]
png("rgba8.png", 4, 2, 8, 6, [bytes(v for p in rgba_top for v in p),
                              bytes(v for p in rgba_bottom for v in p)])
# colour type 3 (palette), 8 bit, 256 entries, index i has the colour 255 - i (inverted grey):
# map_server sees the INDICES, so these give the same cells as grey8.png.
inverted = [(255 - i, 255 - i, 255 - i) for i in range(256)]
png("palette8.png", 4, 2, 8, 3, [bytes(GREY_TOP), bytes(GREY_BOTTOM)], plte=inverted)
# the same with one fully transparent entry (index 2): SDL keeps indices (colour key)
png("palette8_key.png", 4, 2, 8, 3, [bytes(GREY_TOP), bytes(GREY_BOTTOM)], plte=inverted,
    trns=[255, 255, 0])
# palette with a partly transparent entry: SDL expands to RGBA
pal4 = [(255, 255, 255), (0, 0, 0), (128, 128, 128), (90, 90, 90)]
png("palette_alpha.png", 4, 2, 8, 3, [bytes([0, 1, 2, 3]), bytes([3, 2, 1, 0])], plte=pal4,
    trns=[255, 128])
# palette, 2 bit per index (packed): indices top 0 1 2 3, bottom 3 2 1 0
png("palette2.png", 4, 2, 2, 3, [bytes([0b00011011]), bytes([0b11100100])], plte=pal4)



def png_adam7_grey8(name, pixels, width, height):
    """An Adam7-interlaced 8-bit grey PNG; pixels[y][x]."""
    passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]
    raw = b""
    for x0, y0, dx, dy in passes:
        xs = list(range(x0, width, dx))
        if not xs:
            continue
        for y in range(y0, height, dy):
            raw += b"\x00" + bytes(pixels[y][x] for x in xs)
    data = b"\x89PNG\r\n\x1a\n"
    data += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 1))
    data += chunk(b"IDAT", zlib.compress(raw, 9))
    data += chunk(b"IEND", b"")
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


png_adam7_grey8("grey8_interlaced.png", [GREY_TOP, GREY_BOTTOM], 4, 2)

# A truncated PNG: the grey8 file cut inside its IDAT chunk.
full = png("grey8.png", 4, 2, 8, 0, [bytes(GREY_TOP), bytes(GREY_BOTTOM)])
with open(os.path.join(HERE, "truncated.png"), "wb") as f:
    f.write(full[: len(full) - 20])
# A PNG with a corrupt IHDR CRC.
bad = bytearray(full)
bad[29] ^= 0xFF
with open(os.path.join(HERE, "bad_crc.png"), "wb") as f:
    f.write(bytes(bad))


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


# PGM P2 with comments in odd places; the same values as grey8.png.
write("grey_p2.pgm", b"P2\n# a comment\n4 # width\n2\n# maxval next\n255\n"
      b"0 89 90 128\n# comment inside the raster\n205 206 254 255\n")
# PGM P5, maxval 15: values scaled v * 255 / 15 = 17 v
write("grey_p5_max15.pgm", b"P5\n4 2\n15\n" + bytes([0, 5, 8, 15, 12, 13, 14, 15]))
# PGM P5, 16 bit (maxval 65535, big-endian), scaled v * 255 / 65535 truncated
p16_top = [0, 23130, 32896, 65534]
p16_bottom = [52685, 52942, 65535, 25700]
write("grey_p5_16bit.pgm", b"P5 4 2 65535\n" + b"".join(struct.pack(">H", v) for v in p16_top + p16_bottom))
# Truncated P5 (8 pixels announced, 5 given) and a P2 sample above maxval.
write("truncated.pgm", b"P5\n4 2\n255\n" + bytes([1, 2, 3, 4, 5]))
write("over_maxval.pgm", b"P2\n4 2\n100\n0 1 2 3\n4 5 101 7\n")
write("not_an_image.pgm", b"GIF89a this is not a map image\n")
# PPM P6 and P3 (3 channels): top (255,255,255) (0,0,0) (255,0,0) (10,20,30), bottom
# (200,210,0) (128,128,128) (90,90,90) (100,200,50) -- rgb8.png's pixels.
rgb_all = [v for p in rgb_top + rgb_bottom for v in p]
write("rgb_p6.ppm", b"P6\n4 2\n255\n" + bytes(rgb_all))
write("rgb_p3.ppm", b"P3\n4 2\n255\n" + " ".join(str(v) for v in rgb_all).encode() + b"\n")
# A PNG header announcing 100000 x 100000 pixels with almost no data: refused by size.
write("huge_header.png", b"\x89PNG\r\n\x1a\n"
      + chunk(b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 8, 0, 0, 0, 0))
      + chunk(b"IDAT", zlib.compress(b"\x00" * 64)) + chunk(b"IEND", b""))
