#!/usr/bin/env python3
"""Writes scenes/heights.png, the height samples of scenes/heightnet.json: 64x64, 16-bit grey.

Sample (i, j) (image column i, row j) sits at x = -1 + 2i/63, y = -1 + 2j/63 and holds
    h = 0.5 + 0.3 sin(2.5x + 0.5) cos(2y) + 0.2 exp(-4((x - 0.3)^2 + (y + 0.2)^2))
clamped to [0, 1] and rounded to 1/65535 (a ridge and a hill). The PNG is committed; this
script documents and regenerates it:  scripts/make_heights.py  (needs oiiotool)."""
import math
import os
import subprocess
import tempfile

N = 64
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
out = os.path.join(root, "scenes", "heights.png")
data = bytearray()
for j in range(N):
    y = -1 + 2 * j / (N - 1)
    for i in range(N):
        x = -1 + 2 * i / (N - 1)
        h = 0.5 + 0.3 * math.sin(2.5 * x + 0.5) * math.cos(2 * y) \
            + 0.2 * math.exp(-4 * ((x - 0.3) ** 2 + (y + 0.2) ** 2))
        v = round(min(1.0, max(0.0, h)) * 65535)
        data += bytes([v >> 8, v & 255])  # PGM: big-endian 16-bit samples
with tempfile.TemporaryDirectory() as tmp:
    pgm = os.path.join(tmp, "heights.pgm")
    with open(pgm, "wb") as f:
        f.write(b"P5\n%d %d\n65535\n" % (N, N) + bytes(data))
    subprocess.run(["oiiotool", "--nosoftwareattrib", pgm, "-d", "uint16", "-o", out], check=True)
print("wrote", out)
