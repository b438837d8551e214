# The Blender Cycles peer of `prism render --env-map` (issue 14): a glTF
# (or no model) under an equirectangular map as the world's Environment
# Texture, written as a linear OpenEXR for bench/compare_exr.cpp (bench_compare_exr).
#
#   blender -b --factory-startup -noaudio -P bench/blender/blender_envmap.py -- \
#       MODEL.gltf|none MAP.exr OUT.exr [key=value ...]
#
# keys (glTF coordinates, as prism's options): res=640x360 spp=64 depth=5
# from=0,0,3.2 at=0,0,0 yfov=0.4 rotate=0 (degrees: a Mapping node's Z
# rotation, prism's --env-rotate) strength=1 threads=2 lights=1 (keep the
# glTF's lamps) clamp=0.
# Cycles is set to prism's estimator: box pixel filter of 1 px, no
# denoising, no adaptive sampling, no sample clamping, no light threshold,
# no glossy filter, `depth` bounces of every kind, Standard view transform
# (the EXR is scene-linear anyway).
import math
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_common import add_look_at_camera, fix_numpy, set_cycles_like_prism  # noqa: E402

fix_numpy("blender_envmap.py")

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(argv) < 3:
    sys.exit("usage: blender -b -P blender_envmap.py -- MODEL.gltf|none MAP OUT.exr [key=value ...]")
model, envmap, out = argv[:3]
opt = {"res": "640x360", "spp": "64", "depth": "5", "from": "0,0,3.2", "at": "0,0,0", "yfov": "0.4",
       "rotate": "0", "strength": "1", "threads": "2", "lights": "1"}
for kv in argv[3:]:
    k, v = kv.split("=", 1)
    opt[k] = v



bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
if model != "none":
    bpy.ops.import_scene.gltf(filepath=model)
    if opt["lights"] == "0":
        for o in list(bpy.data.objects):
            if o.type == "LIGHT":
                bpy.data.objects.remove(o)
scene = bpy.context.scene
add_look_at_camera(scene, opt["from"], opt["at"], opt["yfov"])

world = bpy.data.worlds.new("envmap")
world.use_nodes = True
nodes, links = world.node_tree.nodes, world.node_tree.links
bg = nodes["Background"]
bg.inputs["Strength"].default_value = float(opt["strength"])
env = nodes.new("ShaderNodeTexEnvironment")
env.image = bpy.data.images.load(envmap)
env.interpolation = "Linear"
links.new(env.outputs["Color"], bg.inputs["Color"])
coord = nodes.new("ShaderNodeTexCoord")
mapping = nodes.new("ShaderNodeMapping")
mapping.vector_type = "POINT"
mapping.inputs["Rotation"].default_value = (0.0, 0.0, math.radians(float(opt["rotate"])))
links.new(coord.outputs["Generated"], mapping.inputs["Vector"])
links.new(mapping.outputs["Vector"], env.inputs["Vector"])
scene.world = world

cy = set_cycles_like_prism(scene, opt["res"], opt["spp"], opt["depth"], opt["threads"], out)
t0 = time.perf_counter()
bpy.ops.render.render(write_still=True)
print("blender-cycles: render %.2f s -> %s" % (time.perf_counter() - t0, out))
