"""The many-emissive-triangles scene of issue 30, as Blender's glTF exporter
writes it: a UV sphere (radius 0.5, SEGMENTS segments, SEGMENTS/2 rings,
Emission Strength 1) at height 2 over a 10 x 10 grey floor, a camera at
(0, -5, 1.5) turned 80 degrees about X (Blender's coordinates), no world.
Run: blender -b --factory-startup -noaudio -P bench/blender/emissive_sphere.py -- OUT.gltf SEGMENTS
(bench/bench_emissive_sphere.sh writes the 512- and 16-segment scenes)."""
import math
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
out, segments = argv[0], int(argv[1])
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene

emit = bpy.data.materials.new("emitter")
emit.use_nodes = True
bsdf = emit.node_tree.nodes["Principled BSDF"]
bsdf.inputs["Base Color"].default_value = (0.0, 0.0, 0.0, 1.0)
bsdf.inputs["Emission"].default_value = (1.0, 1.0, 1.0, 1.0)
bsdf.inputs["Emission Strength"].default_value = 1.0
grey = bpy.data.materials.new("grey floor")
grey.use_nodes = True
grey.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.5, 0.5, 0.5, 1.0)

bpy.ops.mesh.primitive_uv_sphere_add(segments=segments, ring_count=segments // 2, radius=0.5, location=(0, 0, 2))
bpy.context.object.data.materials.append(emit)
bpy.ops.mesh.primitive_plane_add(size=10, location=(0, 0, 0))
bpy.context.object.data.materials.append(grey)
bpy.ops.object.camera_add(location=(0, -5, 1.5), rotation=(math.radians(80), 0, 0))
scene.camera = bpy.context.object
scene.world = None
bpy.ops.export_scene.gltf(filepath=out, export_format="GLTF_SEPARATE", export_cameras=True, export_lights=False)
print("wrote", out)
