# The Blender side of issue 33's lamp check: a grey floor and a box under
# a 500 W spot lamp (cone 60°, blend 0.2) and a camera, exported by
# Blender's glTF exporter in its default "Standard" lighting mode, then
# rendered in Cycles under a uniform white world of strength 1 (prism's
# --env-strength 1), 160×90, 128 spp:
#   blender -b --factory-startup -noaudio -P bench/blender/blender_spot.py -- OUT.gltf CYCLES.exr
# then: prism render OUT.gltf -o P.exr --env-strength 1 --res 160x90 --spp 128 [--lighting-mode M]
# and prism diff P.exr CYCLES.exr. prism's default (--lighting-mode auto)
# must read this file as Standard (the exporter is named in asset.generator).
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_common as bc  # noqa: E402

bc.fix_numpy("blender_spot.py")
out_gltf, out_exr = sys.argv[sys.argv.index("--") + 1:][:2]
bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
grey = bpy.data.materials.new("grey")
grey.use_nodes = True
p = grey.node_tree.nodes["Principled BSDF"]
p.inputs["Base Color"].default_value = (0.5, 0.5, 0.5, 1)
p.inputs["Roughness"].default_value = 1
bpy.ops.mesh.primitive_plane_add(size=8, location=(0, 0, 0))
bpy.context.object.data.materials.append(grey)
bpy.ops.mesh.primitive_cube_add(size=1, location=(0.6, 0.2, 0.5))
bpy.context.object.data.materials.append(grey)
ld = bpy.data.lights.new("spot", "SPOT")
ld.energy = 500
ld.shadow_soft_size = 0
ld.spot_size = 1.047  # 60° full cone
ld.spot_blend = 0.2
lo = bpy.data.objects.new("spot", ld)
lo.location = (-0.5, -0.5, 3.0)
lo.rotation_euler = (0.2, -0.15, 0.0)
scene = bpy.context.scene
scene.collection.objects.link(lo)
cam_data = bpy.data.cameras.new("cam")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = 0.8
cam = bpy.data.objects.new("cam", cam_data)
cam.location = (0, -6, 4)
from mathutils import Vector  # noqa: E402

cam.rotation_euler = (Vector((0, 0, 0.3)) - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.collection.objects.link(cam)
scene.camera = cam
scene.render.resolution_x, scene.render.resolution_y = 160, 90
options = dict(filepath=out_gltf, export_format="GLTF_SEPARATE", export_lights=True, export_cameras=True)
for name in ("convert_lighting_mode", "export_import_convert_lighting_mode"):  # Blender 3.4 / newer
    try:
        bpy.ops.export_scene.gltf(**options, **{name: "SPEC"})
        break
    except TypeError:
        continue
bc.set_white_world(scene)
bc.set_cycles_like_prism(scene, "160x90", 128, 12, 2, out_exr)
bpy.ops.render.render(write_still=True)
print("spot-peer done")
