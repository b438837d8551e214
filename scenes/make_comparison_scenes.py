#!/usr/bin/env python3
"""Writes the comparison scenes of scenes/ (README "Comparison scenes").

  colorchecker-booth/materials.gltf  ColorChecker chart in a viewing booth,
                                     each patch a measured-spectrum material
  colorchecker-booth/texture.gltf    the same chart as one RGB texture made
                                     from those spectra (same geometry/camera)
  cornell-box/cornell-box.gltf       the Cornell box with its measured walls
  rainbow/rainbow-srgb.gltf          saturated hue/value sweep, sRGB
  rainbow/rainbow-wrgb.gltf          the same in Adobe Wide Gamut RGB, with
                                     values outside the realisable gamut

Measured spectra are attached through material extras (valid glTF; other
viewers show baseColorFactor):
  "extras": {"prism:reflectance": {"csv": "<file in the scene folder>",
                                   "column": "<column name>"}}
The RGB of each spectrum (linear, under D65 for sRGB / D50 for wRGB) comes
from `build/bin/prism spectrum`, so build first. Pure Python otherwise.
Run: python3 scenes/make_comparison_scenes.py
"""
import csv, io, json, math, os, shutil, struct, subprocess, zlib, colorsys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PRISM = os.path.join(ROOT, "build", "bin", "prism")
DATA = os.path.join(ROOT, "uplift", "data", "reflectances")


def linear_rgb(csv_path, space):
    """name -> linear RGB of `space` ('srgb' or 'wrgb') under its white."""
    il = "D65" if space == "srgb" else "D50"
    out = subprocess.run([PRISM, "spectrum", csv_path, "--illuminant", il, "--csv"],
                         check=True, capture_output=True, text=True).stdout
    rows = csv.DictReader(io.StringIO(out))
    return {r["name"]: tuple(float(r[space + "_" + c]) for c in "rgb") for r in rows}


def encode(v, space):
    v = min(max(v, 0.0), 1.0)
    if space == "srgb":
        return v * 12.92 if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
    return v ** (256.0 / 563.0)


def png16(path, w, h, pixel):
    """16-bit RGB PNG: 8-bit quantisation would move colours by up to 0.4%."""
    rows = b"".join(b"\x00" + b"".join(struct.pack(">HHH", *pixel(x, y)) for x in range(w)) for y in range(h))

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, 2, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
    open(path, "wb").write(data)


class Gltf:
    def __init__(self):
        self.bin = bytearray()
        self.views, self.accessors, self.meshes, self.materials, self.nodes = [], [], [], [], []
        self.textures, self.images, self.samplers = [], [], []

    def accessor(self, values, ncomp, ctype, typ, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        fmt = {5126: "f", 5125: "I"}[ctype]
        data = struct.pack("<%d%s" % (len(values), fmt), *values)
        self.views.append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data), "target": target})
        self.bin.extend(data)
        acc = {"bufferView": len(self.views) - 1, "componentType": ctype, "count": len(values) // ncomp, "type": typ}
        if typ == "VEC3" and ctype == 5126:
            acc["min"] = [min(values[i::3]) for i in range(3)]
            acc["max"] = [max(values[i::3]) for i in range(3)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def mesh(self, quads, material):
        """quads: list of (corner, edge_u, edge_v); normal = u x v; uv over the quad."""
        pos, nrm, uv, idx = [], [], [], []
        for c, u, v in quads:
            n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
            ln = math.sqrt(sum(x * x for x in n))
            n = [x / ln for x in n]
            base = len(pos) // 3
            for a, b in [(0, 0), (1, 0), (1, 1), (0, 1)]:
                pos += [c[i] + a * u[i] + b * v[i] for i in range(3)]
                nrm += n
                uv += [a, 1 - b]
            idx += [base, base + 1, base + 2, base, base + 2, base + 3]
        attrs = {"POSITION": self.accessor(pos, 3, 5126, "VEC3", 34962),
                 "NORMAL": self.accessor(nrm, 3, 5126, "VEC3", 34962),
                 "TEXCOORD_0": self.accessor(uv, 2, 5126, "VEC2", 34962)}
        self.meshes.append({"primitives": [{"attributes": attrs, "material": material,
                                            "indices": self.accessor(idx, 1, 5125, "SCALAR", 34963)}]})
        return len(self.meshes) - 1

    def material(self, name, rgb, spectrum=None, texture=None, emissive=None, roughness=0.9):
        m = {"name": name, "doubleSided": True, "pbrMetallicRoughness": {"baseColorFactor": [rgb[0], rgb[1], rgb[2], 1.0],
                                                     "metallicFactor": 0.0, "roughnessFactor": roughness}}
        if texture is not None:
            m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": texture}
        if spectrum:
            m["extras"] = {"prism:reflectance": {"csv": spectrum[0], "column": spectrum[1]}}
        if emissive:
            m["emissiveFactor"] = [1.0, 1.0, 1.0]
            m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": emissive}}
        self.materials.append(m)
        return len(self.materials) - 1

    def texture(self, uri, nearest):
        f = 9728 if nearest else 9729
        self.samplers.append({"magFilter": f, "minFilter": f, "wrapS": 33071, "wrapT": 33071})
        self.images.append({"uri": uri})
        self.textures.append({"source": len(self.images) - 1, "sampler": len(self.samplers) - 1})
        return len(self.textures) - 1

    def node(self, name, **kw):
        self.nodes.append(dict(name=name, **kw))

    def write(self, folder, name, camera, comment):
        bin_name = name + ".bin"
        g = {"asset": {"version": "2.0", "generator": "prism scenes/make_comparison_scenes.py", "extras": {"note": comment}},
             "extensionsUsed": ["KHR_materials_emissive_strength"],
             "scene": 0, "scenes": [{"name": name, "nodes": list(range(len(self.nodes)))}],
             "nodes": self.nodes, "cameras": [camera], "meshes": self.meshes, "materials": self.materials,
             "buffers": [{"uri": bin_name, "byteLength": len(self.bin)}],
             "bufferViews": self.views, "accessors": self.accessors}
        if self.textures:
            g.update(textures=self.textures, images=self.images, samplers=self.samplers)
        open(os.path.join(folder, bin_name), "wb").write(self.bin)
        with open(os.path.join(folder, name + ".gltf"), "w") as f:
            json.dump(g, f, indent=1)
        print("wrote", os.path.join(folder, name + ".gltf"))


def look_at_rotation(eye, target):
    """Quaternion turning the glTF camera (looking down -z, +y up) towards target."""
    f = [target[i] - eye[i] for i in range(3)]
    ln = math.sqrt(sum(x * x for x in f))
    f = [x / ln for x in f]
    yaw = math.atan2(-f[0], -f[2])
    pitch = math.asin(f[1])
    cy, sy, cp, sp = math.cos(yaw / 2), math.sin(yaw / 2), math.cos(pitch / 2), math.sin(pitch / 2)
    return [cy * sp, sy * cp, -sy * sp, cy * cp]  # q = yaw(y) * pitch(x)


# --- ColorChecker booth ------------------------------------------------------
def booth(textured):
    folder = os.path.join(HERE, "colorchecker-booth")
    shutil.copy(os.path.join(DATA, "colorchecker_n_ohta.csv"), os.path.join(folder, "colorchecker.csv"))
    rgb = linear_rgb(os.path.join(folder, "colorchecker.csv"), "srgb")
    names = list(rgb.keys())
    g = Gltf()
    # Booth walls: the measured neutral 6.5 patch (so the truth channel is
    # fully measured); the chart's surround: black 2.
    wall = g.material("booth wall (neutral 6.5)", rgb[names[20]], ("colorchecker.csv", names[20]))
    surround = g.material("chart surround (black 2)", rgb[names[23]], ("colorchecker.csv", names[23]))
    lamp = g.material("booth lamp", (0, 0, 0), emissive=8.0)
    W, H, D = 1.6, 1.1, 1.0
    g.node("booth", mesh=g.mesh([((-W / 2, 0, -D), (W, 0, 0), (0, 0, D)),          # floor
                                  ((-W / 2, 0, -D), (0, H, 0), (W, 0, 0)),          # back wall
                                  ((-W / 2, 0, 0), (0, H, 0), (0, 0, -D)),          # left wall
                                  ((W / 2, 0, -D), (0, H, 0), (0, 0, D)),           # right wall
                                  ((-W / 2, H, 0), (W, 0, 0), (0, 0, -D))], wall))   # ceiling
    g.node("lamp", mesh=g.mesh([((-0.5, H - 0.01, -0.25), (1.0, 0, 0), (0, 0, -0.5))], lamp))
    cw, chh = 0.9, 0.6  # the chart on the back wall
    x0, y0, z = -cw / 2, 0.25, -D + 0.005
    g.node("chart surround", mesh=g.mesh([((x0 - 0.02, y0 - 0.02, z), (cw + 0.04, 0, 0), (0, chh + 0.04, 0))], surround))
    pw, ph, gap = cw / 6, chh / 4, 0.012
    if textured:
        size = 64
        def pixel(x, y):
            px, py = min(x * 6 // (6 * size), 5), min(y * 4 // (4 * size), 3)
            c = rgb[names[py * 6 + px]]
            return tuple(int(round(encode(v, "srgb") * 65535)) for v in c)
        png16(os.path.join(folder, "chart.png"), 6 * size, 4 * size, pixel)
        tex = g.texture("chart.png", nearest=True)
        # Patches as quads cut from one texture, with the same gaps as the
        # material scene, so both scenes have identical geometry.
        m = g.material("chart texture", (1, 1, 1), texture=tex)
        quads = []
        for i in range(24):
            r, c = divmod(i, 6)
            quads.append(((x0 + c * pw + gap / 2, y0 + (3 - r) * ph + gap / 2, z + 0.002), (pw - gap, 0, 0), (0, ph - gap, 0)))
        mesh = g.mesh(quads, m)
        # UVs: each patch samples the centre of its texel block.
        acc = g.meshes[mesh]["primitives"][0]["attributes"]["TEXCOORD_0"]
        uv = []
        for i in range(24):
            r, c = divmod(i, 6)
            u0, u1 = (c + 0.1) / 6, (c + 0.9) / 6
            v0, v1 = (r + 0.1) / 4, (r + 0.9) / 4
            uv += [u0, v1, u1, v1, u1, v0, u0, v0]
        view = g.views[g.accessors[acc]["bufferView"]]
        g.bin[view["byteOffset"]:view["byteOffset"] + view["byteLength"]] = struct.pack("<%df" % len(uv), *uv)
        g.node("chart", mesh=mesh)
    else:
        for i in range(24):
            r, c = divmod(i, 6)
            m = g.material(names[i], rgb[names[i]], ("colorchecker.csv", names[i]))
            g.node(names[i], mesh=g.mesh([((x0 + c * pw + gap / 2, y0 + (3 - r) * ph + gap / 2, z + 0.002),
                                           (pw - gap, 0, 0), (0, ph - gap, 0))], m))
    eye, target = (0, 0.62, 1.35), (0, 0.52, -D)
    g.node("camera", camera=0, translation=list(eye), rotation=look_at_rotation(eye, target))
    cam = {"type": "perspective", "perspective": {"yfov": 0.62, "znear": 0.01, "aspectRatio": 1.5}}
    g.write(folder, "texture" if textured else "materials", cam,
            "ColorChecker booth; patch RGB = linear sRGB of N. Ohta's spectra under D65")


# --- Cornell box ---------------------------------------------------------------
def cornell():
    folder = os.path.join(HERE, "cornell-box")
    shutil.copy(os.path.join(DATA, "cornell_box.csv"), os.path.join(folder, "cornell_box.csv"))
    rgb = linear_rgb(os.path.join(folder, "cornell_box.csv"), "srgb")
    g = Gltf()
    white = g.material("white", rgb["white"], ("cornell_box.csv", "white"))
    green = g.material("green", rgb["green"], ("cornell_box.csv", "green"))
    red = g.material("red", rgb["red"], ("cornell_box.csv", "red"))
    light = g.material("light", (0, 0, 0), emissive=17.0)
    s = 0.5488  # metres, the Cornell measurements
    g.node("walls", mesh=g.mesh([((0, 0, 0), (0, 0, -s), (s, 0, 0)),          # floor (normal +y)
                                  ((0, s, -s), (0, 0, s), (s, 0, 0)),          # ceiling
                                  ((0, 0, -s), (0, s, 0), (s, 0, 0))], white))  # back
    g.node("left wall", mesh=g.mesh([((0, 0, 0), (0, s, 0), (0, 0, -s))], red))
    g.node("right wall", mesh=g.mesh([((s, 0, -s), (0, s, 0), (0, 0, s))], green))
    g.node("light", mesh=g.mesh([((0.213, s - 0.001, -0.227), (0.13, 0, 0), (0, 0, -0.105))], light))

    def block(cx, cz, w, h, angle):
        ca, sa = math.cos(angle), math.sin(angle)
        u, v = (w * ca, 0, -w * sa), (w * sa, 0, w * ca)
        c = (cx - (u[0] + v[0]) / 2, 0, cz - (u[2] + v[2]) / 2)
        p = [c, (c[0] + u[0], 0, c[2] + u[2]), (c[0] + u[0] + v[0], 0, c[2] + u[2] + v[2]), (c[0] + v[0], 0, c[2] + v[2])]
        up = (0, h, 0)
        quads = [((p[0][0], h, p[0][2]), v, u)]
        for i in range(4):
            a, b = p[i], p[(i + 1) % 4]
            quads.append((a, (b[0] - a[0], 0, b[2] - a[2]), up))
        return g.mesh(quads, white)
    g.node("short block", mesh=block(0.37, -0.17, 0.165, 0.165, -0.29))
    g.node("tall block", mesh=block(0.18, -0.37, 0.165, 0.33, 0.29))
    eye = (s / 2, s / 2, 1.0)
    g.node("camera", camera=0, translation=list(eye), rotation=[0, 0, 0, 1])
    cam = {"type": "perspective", "perspective": {"yfov": 0.69, "znear": 0.01, "aspectRatio": 1.0}}
    g.write(folder, "cornell-box", cam, "Cornell box, measured wall reflectances; light: illuminant cornell_box_light")


# --- Rainbow -------------------------------------------------------------------
def rainbow(space):
    folder = os.path.join(HERE, "rainbow")
    w, h = 512, 256

    def colour(x, y):
        hue, val = x / (w - 1), 1.0 - 0.75 * (y / (h - 1))
        r, g_, b = colorsys.hsv_to_rgb(hue, 1.0, val)
        # Full saturation: every primary hue at full chroma. In wRGB most of
        # the band lies outside the realisable gamut (Figure 9).
        return tuple(int(round(encode(c, space) * 65535)) for c in (r, g_, b))
    png16(os.path.join(folder, "rainbow-%s.png" % space), w, h, colour)
    g = Gltf()
    tex = g.texture("rainbow-%s.png" % space, nearest=False)
    m = g.material("rainbow", (1, 1, 1), texture=tex)
    g.node("rainbow", mesh=g.mesh([((-1, -0.5, 0), (2, 0, 0), (0, 1, 0))], m))
    g.node("camera", camera=0, translation=[0, 0, 1.8], rotation=[0, 0, 0, 1])
    cam = {"type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.01, "aspectRatio": 2.0}}
    g.write(folder, "rainbow-" + space, cam, "fully saturated hue x value sweep, texture in %s (render with --space %s)" % (space, space))


booth(textured=False)
booth(textured=True)
cornell()
rainbow("srgb")
rainbow("wrgb")
