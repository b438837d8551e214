# The Blender Cycles peer of `prism render` for the throughput comparison
# (issue 6, "Peer" target): DamagedHelmet, camera at glTF (0, 0, 3.2) looking
# down -Z, yfov 0.4, 640x360, 16 spp, 5 bounces, uniform white world of
# strength 1, 2 CPU threads, no denoising, no adaptive sampling.
#
#   blender -b --factory-startup -noaudio -P bench/blender/blender_helmet.py -- \
#       tests/data/models/DamagedHelmet/DamagedHelmet.gltf /tmp/helmet-cycles.png [threads]
#
# Prints "blender-cycles: import S s, render S s" where "render" is the
# bpy.ops.render.render call (scene sync, BVH build and path tracing), the
# render step the issue compares against the whole prism process.
import math
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_common import fix_numpy, set_white_world  # noqa: E402

fix_numpy("blender_helmet.py")

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
model = argv[0] if len(argv) > 0 else "tests/data/models/DamagedHelmet/DamagedHelmet.gltf"
out = argv[1] if len(argv) > 1 else "/tmp/helmet-cycles.png"
threads = int(argv[2]) if len(argv) > 2 else 2

# An empty scene: drop the factory cube, light and camera.
bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()

t0 = time.perf_counter()
bpy.ops.import_scene.gltf(filepath=model)
t_import = time.perf_counter() - t0

scene = bpy.context.scene
# glTF is +Y up, Blender +Z up: the importer maps glTF (x, y, z) to
# Blender (x, -z, y), so glTF (0, 0, 3.2) looking down -Z is Blender
# (0, -3.2, 0) looking along +Y.
cam_data = bpy.data.cameras.new("bench")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = 0.4
cam_data.clip_start = 0.001
cam = bpy.data.objects.new("bench", cam_data)
cam.location = (0.0, -3.2, 0.0)
cam.rotation_euler = (math.pi / 2, 0.0, 0.0)
scene.collection.objects.link(cam)
scene.camera = cam

set_white_world(scene)

scene.render.engine = "CYCLES"
scene.render.resolution_x = 640
scene.render.resolution_y = 360
scene.render.resolution_percentage = 100
scene.render.threads_mode = "FIXED"
scene.render.threads = threads
scene.render.use_persistent_data = False
scene.render.filepath = out
scene.render.image_settings.file_format = "PNG"
cy = scene.cycles
cy.device = "CPU"
cy.samples = 16
cy.use_adaptive_sampling = False
cy.use_denoising = False
cy.max_bounces = 5
cy.diffuse_bounces = 5
cy.glossy_bounces = 5
cy.transmission_bounces = 5
cy.transparent_max_bounces = 5
cy.volume_bounces = 0
cy.caustics_reflective = True
cy.caustics_refractive = True
cy.sample_clamp_direct = 0.0
cy.sample_clamp_indirect = 0.0
scene.view_settings.view_transform = "Standard"

t0 = time.perf_counter()
bpy.ops.render.render(write_still=True)
t_render = time.perf_counter() - t0
print(f"blender-cycles: import {t_import:.2f} s, render {t_render:.2f} s, {threads} threads -> {out}", flush=True)
