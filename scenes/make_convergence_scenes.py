#!/usr/bin/env python3
"""Writes the caustic scenes of the convergence benchmark (issue 30,
bench/bench_convergence.sh) into scenes/convergence/:

  glass-sphere-lamp.gltf   a glass sphere (ior 1.5, radius 0.25, centre 0.4
                           above a grey floor) focusing a small spherical
                           emitter (radius 0.03, 4000 nits) onto the floor;
                           light -> glass -> glass -> floor -> camera
  glass-sphere-point.gltf  the same sphere and floor lit by a
                           KHR_lights_punctual point light at the lamp's
                           centre with the lamp's intensity (pi r^2 L =
                           11.3 cd): a camera-side path tracer cannot find
                           its caustic at all (a delta light seen through
                           two delta refractions)
  liquid-glass-lamp.gltf   scenes/materials/liquid-glass.gltf's cup of red
                           liquid under a small spherical lamp (radius 0.03,
                           3000 nits) low on its left: the cup's caustic
                           falls on the floor to its right
  city.exr                 Blender's CC0 studio light "city" (Greg Zaal,
                           HDRI Haven; copied from Debian's blender package,
                           /usr/share/blender/datafiles/studiolights/world/):
                           DamagedHelmet under an HDRI with a sun
  regions.json             per benchmark scene the caustic region, a
                           rectangle [x0, y0, x1, y1] in fractions of the
                           image (x right, y down), where the separate
                           caustic RMSE is taken (how each was found: its
                           "why")

No environment in the three glTF scenes (extras "prism:render"
environment false): all light comes from the lamp. Pure Python; reuses
make_material_scenes.py's writer and shapes.
Run: python3 scenes/make_convergence_scenes.py
"""
import json, os, shutil, sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import gltf_shapes as shapes  # noqa: E402
import make_material_scenes as mm  # noqa: E402

OUT = os.path.join(HERE, "convergence")
HDRI = "/usr/share/blender/datafiles/studiolights/world/city.exr"

LAMP_POS = (-1.2, 1.8, 0.0)
LAMP_R = 0.03
SPHERE_C = (0.0, 0.4, 0.0)
SPHERE_R = 0.25


def add_point_light(name, pos, intensity):
    """Adds a KHR_lights_punctual point light node to a written scene."""
    path = os.path.join(OUT, name + ".gltf")
    with open(path) as f:
        g = json.load(f)
    g.setdefault("extensions", {})["KHR_lights_punctual"] = {
        "lights": [{"type": "point", "color": [1, 1, 1], "intensity": intensity, "name": "point lamp"}]}
    g["nodes"].append({"name": "point lamp", "translation": list(pos), "extensions": {"KHR_lights_punctual": {"light": 0}}})
    g["scenes"][0]["nodes"].append(len(g["nodes"]) - 1)
    g["extensionsUsed"] = sorted(set(g.get("extensionsUsed", [])) | {"KHR_lights_punctual"})
    with open(path, "w") as f:
        json.dump(g, f, indent=1)
        f.write("\n")


def glass_sphere(name, lamp):
    g = mm.Gltf()
    mm.floor(g, (0.6, 0.6, 0.6), half=2.0)
    glass = g.material("glass (ior 1.5)", (1, 1, 1), 0, 0, mm.glass_ext(1.5, {"thicknessFactor": 2 * SPHERE_R}))
    g.node(g.mesh(shapes.sphere(SPHERE_R, 64, 32), glass), t=SPHERE_C)
    if lamp:
        g.node(g.mesh(shapes.sphere(LAMP_R, 16, 8), g.material("lamp", (1, 1, 1), 0, 1, emissive=(1, 1, 1, 4000.0))),
               t=LAMP_POS)
    # Looking from the front and a little to the right at the floor where
    # the caustic falls (the line lamp -> centre meets the floor near x 0.34).
    g.write(name, (0.5, 1.1, 1.7), (0.15, 0.2, 0.0), yfov=0.6,
            render={"environment": False, "max_depth": 12})


def liquid_glass_lamp():
    g = mm.Gltf()
    mm.floor(g)
    glass = g.material("glass", (1, 1, 1), 0, 0, mm.glass_ext(1.5, {"thicknessFactor": 0.01}))
    g.node(g.mesh(mm.open_cup(0.25, 0.23, 0.002, 0.03, 0.6, 64), glass))
    liquid = g.material("red liquid", (1, 1, 1), 0, 0,
                        mm.glass_ext(1.333, {"thicknessFactor": 0.4, "attenuationDistance": 0.15,
                                             "attenuationColor": [0.9, 0.15, 0.1]}), {"prism:ior": "water"})
    g.node(g.mesh(mm.cylinder(0.231, 0.029, 0.42, 64), liquid))
    lamp = g.material("lamp", (1, 1, 1), 0, 1, emissive=(1, 1, 1, 3000.0))
    g.node(g.mesh(shapes.sphere(LAMP_R, 16, 8), lamp), t=(-1.2, 0.9, 0.0))
    g.write("liquid-glass-lamp", (0.0, 0.8, 1.6), (0.15, 0.25, 0), render={"environment": False, "max_depth": 16})


if __name__ == "__main__":
    mm.OUT = OUT  # the material writer's output folder
    glass_sphere("glass-sphere-point", lamp=False)
    add_point_light("glass-sphere-point", LAMP_POS, 4000.0 * 3.141592653589793 * LAMP_R ** 2)
    glass_sphere("glass-sphere-lamp", lamp=True)
    liquid_glass_lamp()
    if os.path.exists(HDRI):
        shutil.copyfile(HDRI, os.path.join(OUT, "city.exr"))
    elif not os.path.exists(os.path.join(OUT, "city.exr")):
        sys.exit("make_convergence_scenes.py: %s is missing (Debian's blender package)" % HDRI)
    print("wrote", ", ".join(sorted(os.listdir(OUT))), "to", OUT)
