#!/usr/bin/env python3
"""Renders every file named in probes.txt with a prism executable and checks
what its PNG preview must show at a few points (README.md, "looks like"):
background or geometry, a colour class, one point brighter than another, or
the same picture as another file of the corpus, or, for an extension, what
the extension changes against the file's *base* (the same file with the
extension stripped from its materials, made here). Python standard library only.

  python3 tests/data/gltf-conformance/check_render.py PRISM [FILE...]

Prints one line per file (ok / FAIL with the failed probes) and exits 1 if a
file fails or is refused. A probes.txt entry FILE@NAME renders FILE with
--variant NAME (KHR_materials_variants), FILE@t=S[,anim=NAME...] at --frame-time S
(and --animation NAME); FILE#MOD,... renders a copy of FILE
changed by the named modifiers (MODIFIERS; the base gets them too). Renders are 64x64 at 16 spp (about 0.05 s each).
Probe coordinates are fractions of the image, x to the right, y down; with
the standard camera a world point (wx, wy, 0) is at ((wx + 2) / 4, (2 - wy) / 4).
"""
import json, math, os, re, struct, subprocess, sys, tempfile, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
RES, SPP = 64, 16

# Macros of probes.txt
MACROS = {
    # the standard quad: geometry at 4 inner points, background at 4 outer ones
    "QUAD": "fg 0.3 0.3; fg 0.7 0.3; fg 0.3 0.7; fg 0.7 0.7; bg 0.15 0.5; bg 0.85 0.5; bg 0.5 0.15; bg 0.5 0.85",
    # the QUADRANTS texture on the standard quad
    "QUADRANTS": "red 0.36 0.36; green 0.64 0.36; blue 0.36 0.64; white 0.64 0.64; bg 0.15 0.5; bg 0.85 0.5",
}


def _tilt(d, deg):
    """Every mesh node turned by DEG about +x (a quad then shows grazing angles)."""
    h = math.radians(deg) / 2
    for n in d["nodes"]:
        if "mesh" in n:
            n["rotation"] = [math.sin(h), 0.0, 0.0, math.cos(h)]


def _dark(d):
    """Black base colour (no texture): only what the surface reflects is left."""
    for m in d.get("materials", []):
        pbr = m.setdefault("pbrMetallicRoughness", {})
        pbr["baseColorFactor"] = [0.0, 0.0, 0.0, 1.0]
        pbr.pop("baseColorTexture", None)


def _dispersion(d, v):
    """KHR_materials_dispersion's value set to v (20 / v the Abbe number)."""
    for m in d.get("materials", []):
        e = m.get("extensions", {}).get("KHR_materials_dispersion")
        if e is not None:
            e["dispersion"] = v


# FILE#MOD,...: the file (and its base) changed before rendering.
MODIFIERS = {"tilt70": lambda d: _tilt(d, -70), "dark": _dark, "dispersion20": lambda d: _dispersion(d, 20)}


def strip_extensions(d, names):
    """The base of an extension probe: NAMES removed from every material and
    from extensionsUsed / extensionsRequired."""
    for m in d.get("materials", []):
        ext = m.get("extensions", {})
        for n in names:
            ext.pop(n, None)
        if "extensions" in m and not ext:
            del m["extensions"]
    for key in ("extensionsUsed", "extensionsRequired"):
        if key in d:
            d[key] = [n for n in d[key] if n not in names]
            if not d[key]:
                del d[key]
    return d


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


def render_options(suffix):
    """FILE@VARIANT: --variant VARIANT; FILE@t=S[,anim=NAME...]: --frame-time S
    and --animation NAME (in the order given)."""
    if "=" not in suffix:
        return ["--variant", suffix] if suffix else []
    extra = []
    for item in suffix.split(","):
        key, _, value = item.partition("=")
        extra += {"t": ["--frame-time"], "anim": ["--animation"]}[key] + [value]
    return extra


def render(prism, name, out_dir, strip=(), seed=0):
    """name: a corpus file, FILE@VARIANT (--variant VARIANT), FILE@t=SECONDS[,anim=NAME...]
    (render_options) or FILE#MOD,... (a copy changed by MODIFIERS; before any @);
    strip: extensions to remove (the base of an extension probe); seed: --seed."""
    file, _, variant = name.partition("@")
    file, _, mods = file.partition("#")
    tag = re.sub(r"[^A-Za-z0-9]+", "_", name + ("-" + "-".join(strip) if strip else "") + "-%d" % seed)
    exr = os.path.join(out_dir, tag + ".exr")
    path = os.path.join(HERE, file)
    if mods or strip:
        d = json.load(open(path))
        for m in filter(None, mods.split(",")):
            MODIFIERS[m](d)
        strip_extensions(d, strip)
        path = os.path.join(out_dir, tag + ".gltf")  # the corpus files hold their data in data URIs
        json.dump(d, open(path, "w"))
    extra = render_options(variant)
    try:
        r = subprocess.run([prism, "render", path, "-o", exr, "--res", "%dx%d" % (RES, RES),
                            "--spp", str(SPP), "--exposure-fixed", "--seed", str(seed)] + extra, capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        return None, "cannot run %s: %s" % (prism, e)
    if r.returncode != 0:
        return None, (r.stderr.strip().splitlines() or ["exit code %d" % r.returncode])[-1]
    return read_png(os.path.splitext(exr)[0] + ".png"), None


def region(img, x0, y0, x1, y1):
    w, h, px = img
    return [px[y][x] for y in range(int(y0 * h), int(y1 * h)) for x in range(int(x0 * w), int(x1 * w))]


def effect(a, b, a2, b2, box, opponent=False):
    """The change from base b to render a over the box, as a signal above
    noise: D = a - b at seed 0 and D2 = a2 - b2 at seed 2 are two independent
    estimates of the same change, so E[D D2] (per pixel, summed over the
    channels) is the squared change with the noise averaged out. Returns
    (rms change in /255, z: mean(D D2) over its standard error). opponent:
    the change of red minus blue only (a change of colour, not of light)."""
    ra, rb, ra2, rb2 = (region(i, *box) for i in (a, b, a2, b2))
    if opponent:
        ra, rb, ra2, rb2 = ([(p[0] - p[2],) * 3 for p in r] for r in (ra, rb, ra2, rb2))
    prods = [sum((p - q) * (p2 - q2) for p, q, p2, q2 in zip(pa, pb, pa2, pb2)) / 3.0
             for pa, pb, pa2, pb2 in zip(ra, rb, ra2, rb2)]
    n = len(prods)
    m = sum(prods) / n
    sd = math.sqrt(max(1e-12, sum((v - m) ** 2 for v in prods) / (n - 1)))
    return math.sqrt(max(0.0, m)), m / (sd / math.sqrt(n))


def channel_means(img, box):
    r = region(img, *box)
    return [sum(p[c] for p in r) / len(r) for c in range(3)]


def luma_sd(img, box):
    l = [luma(p) for p in region(img, *box)]
    m = sum(l) / len(l)
    return math.sqrt(sum((v - m) ** 2 for v in l) / len(l))


def chroma(img, box):
    r = region(img, *box)
    return sum(max(p) - min(p) for p in r) / len(r)


def hue_spread(img, box, min_chroma=8):
    """Circular standard deviation (degrees) of the hue of the pixels with
    chroma above min_chroma (0 if fewer than 8 such pixels)."""
    hs = []
    for r, g, b in region(img, *box):
        if max(r, g, b) - min(r, g, b) > min_chroma:
            hs.append(math.atan2(math.sqrt(3) * (g - b), 2 * r - g - b))
    if len(hs) < 8:
        return 0.0
    c, s = sum(math.cos(h) for h in hs) / len(hs), sum(math.sin(h) for h in hs) / len(hs)
    return math.degrees(math.sqrt(-2 * math.log(max(1e-12, math.hypot(c, s)))))


# Kinds that compare the render with its base (see probes.txt).
BASE_KINDS = {"differs", "unchanged", "recolours", "tint", "luma", "contrast", "chroma", "hues"}


def check_base(img, base, img2, base2, p):
    """One probe against the base; img2, base2: both rendered with seed 2."""
    kind, box, rest = p[0], tuple(float(v) for v in p[1:5]), p[5:]
    if kind in ("differs", "unchanged", "recolours"):
        rms, z = effect(img, base, img2, base2, box, opponent=kind == "recolours")
        if kind != "unchanged" and not (z >= 5 and rms >= 1):
            return "%s %s: rms change %.1f/255 at z = %.1f, want >= 1/255 at z >= 5" % (kind, " ".join(p[1:5]), rms, z)
        if kind == "unchanged" and not (z < 3 or rms < 1):
            return "unchanged %s: rms change %.1f/255 at z = %.1f" % (" ".join(p[1:5]), rms, z)
        return None
    if kind == "tint":
        c1, c2, f = "rgb".index(rest[0]), "rgb".index(rest[1]), float(rest[2])
        a, b = channel_means(img, box), channel_means(base, box)
        ratio = (a[c1] / max(b[c1], 1e-3)) / max(a[c2] / max(b[c2], 1e-3), 1e-3)
        return None if ratio >= f else "tint %s %s/%s: %.3f, want >= %s" % (" ".join(p[1:5]), rest[0], rest[1], ratio, rest[2])
    if kind == "luma":
        f = float(rest[0])
        ratio = luma(channel_means(img, box)) / max(luma(channel_means(base, box)), 1e-3)
        ok = ratio >= f if f >= 1 else ratio <= f
        return None if ok else "luma %s: %.3f of the base's, want %s %s" % (" ".join(p[1:5]), ratio, ">=" if f >= 1 else "<=", rest[0])
    if kind == "contrast":
        a, b = luma_sd(img, box), luma_sd(base, box)
        return None if a >= float(rest[0]) * b else "contrast %s: luma sd %.1f vs the base's %.1f, want x %s" % (" ".join(p[1:5]), a, b, rest[0])
    if kind == "chroma":
        a, b = chroma(img, box), chroma(base, box)
        return None if a - b >= float(rest[0]) else "chroma %s: %.1f vs the base's %.1f, want + %s" % (" ".join(p[1:5]), a, b, rest[0])
    if kind == "hues":
        a = hue_spread(img, box)
        return None if a >= float(rest[0]) else "hues %s: spread %.1f degrees, want >= %s" % (" ".join(p[1:5]), a, rest[0])
    return "unknown probe " + kind


def check(img, probes, images):
    bg = at(img, 0.02, 0.02)
    failed = []
    for p in probes:
        kind, args = p[0], p[1:]
        if kind == "base" or kind in BASE_KINDS:
            continue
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
            strip = [p[1].split(",") for p in probes if p[0] == "base"]
            if any(p[0] in BASE_KINDS for p in probes):
                if not strip:
                    failed.append("a probe against the base, but no 'base EXT' probe")
                else:
                    base, err = render(prism, name, out, strip=strip[0])
                    img2, err2 = render(prism, name, out, seed=2)
                    base2, err3 = render(prism, name, out, strip=strip[0], seed=2)
                    if err or err2 or err3:
                        failed.append("base or second-seed render refused: %s" % (err or err2 or err3))
                    else:
                        failed += [f for f in (check_base(img, base, img2, base2, p) for p in probes if p[0] in BASE_KINDS) if f]
                        if os.environ.get("PRISM_PROBES_VERBOSE"):  # the measured values, pass or fail
                            for p in probes:
                                if p[0] in BASE_KINDS:
                                    print("     %s: %s" % (" ".join(p), check_base(img, base, img2, base2, p[:7] + ["1e9"] if p[0] == "tint" else p[:5] + ["1e9"]) if p[0] not in ("differs", "unchanged", "recolours") else "rms %.1f z %.1f" % effect(img, base, img2, base2, tuple(float(v) for v in p[1:5]), p[0] == "recolours") or "-"))
            print(("ok   %s" % name) if not failed else ("FAIL %s: %s" % (name, "; ".join(failed))))
            bad += bool(failed)
    print("%d of %d files failed" % (bad, checked))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
