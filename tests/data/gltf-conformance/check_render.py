#!/usr/bin/env python3
"""Renders every file named in probes.txt with a prism executable and checks
what its PNG preview must show at a few points (README.md, "looks like"):
background or geometry, a colour class, one point brighter than another, or
the same picture as another file of the corpus. Python standard library only.

  python3 tests/data/gltf-conformance/check_render.py PRISM [FILE...]

Prints one line per file (ok / FAIL with the failed probes) and exits 1 if a
file fails or is refused. A probes.txt entry FILE@NAME renders FILE with
--variant NAME (KHR_materials_variants), FILE#t=T with --frame-time T. Renders are 64x64 at 16 spp (about 0.05 s each).
Probe coordinates are fractions of the image, x to the right, y down; with
the standard camera a world point (wx, wy, 0) is at ((wx + 2) / 4, (2 - wy) / 4).
"""
import os, re, struct, subprocess, sys, tempfile, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
RES, SPP = 64, 16

# Macros of probes.txt
MACROS = {
    # the standard quad: geometry at 4 inner points, background at 4 outer ones
    "QUAD": "fg 0.3 0.3; fg 0.7 0.3; fg 0.3 0.7; fg 0.7 0.7; bg 0.15 0.5; bg 0.85 0.5; bg 0.5 0.15; bg 0.5 0.85",
    # the QUADRANTS texture on the standard quad
    "QUADRANTS": "red 0.36 0.36; green 0.64 0.36; blue 0.36 0.64; white 0.64 0.64; bg 0.15 0.5; bg 0.85 0.5",
}


def read_png(path):
    """8/16-bit RGB/RGBA PNG -> (w, h, rows of (r, g, b))."""
    d = open(path, "rb").read()
    i, idat = 8, b""
    while i < len(d):
        n, t = struct.unpack(">I4s", d[i:i + 8])
        c = d[i + 8:i + 8 + n]
        i += 12 + n
        if t == b"IHDR":
            w, h, bd, ct = struct.unpack(">IIBB", c[:10])
        elif t == b"IDAT":
            idat += c
    raw = zlib.decompress(idat)
    bpp = {2: 3, 6: 4}[ct] * (bd // 8)
    stride = w * bpp
    rows, prev, k = [], bytearray(stride), 0
    for _ in range(h):
        f, line = raw[k], bytearray(raw[k + 1:k + 1 + stride])
        k += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    step = bd // 8
    return w, h, [[tuple(r[x * bpp + ch * step] for ch in range(3)) for x in range(w)] for r in rows]


def at(img, fx, fy):
    """Mean of the 3x3 pixels around (fx, fy)."""
    w, h, px = img
    cx, cy = min(w - 2, max(1, int(fx * w))), min(h - 2, max(1, int(fy * h)))
    s = [px[y][x] for y in range(cy - 1, cy + 2) for x in range(cx - 1, cx + 2)]
    return tuple(sum(p[c] for p in s) / 9.0 for c in range(3))


def luma(p):
    return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]


CLASSES = {
    "red": lambda r, g, b: r >= 120 and g <= 0.5 * r and b <= 0.5 * r,
    "green": lambda r, g, b: g >= 120 and r <= 0.6 * g and b <= 0.6 * g,
    "blue": lambda r, g, b: b >= 120 and r <= 0.5 * b and g <= 0.6 * b,
    "white": lambda r, g, b: min(r, g, b) >= 200,
    "grey": lambda r, g, b: max(r, g, b) - min(r, g, b) <= 30 and 60 <= (r + g + b) / 3 <= 230,
    "magenta": lambda r, g, b: r >= 120 and b >= 120 and g <= 0.5 * min(r, b),
    "orange": lambda r, g, b: r >= 120 and 0.55 * r <= g <= 0.95 * r and b <= 0.7 * g,
}


def parse(path):
    cases = []
    for line in open(path):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        name, probes = (s.strip() for s in line.split("|", 1))
        assert name not in [c[0] for c in cases], "probes.txt lists %s twice" % name
        for k in sorted(MACROS, key=len, reverse=True):  # QUADRANTS before QUAD
            probes = re.sub(r"\b%s\b" % k, MACROS[k], probes)
        cases.append((name, [p.split() for p in probes.split(";") if p.strip() and p.strip() != "renders"]))
    return cases


def render(prism, name, out_dir):
    """name: a corpus file, FILE@VARIANT (rendered with --variant VARIANT) or
    FILE#t=T (rendered with --frame-time T)."""
    file, _, variant = name.partition("@")
    file, _, time = file.partition("#t=")
    tag = (("_" + variant.replace(" ", "_")) if variant else "") + (("_t" + time) if time else "")
    exr = os.path.join(out_dir, os.path.splitext(file)[0] + tag + ".exr")
    extra = (["--variant", variant] if variant else []) + (["--frame-time", time] if time else [])
    try:
        r = subprocess.run([prism, "render", os.path.join(HERE, file), "-o", exr, "--res", "%dx%d" % (RES, RES),
                            "--spp", str(SPP), "--exposure-fixed"] + extra, capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        return None, "cannot run %s: %s" % (prism, e)
    if r.returncode != 0:
        return None, (r.stderr.strip().splitlines() or ["exit code %d" % r.returncode])[-1]
    return read_png(os.path.splitext(exr)[0] + ".png"), None


def check(img, probes, images):
    bg = at(img, 0.02, 0.02)
    failed = []
    for p in probes:
        kind, args = p[0], p[1:]
        if kind == "same":
            other = images.get(args[0])
            if other is None:
                failed.append("same %s: that file did not render" % args[0])
                continue
            diff = sum(abs(a - b) for ra, rb in zip(img[2], other[2]) for pa, pb in zip(ra, rb) for a, b in zip(pa, pb))
            mean = diff / (3.0 * img[0] * img[1])
            if mean > float(args[1] if len(args) > 1 else 3):
                failed.append("same %s: mean difference %.1f/255" % (args[0], mean))
            continue
        if kind == "brighter":
            a, b = at(img, float(args[0]), float(args[1])), at(img, float(args[2]), float(args[3]))
            if not luma(a) > float(args[4]) * luma(b):
                failed.append("brighter (%s, %s) than %s x (%s, %s): luma %.0f vs %.0f" % (args[0], args[1], args[4], args[2], args[3], luma(a), luma(b)))
            continue
        fx, fy = float(args[0]), float(args[1])
        v = at(img, fx, fy)
        d = max(abs(a - b) for a, b in zip(v, bg))
        ok = {"bg": lambda: d <= 24, "fg": lambda: d > 24}.get(kind, lambda: CLASSES[kind](*v))()
        if not ok:
            failed.append("%s at (%s, %s): pixel (%.0f, %.0f, %.0f), background (%.0f, %.0f, %.0f)" % ((kind, args[0], args[1]) + v + bg))
    return failed


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    prism, only = sys.argv[1], set(sys.argv[2:])
    cases = parse(os.path.join(HERE, "probes.txt"))
    listed = {n.partition("@")[0].partition("#")[0] for n, _ in cases}
    corpus = {f for f in os.listdir(HERE) if f.endswith((".gltf", ".glb"))}
    bad, checked = 0, 0
    for f in sorted(corpus - listed):
        print("FAIL %s: not in probes.txt" % f)
        bad += 1
    images = {}
    with tempfile.TemporaryDirectory() as out:
        for name, _ in cases:
            images[name], err = render(prism, name, out)
            if err:
                images[name] = err
        for name, probes in cases:
            if only and name not in only:
                continue
            img = images[name]
            checked += 1
            if isinstance(img, str):
                print("FAIL %s: refused: %s" % (name, img))
                bad += 1
                continue
            failed = check(img, probes, {k: v for k, v in images.items() if not isinstance(v, str)})
            print(("ok   %s" % name) if not failed else ("FAIL %s: %s" % (name, "; ".join(failed))))
            bad += bool(failed)
    print("%d of %d files failed" % (bad, checked))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
