# Where two renders differ: the per-block CIEDE2000 map behind `prism diff`
# (4x4-pixel block means, CIELAB of linear sRGB with a white diffuser at
# Y = 1), as a false-colour PNG and as text: the mean ΔE00 over a coarse grid
# of cells and, for each rectangle given, the mean linear RGB of A / B and the
# ratio. Runs in Blender's Python (it has numpy and reads OpenEXR); used to
# localise the gaps of the Cycles peer (bench/blender_materials.sh).
#
#   blender -b --factory-startup -noaudio -P bench/blender/blender_diff_map.py -- \
#       A.exr B.exr MAP.png [block=4] [grid=8x6] [scale=10] [rect=NAME:x0,y0,x1,y1 ...]
#
# MAP.png: one pixel per image pixel, black at ΔE 0, through red and yellow
# to white at ΔE >= scale. Rectangles in pixels, y down from the top row.
import sys

import bpy
import numpy as np


def load(path):
    im = bpy.data.images.load(path)
    w, h = im.size
    px = np.empty(w * h * 4, dtype=np.float32)
    im.pixels.foreach_get(px)
    return px.reshape(h, w, 4)[::-1, :, :3].astype(np.float64)  # top row first


def lab(rgb):
    m = np.array([[0.4124564, 0.3575761, 0.1804375], [0.2126729, 0.7151522, 0.0721750],
                  [0.0193339, 0.1191920, 0.9503041]])
    xyz = rgb @ m.T / np.array([0.95047, 1.0, 1.08883])
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(np.maximum(xyz, 0)), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], -1)


def ciede2000(a, b):
    L1, a1, b1 = a[..., 0], a[..., 1], a[..., 2]
    L2, a2, b2 = b[..., 0], b[..., 1], b[..., 2]
    C1, C2 = np.hypot(a1, b1), np.hypot(a2, b2)
    Cb7 = ((C1 + C2) / 2) ** 7
    G = 0.5 * (1 - np.sqrt(Cb7 / (Cb7 + 25.0 ** 7)))
    a1p, a2p = (1 + G) * a1, (1 + G) * a2
    C1p, C2p = np.hypot(a1p, b1), np.hypot(a2p, b2)
    h1p, h2p = np.degrees(np.arctan2(b1, a1p)) % 360, np.degrees(np.arctan2(b2, a2p)) % 360
    dL, dC = L2 - L1, C2p - C1p
    dh = h2p - h1p
    dh = np.where(dh > 180, dh - 360, np.where(dh < -180, dh + 360, dh))
    dh = np.where(C1p * C2p == 0, 0, dh)
    dH = 2 * np.sqrt(C1p * C2p) * np.sin(np.radians(dh / 2))
    Lb, Cbp = (L1 + L2) / 2, (C1p + C2p) / 2
    hs = h1p + h2p
    hb = np.where(np.abs(h1p - h2p) > 180, np.where(hs < 360, hs + 360, hs - 360), hs) / 2
    hb = np.where(C1p * C2p == 0, hs, hb)
    T = (1 - 0.17 * np.cos(np.radians(hb - 30)) + 0.24 * np.cos(np.radians(2 * hb)) +
         0.32 * np.cos(np.radians(3 * hb + 6)) - 0.20 * np.cos(np.radians(4 * hb - 63)))
    SL = 1 + 0.015 * (Lb - 50) ** 2 / np.sqrt(20 + (Lb - 50) ** 2)
    SC, SH = 1 + 0.045 * Cbp, 1 + 0.015 * Cbp * T
    Cb7p = Cbp ** 7
    RT = -2 * np.sqrt(Cb7p / (Cb7p + 25.0 ** 7)) * np.sin(np.radians(60 * np.exp(-((hb - 275) / 25) ** 2)))
    return np.sqrt((dL / SL) ** 2 + (dC / SC) ** 2 + (dH / SH) ** 2 + RT * (dC / SC) * (dH / SH))


argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(argv) < 3:
    sys.exit("usage: blender -b -P blender_diff_map.py -- A.exr B.exr MAP.png [block=4] [grid=8x6] [scale=10] "
             "[rect=NAME:x0,y0,x1,y1 ...]")
opt = {"block": "4", "grid": "8x6", "scale": "10"}
rects = []
for kv in argv[3:]:
    k, v = kv.split("=", 1)
    if k == "rect":
        name, box = v.split(":")
        rects.append((name, [int(c) for c in box.split(",")]))
    elif k in opt:
        opt[k] = v
    else:
        sys.exit("blender_diff_map.py: unknown key " + k)
A, B = load(argv[0]), load(argv[1])
if A.shape != B.shape:
    sys.exit("blender_diff_map.py: sizes differ %s %s" % (A.shape, B.shape))
n = int(opt["block"])
h, w = A.shape[0] // n * n, A.shape[1] // n * n


def blocks(im):
    return im[:h, :w].reshape(h // n, n, w // n, n, 3).mean(axis=(1, 3))


de = ciede2000(lab(blocks(A)), lab(blocks(B)))
print("blender-diff-map: blocks %dx%d: mean %.4f, p95 %.4f, max %.4f" %
      (de.shape[1], de.shape[0], de.mean(), np.percentile(de, 95), de.max()))
gx, gy = (int(c) for c in opt["grid"].split("x"))
print("blender-diff-map: mean ΔE00 over a %dx%d grid (rows top to bottom, share of the image's sum in brackets)" % (gx, gy))
tot = de.sum()
for j in range(gy):
    r0, r1 = j * de.shape[0] // gy, (j + 1) * de.shape[0] // gy
    cells = []
    for i in range(gx):
        c0, c1 = i * de.shape[1] // gx, (i + 1) * de.shape[1] // gx
        cell = de[r0:r1, c0:c1]
        cells.append("%5.2f(%2.0f%%)" % (cell.mean(), 100 * cell.sum() / tot))
    print("  " + " ".join(cells))
for name, (x0, y0, x1, y1) in rects:
    a, b = A[y0:y1, x0:x1].reshape(-1, 3).mean(0), B[y0:y1, x0:x1].reshape(-1, 3).mean(0)
    d = de[y0 // n:max(y1 // n, y0 // n + 1), x0 // n:max(x1 // n, x0 // n + 1)]
    print("blender-diff-map: %-12s A %.4f %.4f %.4f  B %.4f %.4f %.4f  A/B %.3f %.3f %.3f  ΔE00 %.2f (%.0f%% of the sum)" %
          (name, *a, *b, *(a / np.maximum(b, 1e-12)), d.mean(), 100 * d.sum() / tot))
# false colour: black -> red -> yellow -> white over [0, scale]
t = np.clip(de / float(opt["scale"]), 0, 1)
rgb = np.stack([np.clip(3 * t, 0, 1), np.clip(3 * t - 1, 0, 1), np.clip(3 * t - 2, 0, 1)], -1)
rgb = np.repeat(np.repeat(rgb, n, axis=0), n, axis=1)
out = bpy.data.images.new("map", rgb.shape[1], rgb.shape[0], alpha=True)
rgba = np.concatenate([rgb, np.ones(rgb.shape[:2] + (1,))], -1)[::-1]
out.pixels.foreach_set(rgba.astype(np.float32).ravel())
out.filepath_raw = argv[2]
out.file_format = "PNG"
out.save()
print("blender-diff-map: map ->", argv[2])
