#!/usr/bin/env python3
"""Scenes for the lighting benchmarks and the Blender peer (issue 14),
written to OUT_DIR (default /tmp/prism-light-scenes):

  background.gltf        one small triangle far below the camera: only the
                         environment is visible (orientation checks)
  sphere_480.gltf        a grey floor lit by an emissive sphere of 480 triangles
  sphere_262k.gltf       the same sphere with 262144 triangles
  dark_480.gltf,         the two spheres not emissive (same black base), to
  dark_262k.gltf         render under the uniform environment: the cost of
                         the geometry alone (Embree, shading), no many-light
                         sampling
  many_lights.gltf       the floor under 64 small emissive quads spread over
                         20 x 20 m, brightness varying 100x (selection noise)

The floor is 20 x 20 at y = 0, the sphere has radius 0.5 at (0, 1, 0) and
emissive strength 4. Pure Python; run: python3 bench/make_light_scenes.py [OUT_DIR]
"""
import json
import math
import os
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes"))
import gltf_shapes as shapes  # noqa: E402


class Writer:
    def __init__(self):
        self.bin = bytearray()
        self.views, self.accessors, self.meshes, self.materials, self.nodes = [], [], [], [], []

    def _view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data), "target": target})
        self.bin += data
        return len(self.views) - 1

    def mesh(self, pos, nrm, idx, material):
        n = len(pos) // 3
        lo = [min(pos[i::3]) for i in range(3)]
        hi = [max(pos[i::3]) for i in range(3)]
        a = len(self.accessors)
        self.accessors.append({"bufferView": self._view(struct.pack("<%df" % len(pos), *pos), 34962),
                               "componentType": 5126, "count": n, "type": "VEC3", "min": lo, "max": hi})
        self.accessors.append({"bufferView": self._view(struct.pack("<%df" % len(nrm), *nrm), 34962),
                               "componentType": 5126, "count": n, "type": "VEC3"})
        self.accessors.append({"bufferView": self._view(struct.pack("<%dI" % len(idx), *idx), 34963),
                               "componentType": 5125, "count": len(idx), "type": "SCALAR"})
        self.meshes.append({"primitives": [{"attributes": {"POSITION": a, "NORMAL": a + 1}, "indices": a + 2,
                                            "material": material}]})
        self.nodes.append({"mesh": len(self.meshes) - 1})

    def material(self, m):
        self.materials.append(m)
        return len(self.materials) - 1

    def save(self, path):
        binname = os.path.basename(path).replace(".gltf", ".bin")
        doc = {"asset": {"version": "2.0", "generator": "prism make_light_scenes.py"},
               "extensionsUsed": ["KHR_materials_emissive_strength"],
               "scene": 0, "scenes": [{"nodes": list(range(len(self.nodes)))}], "nodes": self.nodes,
               "meshes": self.meshes, "materials": self.materials, "accessors": self.accessors,
               "bufferViews": self.views, "buffers": [{"uri": binname, "byteLength": len(self.bin)}]}
        with open(os.path.join(os.path.dirname(path), binname), "wb") as f:
            f.write(self.bin)
        with open(path, "w") as f:
            json.dump(doc, f)


def grey(v):
    return {"pbrMetallicRoughness": {"baseColorFactor": [v, v, v, 1], "metallicFactor": 0, "roughnessFactor": 1}}


def emitter(strength, rgb=(1, 1, 1)):
    m = grey(0.0)
    m["emissiveFactor"] = list(rgb)
    m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": strength}}
    return m


def floor(w, mat):
    pos = [-10, 0, -10, -10, 0, 10, 10, 0, 10, 10, 0, -10]
    w.mesh(pos, [0, 1, 0] * 4, [0, 1, 2, 0, 2, 3], mat)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/prism-light-scenes"
    os.makedirs(out, exist_ok=True)
    w = Writer()
    w.mesh([0, -100, 0, 1, -100, 0, 0, -100, 1], [0, 1, 0] * 3, [0, 1, 2], w.material(grey(0.5)))
    w.save(os.path.join(out, "background.gltf"))
    for name, slices, stacks in (("sphere_480", 24, 10), ("sphere_262k", 512, 256)):
        w = Writer()
        floor(w, w.material(grey(0.5)))
        pos, nrm, _, idx = shapes.sphere(0.5, slices, stacks)
        pos = [c + (1.0 if i % 3 == 1 else 0.0) for i, c in enumerate(pos)]
        w.mesh(pos, nrm, idx, w.material(emitter(4.0)))
        w.save(os.path.join(out, name + ".gltf"))
        w.materials[1] = grey(0.0)
        w.save(os.path.join(out, name.replace("sphere", "dark") + ".gltf"))
    w = Writer()
    floor(w, w.material(grey(0.5)))
    for k in range(64):
        x, z = -8.75 + 2.5 * (k % 8), -8.75 + 2.5 * (k // 8)
        s = 0.1
        pos = [x - s, 0.3, z - s, x - s, 0.3, z + s, x + s, 0.3, z + s, x + s, 0.3, z - s]
        # facing down (-Y): counter-clockwise seen from below
        strength = 100.0 ** (((k * 37) % 64) / 63.0)
        w.mesh(pos, [0, -1, 0] * 4, [0, 3, 2, 0, 2, 1], w.material(emitter(strength)))
    w.save(os.path.join(out, "many_lights.gltf"))
    print("wrote", out)


if __name__ == "__main__":
    main()
