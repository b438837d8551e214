#!/usr/bin/env python3
"""Writes the reference-test scenes (self-contained .gltf, buffers and
textures as data URIs) next to this script. Pure Python, deterministic:
re-running it reproduces the committed files byte for byte.

  plane_point.gltf  grey Lambertian plane (KHR_materials_specular 0) under a
                    point light, orthographic camera straight down: direct
                    light only, so a missing cosine can be injected exactly.
  spheres_env.gltf  diffuse red, glossy blue dielectric and rough gold metal
                    spheres on a grey floor; no punctual light (environment).
  textured.gltf     a colour-checker textured floor and a textured sphere
                    under a spot light and a directional light.
  cornell.gltf      closed box with red / green walls, an emissive ceiling
                    panel (the only light) and a glossy box.

Run: python3 tests/reference/scenes/make_scenes.py
"""
import base64, json, math, os, struct, zlib
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "scenes"))
import gltf_shapes as shapes  # noqa: E402
from gltf_shapes import box  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def png_bytes(w, h, pixel):
    rows = b"".join(b"\x00" + bytes(c for x in range(w) for c in pixel(x, y)) for y in range(h))

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


class Scene:
    def __init__(self):
        self.bin = bytearray()
        self.views, self.accessors, self.meshes, self.nodes = [], [], [], []
        self.materials, self.textures, self.images, self.samplers = [], [], [], []
        self.cameras, self.lights, self.used = [], [], set()
        self.geometry = {}

    def view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data), "target": target})
        self.bin.extend(data)
        return len(self.views) - 1

    def accessor(self, values, ncomp, ctype, typ, target):
        fmt = {5126: "f", 5125: "I"}[ctype]
        acc = {"bufferView": self.view(struct.pack("<%d%s" % (len(values), fmt), *values), target),
               "componentType": ctype, "count": len(values) // ncomp, "type": typ}
        if typ == "VEC3" and ctype == 5126:
            acc["min"] = [min(values[i::3]) for i in range(3)]
            acc["max"] = [max(values[i::3]) for i in range(3)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def mesh(self, geometry, material):
        """A mesh of `geometry` (shared accessors when the same tuple is reused) with `material`."""
        key = id(geometry)
        if key not in self.geometry:
            pos, nrm, uv, idx = geometry
            self.geometry[key] = ({"POSITION": self.accessor(pos, 3, 5126, "VEC3", 34962),
                                   "NORMAL": self.accessor(nrm, 3, 5126, "VEC3", 34962),
                                   "TEXCOORD_0": self.accessor(uv, 2, 5126, "VEC2", 34962)},
                                  self.accessor(idx, 1, 5125, "SCALAR", 34963), geometry)
        attrs, indices, _ = self.geometry[key]
        self.meshes.append({"primitives": [{"attributes": dict(attrs), "material": material, "indices": indices}]})
        return len(self.meshes) - 1

    def material(self, name, rgb, metallic=0.0, roughness=1.0, specular=None, emissive=None, strength=None,
                 texture=None):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1],
                                                    "metallicFactor": metallic, "roughnessFactor": roughness}}
        if texture is not None:
            m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": texture}
        m["doubleSided"] = True
        ext = {}
        if specular is not None:
            ext["KHR_materials_specular"] = {"specularFactor": specular}
        if emissive is not None:
            m["emissiveFactor"] = list(emissive)
        if strength is not None:
            ext["KHR_materials_emissive_strength"] = {"emissiveStrength": strength}
        if ext:
            m["extensions"] = ext
            self.used.update(ext)
        self.materials.append(m)
        return len(self.materials) - 1

    def texture(self, png, nearest=True):
        self.images.append({"uri": "data:image/png;base64," + base64.b64encode(png).decode(), "mimeType": "image/png"})
        f = 9728 if nearest else 9729
        self.samplers.append({"magFilter": f, "minFilter": f, "wrapS": 10497, "wrapT": 10497})
        self.textures.append({"source": len(self.images) - 1, "sampler": len(self.samplers) - 1})
        return len(self.textures) - 1

    def node(self, **kw):
        self.nodes.append(kw)
        return len(self.nodes) - 1

    def light(self, node_kw, light):
        self.lights.append(light)
        self.used.add("KHR_lights_punctual")
        node_kw["extensions"] = {"KHR_lights_punctual": {"light": len(self.lights) - 1}}
        return self.node(**node_kw)

    def write(self, name, generator_note):
        g = {"asset": {"version": "2.0", "generator": "prism tests/reference/scenes/make_scenes.py: " + generator_note},
             "scene": 0, "scenes": [{"nodes": list(range(len(self.nodes)))}], "nodes": self.nodes,
             "meshes": self.meshes, "materials": self.materials, "cameras": self.cameras,
             "buffers": [{"uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode(),
                          "byteLength": len(self.bin)}],
             "bufferViews": self.views, "accessors": self.accessors}
        if self.used:
            g["extensionsUsed"] = sorted(self.used)
        if self.lights:
            g["extensions"] = {"KHR_lights_punctual": {"lights": self.lights}}
        if self.textures:
            g.update(textures=self.textures, images=self.images, samplers=self.samplers)
        with open(os.path.join(HERE, name), "w") as f:
            json.dump(g, f, indent=1, sort_keys=True)
            f.write("\n")
        print("wrote", os.path.join(HERE, name))


def quad(hx, hz, uv_scale=1.0):
    """The rectangle |x| <= hx, |z| <= hz in the plane y = 0, normal +y, CCW from above."""
    pos = [-hx, 0, hz, hx, 0, hz, hx, 0, -hz, -hx, 0, -hz]
    s = uv_scale
    return pos, [0, 1, 0] * 4, [0, s, s, s, s, 0, 0, 0], [0, 1, 2, 0, 2, 3]


def sphere(r):
    return shapes.sphere(r, 40, 20, digits=6)


def look_down_x(angle_deg):
    """Quaternion of a rotation by -angle about +x (a camera tilting down)."""
    a = math.radians(-angle_deg) / 2
    return [round(math.sin(a), 9), 0, 0, round(math.cos(a), 9)]


CHECKER = [(115, 82, 68), (194, 150, 130), (98, 122, 157), (87, 108, 67), (133, 128, 177), (103, 189, 170),
           (214, 126, 44), (80, 91, 166), (193, 90, 99), (94, 60, 108), (157, 188, 64), (224, 163, 46),
           (56, 61, 150), (70, 148, 73), (175, 54, 60), (231, 199, 31), (187, 86, 149), (8, 133, 161),
           (243, 243, 242), (200, 200, 200), (160, 160, 160), (122, 122, 121), (85, 85, 85), (52, 52, 52)]

# --- plane_point: the analytic scene -----------------------------------------
# Plane |x|, |z| <= 1 at y = 0; orthographic camera at y = 2 looking down -y
# with image up = -z, xmag = ymag = 1: pixel (px, py) of a W x W image sees
# x = -1 + 2 (px + 0.5) / W, z = -1 + 2 (py + 0.5) / W. Point light at
# (0.3, 0.6, -0.2), 1 cd: L = albedo / pi * cos / r^2 (prism_reftest's
# no-cosine fault divides by that cosine).
s = Scene()
grey = s.material("grey lambert", (0.8, 0.8, 0.8), specular=0.0)
s.node(name="plane", mesh=s.mesh(quad(1.2, 1.2), grey))
s.cameras.append({"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}})
s.node(name="camera", camera=0, translation=[0, 2, 0], rotation=look_down_x(90))
s.light({"name": "point", "translation": [0.3, 0.6, -0.2]}, {"type": "point", "intensity": 1.0, "color": [1, 1, 1]})
s.write("plane_point.gltf", "Lambertian plane, point light, orthographic camera")

# --- spheres_env ---------------------------------------------------------------
s = Scene()
floor = s.material("floor", (0.5, 0.5, 0.5), roughness=0.9)
red = s.material("diffuse red", (0.7, 0.12, 0.1), roughness=1.0, specular=0.0)
blue = s.material("glossy blue", (0.1, 0.2, 0.75), roughness=0.25)
gold = s.material("rough gold", (1.0, 0.766, 0.336), metallic=1.0, roughness=0.3)
ball = sphere(0.5)
s.node(name="floor", mesh=s.mesh(quad(4, 4), floor))
s.node(name="red", mesh=s.mesh(ball, red), translation=[-1.1, 0.5, 0])
s.node(name="blue", mesh=s.mesh(ball, blue), translation=[0, 0.5, 0.2])
s.node(name="gold", mesh=s.mesh(ball, gold), translation=[1.1, 0.5, 0])
s.cameras.append({"type": "perspective", "perspective": {"yfov": 0.75, "znear": 0.01, "aspectRatio": 1}})
s.node(name="camera", camera=0, translation=[0, 1.9, 4.4], rotation=look_down_x(22))
s.write("spheres_env.gltf", "diffuse, glossy and metal spheres for the environment light")

# --- textured --------------------------------------------------------------
s = Scene()
chart = s.texture(png_bytes(48, 32, lambda x, y: CHECKER[(y // 8) * 6 + x // 8]))
stripes = s.texture(png_bytes(32, 8, lambda x, y: CHECKER[(x // 4 + 6) % 24]), nearest=False)
tfloor = s.material("chart floor", (1, 1, 1), roughness=0.8, texture=chart)
tball = s.material("striped sphere", (1, 1, 1), roughness=0.4, texture=stripes)
s.node(name="floor", mesh=s.mesh(quad(1.5, 1.0), tfloor))
s.node(name="ball", mesh=s.mesh(sphere(0.35), tball), translation=[0.2, 0.35, 0.1])
s.cameras.append({"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01, "aspectRatio": 1}})
s.node(name="camera", camera=0, translation=[0, 2.5, 2.5], rotation=look_down_x(42))
s.light({"name": "spot", "translation": [-0.8, 2.0, 0.8], "rotation": look_down_x(70)},
        {"type": "spot", "intensity": 10.0, "color": [1, 1, 1], "spot": {"innerConeAngle": 0.5, "outerConeAngle": 0.75}})
s.write("textured.gltf", "textured floor and sphere under a spot light")

# --- cornell -----------------------------------------------------------------
s = Scene()
white = s.material("white", (0.75, 0.75, 0.75), specular=0.0)
rwall = s.material("red wall", (0.63, 0.06, 0.05), specular=0.0)
gwall = s.material("green wall", (0.12, 0.45, 0.09), specular=0.0)
glossy = s.material("glossy box", (0.7, 0.6, 0.3), roughness=0.3)
lamp = s.material("ceiling panel", (0, 0, 0), emissive=(1, 1, 1), strength=2.0)
wall = s.mesh(quad(1, 1), white)
s.node(name="floor", mesh=wall)
s.node(name="ceiling", mesh=wall, translation=[0, 2, 0], rotation=[1, 0, 0, 0])
s.node(name="back", mesh=wall, translation=[0, 1, -1], rotation=[0.7071068, 0, 0, 0.7071068])
s.node(name="left", mesh=s.mesh(quad(1, 1), rwall), translation=[-1, 1, 0], rotation=[0, 0, -0.7071068, 0.7071068])
s.node(name="right", mesh=s.mesh(quad(1, 1), gwall), translation=[1, 1, 0], rotation=[0, 0, 0.7071068, 0.7071068])
s.node(name="panel", mesh=s.mesh(quad(0.75, 0.75), lamp), translation=[0, 1.999, 0], rotation=[1, 0, 0, 0])
s.node(name="box", mesh=s.mesh(box(0.3, 0.45, 0.3), glossy), translation=[0.3, 0.45, -0.2],
       rotation=[0, 0.2588190, 0, 0.9659258])
s.cameras.append({"type": "perspective", "perspective": {"yfov": 0.75, "znear": 0.01, "aspectRatio": 1}})
s.node(name="camera", camera=0, translation=[0, 1, 3.7])
s.write("cornell.gltf", "closed box lit only by an emissive panel")
