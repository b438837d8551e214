# The Blender side of the light-unit check (issue 14): builds a grey plane
# (6 × 6 m), a 300 W point lamp and a sun of 2 W/m², exports it with
# Blender's glTF exporter in its "Standard" lighting mode (cd, lux × 683),
# and renders it in Cycles with MAP as the world (160×90, 128 spp):
#   blender -b --factory-startup -noaudio -P bench/blender/blender_lamps.py -- \
#       OUT.gltf CYCLES.exr MAP.exr [envonly]
# then: prism render OUT.gltf -o P.exr --look-from 0,4,5 --look-at 0,0,0 --yfov 0.9 \
#       --res 160x90 --spp 128 --env-map MAP.exr --lighting-mode standard
# and bench_compare_exr P.exr CYCLES.exr. "envonly" sets both lamps to 0
# after the export (the world's share of the image).
import bpy, sys, math
try:
    import numpy
    numpy.bool = bool
except ImportError:
    pass
args = sys.argv[sys.argv.index("--") + 1:]
out_gltf, out_exr, envmap = args[:3]
bpy.ops.object.select_all(action="SELECT"); bpy.ops.object.delete()
bpy.ops.mesh.primitive_plane_add(size=6, location=(0, 0, 0))
mat = bpy.data.materials.new("grey"); mat.use_nodes = True
p = mat.node_tree.nodes["Principled BSDF"]; p.inputs["Base Color"].default_value = (0.5, 0.5, 0.5, 1); p.inputs["Roughness"].default_value = 1; p.inputs["Specular"].default_value = 0.5
bpy.context.object.data.materials.append(mat)
ld = bpy.data.lights.new("lamp", "POINT"); ld.energy = 300; ld.shadow_soft_size = 0
lo = bpy.data.objects.new("lamp", ld); lo.location = (0.8, 0.3, 1.5); bpy.context.scene.collection.objects.link(lo)
sd = bpy.data.lights.new("sun", "SUN"); sd.energy = 2; sd.angle = 0
so = bpy.data.objects.new("sun", sd); so.rotation_euler = (0.6, 0.3, 0.0); bpy.context.scene.collection.objects.link(so)
bpy.ops.export_scene.gltf(filepath=out_gltf, export_format="GLTF_SEPARATE", export_lights=True, convert_lighting_mode="SPEC")
if "envonly" in args[3:]:
    ld.energy = 0; sd.energy = 0
cam_data = bpy.data.cameras.new("c"); cam_data.sensor_fit = "VERTICAL"; cam_data.angle_y = 0.9
cam = bpy.data.objects.new("c", cam_data); cam.location = (0, -5, 4); scene = bpy.context.scene
from mathutils import Vector
cam.rotation_euler = (Vector((0, 0, 0)) - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.collection.objects.link(cam); scene.camera = cam
w = bpy.data.worlds.new("w"); w.use_nodes = True; env = w.node_tree.nodes.new("ShaderNodeTexEnvironment"); env.image = bpy.data.images.load(envmap)
w.node_tree.links.new(env.outputs["Color"], w.node_tree.nodes["Background"].inputs["Color"]); scene.world = w
r = scene.render; r.engine = "CYCLES"; r.resolution_x, r.resolution_y, r.resolution_percentage = 160, 90, 100
r.image_settings.file_format = "OPEN_EXR"; r.image_settings.color_depth = "32"; r.filepath = out_exr; r.threads_mode = "FIXED"; r.threads = 2
cy = scene.cycles; cy.samples = 128; cy.use_adaptive_sampling = False; cy.use_denoising = False; cy.pixel_filter_type = "BOX"; cy.filter_width = 1
cy.sample_clamp_direct = 0; cy.sample_clamp_indirect = 0; cy.light_sampling_threshold = 0; cy.max_bounces = cy.diffuse_bounces = cy.glossy_bounces = 5
scene.view_settings.view_transform = "Standard"
bpy.ops.render.render(write_still=True)
print("lamp-peer done")
