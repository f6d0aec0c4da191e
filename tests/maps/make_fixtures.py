#!/usr/bin/env python3
# Writes the small images the map loaders' unit tests read (run from anywhere; stdlib only).
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def png(name, width, height, color_type, bit_depth, rows):
    """rows: one bytes object a row, without PNG's filter byte."""
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)
    header = struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0)
    raw = b"".join(b"\x00" + row for row in rows)
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


GREY, RGB, GREY_ALPHA, RGBA = 0, 2, 4, 6

# 20 x 10 grey: dark corners (so that the dark pixels' box is the whole image) and a dark
# 4 x 2 block at columns 5-8, rows 2-3 (rows from the top).
square = [bytearray([255] * 20) for _ in range(10)]
for x, y in [(0, 0), (19, 0), (0, 9), (19, 9)]:
    square[y][x] = 0
for y in (2, 3):
    for x in range(5, 9):
        square[y][x] = 0
png("stage_square.png", 20, 10, GREY, 8, [bytes(r) for r in square])

# 4 x 2 RGB, dark corners; the top row's middle: red 200 (free by Stage's first-channel rule,
# dark by an average) and (100, 255, 255) (dark by Stage's rule, light by an average).
black, white = (0, 0, 0), (255, 255, 255)
colours = [[black, (200, 0, 0), (100, 255, 255), black], [black, white, white, black]]
png("stage_colours.png", 4, 2, RGB, 8, [bytes(v for p in row for v in p) for row in colours])

# map_server's channel averaging, alpha included in trinary mode only.
png("ros_rgba.png", 3, 1, RGBA, 8, [bytes([255, 255, 255, 0, 128, 128, 128, 255, 0, 0, 0, 255])])
png("ros_rgb.png", 2, 1, RGB, 8, [bytes([255, 255, 0, 255, 255, 200])])
png("ros_grey_alpha.png", 2, 1, GREY_ALPHA, 8, [bytes([255, 0, 0, 255])])
png("ros_grey16.png", 2, 1, GREY, 16, [bytes([0xFF, 0xFF, 0x00, 0x00])])

# As map_saver writes a map: 254 free, 205 unknown, 0 occupied; 4 x 3, rows from the top.
saver = bytes([254, 254, 254, 0,
               254, 205, 205, 0,
               0, 0, 0, 0])
with open(os.path.join(HERE, "saver_map.pgm"), "wb") as f:
    f.write(b"P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n4 3\n255\n" + saver)
