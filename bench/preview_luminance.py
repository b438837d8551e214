#!/usr/bin/env python3
"""Mean display luminance of a PNG preview over a subject's pixels.

usage: preview_luminance.py MASK.png IMAGE.png [IMAGE.png ...]

The subject is every pixel of MASK.png that is not pure black (render the
subject on a hidden environment for the mask). Prints per image the mean
relative luminance (Rec. 709 weights of the linearised sRGB values) over
those pixels and its stops against the first image: the figure of the
issue-29 exposure target (a product on black within 0.5 stop of the same
product on a grey world). Plain Python (zlib), 8-bit RGB/RGBA PNGs.
"""
import math
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path + ": not a PNG"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), path + ": only 8-bit RGB/RGBA"
            ch = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride = zlib.decompress(idat), w * ch
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(h):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - ch] if x >= ch else 0
            b, c = prev[x], prev[x - ch] if x >= ch else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * ch:x * ch + 3]) for x in range(w)])
        prev = line
    return rows


def linear(v):
    v /= 255.0
    return v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4


mask = read_png(sys.argv[1])
first = None
for path in sys.argv[2:]:
    img = read_png(path)
    total, n = 0.0, 0
    for mr, ir in zip(mask, img):
        for m, p in zip(mr, ir):
            if m != (0, 0, 0):
                total += 0.2126 * linear(p[0]) + 0.7152 * linear(p[1]) + 0.0722 * linear(p[2])
                n += 1
    mean = total / max(n, 1)
    first = first or mean
    print("%-50s subject pixels %6d  mean luminance %.4f  %+.2f stops" % (path, n, mean, math.log2(mean / first)))
