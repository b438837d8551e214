# The Blender add-on's F12 time against `prism render` (issue 31's target):
# DamagedHelmet imported into Blender, the camera of blender_helmet.py
# (glTF (0, 0, 3.2) looking down -Z, yfov 0.4), a white world of strength 1,
# prism as the render engine at 640x360, 16 spp, 5 bounces; the time of
# bpy.ops.render.render (export, prism, loading the result: F12 to image).
#
#   blender -b --factory-startup -noaudio -P bench/blender/prism_addon_helmet.py -- \
#       tests/data/models/DamagedHelmet/DamagedHelmet.gltf build/bin/prism [ROUNDS]
#
# Prints "prism-addon: F12 S s" per round; bench/blender/prism_addon_helmet.sh
# runs it against the CLI in rotated rounds.
import math
import os
import sys
import time

import addon_utils
import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender"))
from blender_common import fix_numpy  # noqa: E402

fix_numpy("prism_addon_helmet.py")
argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
model, exe = argv[0], argv[1]
rounds = int(argv[2]) if len(argv) > 2 else 1

addon_utils.enable("prism_render", default_set=True)
bpy.context.preferences.addons["prism_render"].preferences.executable = exe
bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
bpy.ops.import_scene.gltf(filepath=model)
scene = bpy.context.scene
cam_data = bpy.data.cameras.new("bench")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = 0.4
cam = bpy.data.objects.new("bench", cam_data)
cam.location = (0.0, -3.2, 0.0)
cam.rotation_euler = (math.pi / 2, 0.0, 0.0)
scene.collection.objects.link(cam)
scene.camera = cam
world = bpy.data.worlds.new("white")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (1, 1, 1, 1)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
scene.world = world
scene.render.engine = "PRISM"
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 640, 360, 100
scene.prism.spp, scene.prism.max_depth = 16, 5
scene.render.filepath = "/tmp/prism-addon-helmet.png"
for _ in range(rounds):
    t0 = time.perf_counter()
    bpy.ops.render.render(write_still=False)
    print("prism-addon: F12 %.3f s" % (time.perf_counter() - t0), flush=True)
