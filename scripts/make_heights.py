#!/usr/bin/env python3
"""Writes scenes/heights.png, the height samples of scenes/heightnet.json: 64x64, 16-bit grey.

Sample (i, j) (image column i, row j) sits at x = -1 + 2i/63, y = -1 + 2j/63 and holds
    h = 0.5 + 0.3 sin(2.5x + 0.5) cos(2y) + 0.2 exp(-4((x - 0.3)^2 + (y + 0.2)^2))
clamped to [0, 1] and rounded to the nearest multiple of 1/65535 (a ridge and a hill). The PNG
is committed; this script documents and regenerates it (Python standard library only, so the
file holds exactly these values):  scripts/make_heights.py"""
import math
import os
import struct
import zlib

N = 64
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
out = os.path.join(root, "scenes", "heights.png")
rows = bytearray()
for j in range(N):
    y = -1 + 2 * j / (N - 1)
    rows.append(0)  # PNG filter type 0 (none)
    for i in range(N):
        x = -1 + 2 * i / (N - 1)
        h = 0.5 + 0.3 * math.sin(2.5 * x + 0.5) * math.cos(2 * y) \
            + 0.2 * math.exp(-4 * ((x - 0.3) ** 2 + (y + 0.2) ** 2))
        rows += struct.pack(">H", math.floor(min(1.0, max(0.0, h)) * 65535 + 0.5))


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))


png = b"\x89PNG\r\n\x1a\n"
png += chunk(b"IHDR", struct.pack(">IIBBBBB", N, N, 16, 0, 0, 0, 0))  # 16-bit greyscale
png += chunk(b"IDAT", zlib.compress(bytes(rows), 9))
png += chunk(b"IEND", b"")
with open(out, "wb") as f:
    f.write(png)
print("wrote", out)
