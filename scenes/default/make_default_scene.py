#!/usr/bin/env python3
"""Writes the default prism scene (default.gltf + default.bin + textures).

A floor, a box wearing a 6x4 colour-chart texture (the sRGB values of the
ColorChecker patches as published by BabelColor), a sphere with a hue
gradient texture, a rough gold sphere, and an emissive panel above; a
perspective camera. No punctual lights, so `prism render` also lights it with
the uniform environment of the chosen illuminant. Pure Python (zlib PNG).
Run from anywhere: python3 scenes/default/make_default_scene.py
"""
import json, math, os, struct, zlib, colorsys
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import gltf_shapes as shapes  # noqa: E402
from gltf_shapes import box  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

def png(path, w, h, pixel):
    rows = b"".join(b"\x00" + bytes(c for x in range(w) for c in pixel(x, y)) for y in range(h))
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
    open(path, "wb").write(data)

CHART = [  # sRGB 8-bit, row-major as the chart is usually shown
    (115, 82, 68), (194, 150, 130), (98, 122, 157), (87, 108, 67), (133, 128, 177), (103, 189, 170),
    (214, 126, 44), (80, 91, 166), (193, 90, 99), (94, 60, 108), (157, 188, 64), (224, 163, 46),
    (56, 61, 150), (70, 148, 73), (175, 54, 60), (231, 199, 31), (187, 86, 149), (8, 133, 161),
    (243, 243, 242), (200, 200, 200), (160, 160, 160), (122, 122, 121), (85, 85, 85), (52, 52, 52)]

def chart(x, y):
    px, py = x // 32, y // 32
    if x % 32 < 2 or y % 32 < 2 or x % 32 > 29 or y % 32 > 29:
        return (20, 20, 20)
    return CHART[py * 6 + px]

def gradient(x, y):
    r, g, b = colorsys.hsv_to_rgb(x / 256.0, 0.85, 1.0 - 0.6 * y / 128.0)
    return (int(r * 255), int(g * 255), int(b * 255))

png(os.path.join(HERE, "colorchart.png"), 192, 128, chart)
png(os.path.join(HERE, "gradient.png"), 256, 128, gradient)

bin_data = bytearray()
buffer_views, accessors, meshes = [], [], []

def add_view(data, target):
    while len(bin_data) % 4: bin_data.append(0)
    buffer_views.append({"buffer": 0, "byteOffset": len(bin_data), "byteLength": len(data), "target": target})
    bin_data.extend(data)
    return len(buffer_views) - 1

def add_accessor(values, ncomp, ctype, typ, target):
    fmt = {5126: "f", 5125: "I"}[ctype]
    view = add_view(struct.pack("<%d%s" % (len(values), fmt), *values), target)
    acc = {"bufferView": view, "componentType": ctype, "count": len(values) // ncomp, "type": typ}
    if typ == "VEC3" and ctype == 5126:
        acc["min"] = [min(values[i::3]) for i in range(3)]
        acc["max"] = [max(values[i::3]) for i in range(3)]
    accessors.append(acc)
    return len(accessors) - 1

def add_mesh(pos, nrm, uv, idx, material):
    attrs = {"POSITION": add_accessor(pos, 3, 5126, "VEC3", 34962),
             "NORMAL": add_accessor(nrm, 3, 5126, "VEC3", 34962),
             "TEXCOORD_0": add_accessor(uv, 2, 5126, "VEC2", 34962)}
    meshes.append({"primitives": [{"attributes": attrs, "indices": add_accessor(idx, 1, 5125, "SCALAR", 34963),
                                   "material": material}]})
    return len(meshes) - 1

def quad(half, v_scale=1.0):
    pos = [-half, 0, half, half, 0, half, half, 0, -half, -half, 0, -half]
    return pos, [0, 1, 0] * 4, [0, v_scale, v_scale, v_scale, v_scale, 0, 0, 0], [0, 1, 2, 0, 2, 3]

def sphere(r):
    return shapes.sphere(r, 64, 32)

materials = [
    {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.6, 0.6, 1], "metallicFactor": 0, "roughnessFactor": 0.8}},
    {"name": "colour chart", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0, "roughnessFactor": 0.9}},
    {"name": "hue gradient", "pbrMetallicRoughness": {"baseColorTexture": {"index": 1}, "metallicFactor": 0, "roughnessFactor": 0.35}},
    {"name": "rough gold", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.766, 0.336, 1], "metallicFactor": 1, "roughnessFactor": 0.3}},
    {"name": "panel light", "emissiveFactor": [1, 1, 1], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 6}},
     "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0, "roughnessFactor": 1}},
]
floor = add_mesh(*quad(6), 0)
chart_box = add_mesh(*box(0.9, 0.6, 0.1), 1)
grad = add_mesh(*sphere(0.55), 2)
gold = add_mesh(*sphere(0.45), 3)
panel = add_mesh(*quad(0.8), 4)

nodes = [
    {"name": "floor", "mesh": floor},
    {"name": "colour chart", "mesh": chart_box, "translation": [0, 0.6, -0.6]},
    {"name": "gradient sphere", "mesh": grad, "translation": [-1.3, 0.55, 0.3]},
    {"name": "gold sphere", "mesh": gold, "translation": [1.3, 0.45, 0.3]},
    # the panel faces down: rotate the +y quad by 180° about x
    {"name": "panel light", "mesh": panel, "translation": [0, 3.0, 0.8], "rotation": [1, 0, 0, 0]},
    {"name": "camera", "camera": 0, "translation": [0, 1.6, 4.6], "rotation": [-0.1305262, 0, 0, 0.9914449]},
]
gltf = {
    "asset": {"version": "2.0", "generator": "prism scenes/default/make_default_scene.py"},
    "extensionsUsed": ["KHR_materials_emissive_strength"],
    "scene": 0,
    "scenes": [{"name": "default", "nodes": list(range(len(nodes)))}],
    "nodes": nodes,
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.01, "aspectRatio": 16 / 9}}],
    "meshes": meshes,
    "materials": materials,
    "textures": [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 1}],
    "images": [{"uri": "colorchart.png"}, {"uri": "gradient.png"}],
    "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}, {"magFilter": 9729, "minFilter": 9729}],
    "buffers": [{"uri": "default.bin", "byteLength": len(bin_data)}],
    "bufferViews": buffer_views,
    "accessors": accessors,
}
open(os.path.join(HERE, "default.bin"), "wb").write(bin_data)
with open(os.path.join(HERE, "default.gltf"), "w") as f:
    json.dump(gltf, f, indent=1)
print("wrote", os.path.join(HERE, "default.gltf"))
