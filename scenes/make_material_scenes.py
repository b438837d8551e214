#!/usr/bin/env python3
"""Writes the material-extension gallery scenes (issue 13) into scenes/materials/:

  prism-spectrum.gltf  a dispersive F2 prism (KHR_materials_dispersion, and
                       "prism:ior": "F2" for the catalogue's Sellmeier IOR)
                       throwing a bright slit's light onto a white screen;
                       render with --no-env
  liquid-glass.gltf    a glass of red liquid: glass cup (transmission, ior 1.5,
                       volume) holding a liquid (ior 1.33, volume with an
                       attenuation colour) whose mesh overlaps the cup's wall
                       by 1 mm, as the media rule asks (docs/materials.md, "Media")
  liquid-glass-gap.gltf  the same with the liquid 0.5 mm inside the cavity
                       (an air gap: glass/air and air/liquid interfaces)
  liquid-glass(-gap)-grey.gltf  both with a grey liquid (attenuation colour
                       0.5, uplifted flat: spectral and RGB absorption agree)
  liquid-column.gltf   the same liquid without its glass, 2 cm above the floor
                       (Cycles peer: no nested media, no coincident surfaces)
  soap-bubble.gltf     thin-walled bubbles (transmission, ior 1.0,
                       iridescence ior 1.33, 250-650 nm film)
  car-paint.gltf       red metallic-flake-like paint under a clear coat,
                       next to the same paint without the coat
  velvet.gltf          sheen swatches (KHR_materials_sheen) in four colours
  metals.gltf          measured gold, copper, silver, aluminium spheres
                       ("prism:conductor") next to their glTF factors

Each scene has a floor, a camera and no punctual lights (uniform
environment unless noted). The extensions are read by the glTF loader into
`struct Material` (renderer/scene/scene.h). Pure Python.
Run: python3 scenes/make_material_scenes.py
"""
import json, math, os, struct, sys, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import gltf_shapes as shapes  # noqa: E402

OUT = os.path.join(HERE, "materials")


def cylinder(r, y0, y1, slices, inside=False, caps=True):
    """A closed cylinder around +y (inside=True: normals inward, for cavities)."""
    pos, nrm, uv, idx = [], [], [], []
    s = -1 if inside else 1

    def quad(a, b, c, d):
        i = [a, b, c, a, c, d]
        idx.extend(i if not inside else [i[0], i[2], i[1], i[3], i[5], i[4]])

    for i in range(slices + 1):
        ph = 2 * math.pi * i / slices
        x, z = math.cos(ph), -math.sin(ph)
        for y in (y0, y1):
            pos += [r * x, y, r * z]
            nrm += [s * x, 0, s * z]
            uv += [i / slices, 0 if y == y0 else 1]
    for i in range(slices):
        a = 2 * i
        quad(a, a + 2, a + 3, a + 1)
    if caps:
        for y, ny in ((y0, -1), (y1, 1)):
            c = len(pos) // 3
            pos += [0, y, 0]
            nrm += [0, s * ny, 0]
            uv += [0.5, 0.5]
            for i in range(slices + 1):
                ph = 2 * math.pi * i / slices
                pos += [r * math.cos(ph), y, -r * math.sin(ph)]
                nrm += [0, s * ny, 0]
                uv += [0, 0]
            for i in range(slices):
                t = [c, c + 1 + i, c + 2 + i] if ny > 0 else [c, c + 2 + i, c + 1 + i]
                idx += t if not inside else [t[0], t[2], t[1]]
    return pos, nrm, uv, idx


def open_cup(r_out, r_in, y0, y_in, y_top, slices):
    """An open glass cup around +y as one closed surface (outward normals):
    outer wall and bottom from y0, a cavity of radius r_in down to y_in, and
    the rim annulus at y_top. (Two closed cylinders, one inside out, would
    leave a lid: ray tracers do not subtract solids.)"""
    pos, nrm, uv, idx = [], [], [], []

    def ring(r, y, n):  # slices + 1 vertices around +y; n(x, z) gives the normal
        start = len(pos) // 3
        for i in range(slices + 1):
            ph = 2 * math.pi * i / slices
            x, z = math.cos(ph), -math.sin(ph)
            pos.extend([r * x, y, r * z])
            nrm.extend(n(x, z))
            uv.extend([i / slices, y])
        return start

    def band(a, b, flip):  # quads between two rings of the same count
        for i in range(slices):
            q = [a + i, a + i + 1, b + i + 1, a + i, b + i + 1, b + i]
            idx.extend(q if not flip else [q[0], q[2], q[1], q[3], q[5], q[4]])

    def disc(r, y, up):
        c = len(pos) // 3
        pos.extend([0, y, 0])
        nrm.extend([0, 1 if up else -1, 0])
        uv.extend([0.5, 0.5])
        e = ring(r, y, lambda x, z: (0, 1 if up else -1, 0))
        for i in range(slices):
            t = [c, e + i, e + i + 1]
            idx.extend(t if up else [t[0], t[2], t[1]])

    out_lo = ring(r_out, y0, lambda x, z: (x, 0, z))
    out_hi = ring(r_out, y_top, lambda x, z: (x, 0, z))
    band(out_lo, out_hi, False)
    in_lo = ring(r_in, y_in, lambda x, z: (-x, 0, -z))
    in_hi = ring(r_in, y_top, lambda x, z: (-x, 0, -z))
    band(in_lo, in_hi, True)
    rim_out = ring(r_out, y_top, lambda x, z: (0, 1, 0))
    rim_in = ring(r_in, y_top, lambda x, z: (0, 1, 0))
    band(rim_out, rim_in, False)
    disc(r_out, y0, False)
    disc(r_in, y_in, True)
    return pos, nrm, uv, idx


def prism_shape(side, length):
    """A triangular prism (apex angle 60°) along z, base on y = 0."""
    h = side * math.sqrt(3) / 2
    a, b, c = (-side / 2, 0), (side / 2, 0), (0, h)
    pos, nrm, uv, idx = [], [], [], []

    def face(pts):
        base = len(pos) // 3
        p = [pts[i] for i in range(len(pts))]
        u = [p[1][k] - p[0][k] for k in range(3)]
        v = [p[2][k] - p[0][k] for k in range(3)]
        n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        ln = math.sqrt(sum(x * x for x in n))
        for q in p:
            pos.extend(q)
            nrm.extend([x / ln for x in n])
            uv.extend([0, 0])
        for i in range(1, len(p) - 1):
            idx.extend([base, base + i, base + i + 1])

    z0, z1 = -length / 2, length / 2
    A0, B0, C0 = (a[0], a[1], z0), (b[0], b[1], z0), (c[0], c[1], z0)
    A1, B1, C1 = (a[0], a[1], z1), (b[0], b[1], z1), (c[0], c[1], z1)
    face([A0, C0, B0])
    face([A1, B1, C1])
    face([A0, A1, C1, C0])
    face([B0, C0, C1, B1])
    face([A0, B0, B1, A1])
    return pos, nrm, uv, idx


class Gltf:
    def __init__(self):
        self.bin = bytearray()
        self.views, self.accessors, self.meshes, self.materials, self.nodes = [], [], [], [], []
        self.used = set()
        self.images, self.textures = [], []

    def texture(self, png_name):
        """A texture of a PNG beside the scene (written by write_png)."""
        self.images.append({"uri": png_name})
        self.textures.append({"source": len(self.images) - 1})
        return len(self.textures) - 1

    def accessor(self, values, ncomp, ctype, typ):
        fmt = "<%d%s" % (len(values), "I" if ctype == 5125 else "f")
        while len(self.bin) % 4:
            self.bin.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": struct.calcsize(fmt)})
        self.bin += struct.pack(fmt, *values)
        acc = {"bufferView": len(self.views) - 1, "componentType": ctype, "count": len(values) // ncomp, "type": typ}
        if typ == "VEC3":
            acc["min"] = [min(values[i::3]) for i in range(3)]
            acc["max"] = [max(values[i::3]) for i in range(3)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def mesh(self, shape, material):
        pos, nrm, uv, idx = shape
        prim = {"attributes": {"POSITION": self.accessor(pos, 3, 5126, "VEC3"), "NORMAL": self.accessor(nrm, 3, 5126, "VEC3"),
                               "TEXCOORD_0": self.accessor(uv, 2, 5126, "VEC2")},
                "indices": self.accessor(idx, 1, 5125, "SCALAR"), "material": material}
        self.meshes.append({"primitives": [prim]})
        return len(self.meshes) - 1

    def material(self, name, rgb=(0.8, 0.8, 0.8), metallic=0.0, roughness=0.5, ext=None, extras=None,
                 emissive=None, double_sided=False):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0], "metallicFactor": metallic,
                                                     "roughnessFactor": roughness}}
        if ext:
            m["extensions"] = ext
            self.used.update(ext.keys())
        if extras:
            m["extras"] = extras
        if emissive:
            m["emissiveFactor"] = list(emissive[:3])
            if len(emissive) > 3:
                m.setdefault("extensions", {})["KHR_materials_emissive_strength"] = {"emissiveStrength": emissive[3]}
                self.used.add("KHR_materials_emissive_strength")
        if double_sided:
            m["doubleSided"] = True
        self.materials.append(m)
        return len(self.materials) - 1

    def node(self, mesh=None, t=(0, 0, 0), r=None, s=None, **kw):
        n = dict(kw)
        if mesh is not None:
            n["mesh"] = mesh
        n["translation"] = list(t)
        if r:
            n["rotation"] = list(r)
        if s:
            n["scale"] = list(s)
        self.nodes.append(n)

    def write(self, name, eye, target, yfov=0.6, bin_name=None, render=None):
        """bin_name: use that scene's .bin (the same geometry) instead of writing one.
        render: the scene's own render settings, asset extras "prism:render"
        (docs/scene-settings.md): what a plain `prism render` needs to show it."""
        # look-at camera (glTF cameras look down -Z)
        f = [target[i] - eye[i] for i in range(3)]
        ln = math.sqrt(sum(x * x for x in f))
        f = [x / ln for x in f]
        yaw = math.atan2(-f[0], -f[2])
        pitch = math.asin(max(-1, min(1, f[1])))
        cy, sy, cp, sp = math.cos(yaw / 2), math.sin(yaw / 2), math.cos(pitch / 2), math.sin(pitch / 2)
        q = [cy * sp, sy * cp, -sy * sp, cy * cp]  # yaw about y, then pitch about x
        self.nodes.append({"camera": 0, "translation": list(eye), "rotation": q})
        g = {"asset": {"version": "2.0", "generator": "prism scenes/make_material_scenes.py"}, "scene": 0,
             "scenes": [{"nodes": list(range(len(self.nodes)))}], "nodes": self.nodes, "meshes": self.meshes,
             "materials": self.materials,
             "cameras": [{"type": "perspective", "perspective": {"yfov": yfov, "aspectRatio": 16 / 9, "znear": 0.01}}],
             "buffers": [{"byteLength": len(self.bin), "uri": (bin_name or name) + ".bin"}], "bufferViews": self.views,
             "accessors": self.accessors}
        if render:
            g["asset"]["extras"] = {"prism:render": render}
        if self.used:
            g["extensionsUsed"] = sorted(self.used)
        if self.images:
            g["images"], g["textures"] = self.images, self.textures
        os.makedirs(OUT, exist_ok=True)
        if bin_name:
            with open(os.path.join(OUT, bin_name + ".bin"), "rb") as fb:
                if fb.read() != bytes(self.bin):
                    sys.exit("make_material_scenes.py: %s.bin is not %s's geometry" % (bin_name, name))
        else:
            with open(os.path.join(OUT, name + ".bin"), "wb") as fb:
                fb.write(self.bin)
        with open(os.path.join(OUT, name + ".gltf"), "w") as fj:
            json.dump(g, fj, indent=1)
            fj.write("\n")


def write_png(name, w, h, pixel):
    """An 8-bit RGB PNG in scenes/materials/ (pure Python); pixel(x, y) -> (r, g, b) in 0..255."""
    raw = b"".join(b"\0" + bytes(c for x in range(w) for c in pixel(x, y)) for y in range(h))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def floor(g, rgb=(0.6, 0.6, 0.6), half=4.0):
    g.node(g.mesh(shapes.box(half, 0.01, half), g.material("floor", rgb, 0.0, 0.9)), t=(0, -0.01, 0))


def glass_ext(ior, volume=None, dispersion=None):
    e = {"KHR_materials_transmission": {"transmissionFactor": 1.0}, "KHR_materials_ior": {"ior": ior}}
    if volume:
        e["KHR_materials_volume"] = volume
    if dispersion:
        e["KHR_materials_dispersion"] = {"dispersion": dispersion}
    return e


def prism_spectrum():
    """A dark room: a lamp strip 25 mm wide, a black aperture wall with a
    25 mm slit, a 60-degree prism of a very dispersive glass (n_d 1.75,
    Abbe number 12 through KHR_materials_dispersion: n 1.70-1.81 over the
    visible) at minimum deviation, and a white screen 0.6 m behind it,
    perpendicular to the beam; a dim environment (--env-strength 0.03) to
    see the bench by. The spectrum on the screen is a
    caustic of the lamp through two delta refractions: a unidirectional path
    tracer finds it only by BSDF sampling from the screen, so it needs many
    samples (--spp 4096 and more); render with --no-env."""
    g = Gltf()
    # No floor, and baffles without a specular layer: lamp light scattered by
    # anything would reach the screen through the prism everywhere.
    n_d, side, length = 1.75, 0.3, 1.0
    h = side * math.sqrt(3) / 2
    dev = 2 * math.asin(n_d * math.sin(math.radians(30))) - math.radians(60)  # minimum deviation
    # the beam in the prism's own frame (apex up, base on y = 0): horizontal inside at y_b
    yb = 0.4 * h
    p1 = (-side / 2 + yb / math.tan(math.radians(60)), yb)
    p2 = (side / 2 - yb / math.tan(math.radians(60)), yb)
    d_in = (math.cos(dev / 2), math.sin(dev / 2))
    d_out = (math.cos(-dev / 2), math.sin(-dev / 2))
    # the whole bench turned by dev/2 so the beam leaves horizontally at height 0.65
    phi = dev / 2
    c, s_ = math.cos(phi), math.sin(phi)
    rot = lambda v: (c * v[0] - s_ * v[1], s_ * v[0] + c * v[1])
    q2 = rot(p2)
    shift = (-q2[0], 0.65 - q2[1])
    world = lambda v: (rot(v)[0] + shift[0], rot(v)[1] + shift[1], 0.0)
    along = lambda p, d, t: (p[0] + t * d[0], p[1] + t * d[1])
    quat = lambda a: (0.0, 0.0, math.sin(a / 2), math.cos(a / 2))  # about z

    glass = g.material("flint prism (n_d 1.75, V 12)", (1, 1, 1), 0, 0,
                       glass_ext(n_d, {"thicknessFactor": h}, 20 / 12.0))
    g.node(g.mesh(prism_shape(side, length), glass), t=world((0, 0)), r=quat(phi))
    lamp = g.material("lamp strip", (1, 1, 1), 0, 1, emissive=(1, 1, 1, 4000.0))
    g.node(g.mesh(shapes.box(0.0125, 0.0125, length / 2), lamp), t=world(along(p1, d_in, -0.45)), r=quat(phi + dev / 2))
    black = g.material("black baffle", (0.0, 0.0, 0.0), 0, 1, {"KHR_materials_specular": {"specularFactor": 0.0}})
    perp = (-d_in[1], d_in[0])
    wall_c = along(p1, d_in, -0.12)
    gap, half = 0.0125, 0.35
    for sgn in (1, -1):
        cpos = along(wall_c, perp, sgn * (gap + half))
        g.node(g.mesh(shapes.box(0.004, half, length / 2 + 0.1), black), t=world(cpos), r=quat(phi + dev / 2))
    screen = g.material("screen", (0.9, 0.9, 0.9), 0, 1)
    g.node(g.mesh(shapes.box(0.005, 0.3, length / 2 + 0.1), screen), t=world(along(p2, d_out, 0.6)), r=quat(phi - dev / 2))
    scr = world(along(p2, d_out, 0.6))
    # A dark room (a dim environment), deep paths through the prism, the
    # bright spectrum a stop down.
    g.write("prism-spectrum", (scr[0] - 0.95, 1.0, 0.95), (scr[0] - 0.3, 0.58, 0.0), yfov=0.6,
            render={"env_strength": 0.03, "max_depth": 12, "exposure": -1})


def liquid_glass():
    def scene(name, r_liquid, y_liquid, colour=(0.9, 0.15, 0.1), bin_name=None):
        g = Gltf()
        floor(g)
        glass = g.material("glass", (1, 1, 1), 0, 0, glass_ext(1.5, {"thicknessFactor": 0.01}))
        # an open cup, 2 mm above the floor: a bottom coincident with the
        # floor's top face is an ill-posed tie that renderers break
        # differently (the Cycles peer)
        g.node(g.mesh(open_cup(0.25, 0.23, 0.002, 0.03, 0.6, 64), glass))
        liquid = g.material("red liquid" if colour[1] != colour[0] else "grey liquid", (1, 1, 1), 0, 0,
                            glass_ext(1.333, {"thicknessFactor": 0.4, "attenuationDistance": 0.15,
                                              "attenuationColor": list(colour)}), {"prism:ior": "water"})
        g.node(g.mesh(cylinder(r_liquid, y_liquid, 0.42, 64), liquid))
        # glass in, liquid in, out, glass out and back: 16 bounces (at 5
        # the liquid renders black)
        g.write(name, (0.0, 0.8, 1.6), (0, 0.3, 0), bin_name=bin_name, render={"max_depth": 16})
    # 1 mm wider and lower than the cavity: it overlaps the wall (media rule)
    scene("liquid-glass", 0.231, 0.029)
    # 0.5 mm inside the cavity: glass -> air -> liquid, two separate
    # interfaces whatever the media rule (the Cycles peer: Cycles has none)
    scene("liquid-glass-gap", 0.2295, 0.0305)
    # Both with a grey liquid (0.5: the cube's uplift is flat, so the
    # spectral Beer-Lambert law and an RGB one agree at every path length)
    scene("liquid-glass-grey", 0.231, 0.029, (0.5, 0.5, 0.5), "liquid-glass")
    scene("liquid-glass-gap-grey", 0.2295, 0.0305, (0.5, 0.5, 0.5), "liquid-glass-gap")
    # The same liquid without its glass, 2 cm above the floor (for the
    # Cycles peer: no nested media, no surface coincident with the floor)
    g = Gltf()
    floor(g)
    liquid = g.material("red liquid", (1, 1, 1), 0, 0,
                        glass_ext(1.333, {"thicknessFactor": 0.4, "attenuationDistance": 0.15,
                                          "attenuationColor": [0.9, 0.15, 0.1]}), {"prism:ior": "water"})
    g.node(g.mesh(cylinder(0.231, 0.02, 0.44, 64), liquid))
    g.write("liquid-column", (0.0, 0.8, 1.6), (0, 0.3, 0), render={"max_depth": 16})


def soap_bubble():
    """Thin-walled bubbles (transmission, ior 1.0) with a soap film (n 1.33)
    120-900 nm thick: thin at the top, thick at the bottom (a draining film)
    with swirls, from a thickness texture (G). A black backdrop and floor
    under the white environment: the bubbles show the environment's
    reflection through the film's interference colours."""
    g = Gltf()
    floor(g, (0.02, 0.02, 0.02))
    g.node(g.mesh(shapes.box(3.0, 2.0, 0.01), g.material("black backdrop", (0.01, 0.01, 0.01), 0, 1)), t=(0, 1.0, -1.2))
    w, h = 128, 64

    def film(x, y):
        u, v = x / w, y / (h - 1)
        t = v ** 0.7 + 0.06 * math.sin(2 * math.pi * (3 * u + 2 * v)) + 0.04 * math.sin(2 * math.pi * (7 * u - 3 * v))
        gch = max(0, min(255, int(round(255 * t))))
        return (0, gch, 0)

    write_png("soap-film.png", w, h, film)
    tex = g.texture("soap-film.png")
    bubble = g.material("soap film", (1, 1, 1), 0, 0,
                        {"KHR_materials_transmission": {"transmissionFactor": 1.0}, "KHR_materials_ior": {"ior": 1.0},
                         "KHR_materials_iridescence": {"iridescenceFactor": 1.0, "iridescenceIor": 1.33,
                                                       "iridescenceThicknessMinimum": 120,
                                                       "iridescenceThicknessMaximum": 900,
                                                       "iridescenceThicknessTexture": {"index": tex}}},
                        double_sided=True)
    s = g.mesh(shapes.sphere(0.3, 64, 32), bubble)
    for x, y, sc in ((-0.45, 0.5, 1.0), (0.35, 0.65, 0.7), (0.05, 0.25, 0.5)):
        g.node(s, t=(x, y, 0), s=(sc, sc, sc))
    # Against the black backdrop auto-exposure would key on the bubbles'
    # faint film: a fixed exposure shows them as the gallery does.
    g.write("soap-bubble", (0, 0.5, 2.0), (0, 0.45, 0), render={"exposure_fixed": True, "exposure": 2})


def car_paint():
    g = Gltf()
    floor(g)
    base = dict(rgb=(0.6, 0.02, 0.03), metallic=0.5, roughness=0.45)
    coated = g.material("clear-coated paint", base["rgb"], base["metallic"], base["roughness"],
                        {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.03}})
    plain = g.material("paint without coat", base["rgb"], base["metallic"], base["roughness"])
    s = shapes.sphere(0.35, 64, 32)
    g.node(g.mesh(s, coated), t=(-0.42, 0.35, 0))
    g.node(g.mesh(s, plain), t=(0.42, 0.35, 0))
    g.write("car-paint", (0, 0.6, 2.2), (0, 0.35, 0))


def velvet():
    g = Gltf()
    floor(g, (0.5, 0.5, 0.5))
    colours = [((0.25, 0.02, 0.05), (0.9, 0.3, 0.4)), ((0.02, 0.05, 0.2), (0.3, 0.5, 1.0)),
               ((0.05, 0.12, 0.03), (0.5, 0.9, 0.3)), ((0.1, 0.1, 0.1), (0.9, 0.9, 0.9))]
    for i, (base, sheen) in enumerate(colours):
        m = g.material("velvet %d" % i, base, 0, 0.9,
                       {"KHR_materials_sheen": {"sheenColorFactor": list(sheen), "sheenRoughnessFactor": 0.5}})
        g.node(g.mesh(shapes.sphere(0.22, 48, 24), m), t=(-0.75 + 0.5 * i, 0.22, 0))
    g.write("velvet", (0, 0.7, 2.0), (0, 0.2, 0))


def metals():
    g = Gltf()
    floor(g)
    for i, (name, rgb) in enumerate((("Au", (1.0, 0.77, 0.34)), ("Cu", (0.96, 0.64, 0.54)), ("Ag", (0.97, 0.96, 0.91)),
                                     ("Al", (0.91, 0.92, 0.92)))):
        s = shapes.sphere(0.2, 48, 24)
        measured = g.material("%s measured" % name, rgb, 1.0, 0.25, extras={"prism:conductor": name})
        factor = g.material("%s factors" % name, rgb, 1.0, 0.25)
        g.node(g.mesh(s, measured), t=(-0.75 + 0.5 * i, 0.2, -0.25))
        g.node(g.mesh(s, factor), t=(-0.75 + 0.5 * i, 0.2, 0.3))
    g.write("metals", (0, 0.9, 2.0), (0, 0.15, 0))


if __name__ == "__main__":
    for f in (prism_spectrum, liquid_glass, soap_bubble, car_paint, velvet, metals):
        f()
    print("wrote", ", ".join(sorted(n for n in os.listdir(OUT) if n.endswith(".gltf"))), "to", OUT)
