# The Cycles peer of KHR_materials_volume_scatter (issue 33): a sphere of
# scattering medium on a grey floor under a white world of strength 1.
# Cycles: a Principled BSDF with Subsurface 1, method "Random Walk (Fixed
# Radius)", radius = the mean free path, Subsurface Color = the
# multi-scatter albedo (Cycles inverts it with the same fit prism uses),
# anisotropy g. prism: the same scene exported by Blender, the sphere's
# material rewritten to KHR_materials_diffuse_transmission (1) +
# KHR_materials_volume (attenuation colour 1/e at the mean free path, so
# σ_t = 1/mfp) + KHR_materials_volume_scatter (the albedo, g). The floor is
# Lambertian on both sides (Cycles: a Diffuse BSDF; glTF: KHR_materials_specular
# factor 0), so that Principled v1's Disney diffuse does not enter the figure:
#   blender -b --factory-startup -noaudio -P bench/blender/blender_volume_scatter.py -- OUT.gltf CYCLES.exr [spp=256] [res=160x120]
# then: prism render OUT.gltf -o P.exr --res 160x120 --spp 256 --max-depth 16 && prism diff P.exr CYCLES.exr
import json
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_common as bc  # noqa: E402

bc.fix_numpy("blender_volume_scatter.py")
args = sys.argv[sys.argv.index("--") + 1:]
out_gltf, out_exr = args[:2]
keys = dict(a.split("=", 1) for a in args[2:])
spp, res = int(keys.get("spp", 256)), keys.get("res", "160x120")
ALBEDO, MFP, G, ROUGH = (0.9, 0.6, 0.35), 0.05, 0.0, 0.4

bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
floor = bpy.data.materials.new("floor")
floor.use_nodes = True
p = floor.node_tree.nodes["Principled BSDF"]
p.inputs["Base Color"].default_value = (0.5, 0.5, 0.5, 1)
p.inputs["Roughness"].default_value = 0.9
bpy.ops.mesh.primitive_plane_add(size=6, location=(0, 0, 0))
bpy.context.object.data.materials.append(floor)
wax = bpy.data.materials.new("wax")
wax.use_nodes = True
p = wax.node_tree.nodes["Principled BSDF"]
p.inputs["Base Color"].default_value = ALBEDO + (1,)
p.inputs["Subsurface"].default_value = 1.0
p.inputs["Subsurface Color"].default_value = ALBEDO + (1,)
p.inputs["Subsurface Radius"].default_value = (MFP, MFP, MFP)
p.inputs["Subsurface Anisotropy"].default_value = G
p.inputs["Roughness"].default_value = ROUGH
p.inputs["Specular"].default_value = 0.5
p.subsurface_method = "RANDOM_WALK_FIXED_RADIUS"
bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5, location=(0, 0, 0.5), segments=96, ring_count=48)
bpy.ops.object.shade_smooth()
bpy.context.object.data.materials.append(wax)
scene = bpy.context.scene
cam_data = bpy.data.cameras.new("cam")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = 0.6
cam = bpy.data.objects.new("cam", cam_data)
cam.location = (0, -3.2, 1.4)
from mathutils import Vector  # noqa: E402

cam.rotation_euler = (Vector((0, 0, 0.45)) - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.collection.objects.link(cam)
scene.camera = cam
w, h = (int(v) for v in res.split("x"))
scene.render.resolution_x, scene.render.resolution_y = w, h
bpy.ops.export_scene.gltf(filepath=out_gltf, export_format="GLTF_SEPARATE", export_cameras=True)

# The sphere's material as the glTF extensions describe the same medium.
g = json.load(open(out_gltf))
for m in g["materials"]:
    if m.get("name") == "wax":
        m["pbrMetallicRoughness"] = {"baseColorFactor": list(ALBEDO) + [1.0], "metallicFactor": 0.0, "roughnessFactor": ROUGH}
        m["extensions"] = {
            "KHR_materials_diffuse_transmission": {"diffuseTransmissionFactor": 1.0},
            "KHR_materials_volume": {"thicknessFactor": 1.0, "attenuationDistance": MFP,
                                     "attenuationColor": [math.exp(-1)] * 3},
            "KHR_materials_volume_scatter": {"multiscatterColor": list(ALBEDO), "scatterAnisotropy": G}}
    if m.get("name") == "floor":
        m["extensions"] = {"KHR_materials_specular": {"specularFactor": 0.0}}
used = set(g.get("extensionsUsed", [])) | {"KHR_materials_diffuse_transmission", "KHR_materials_volume",
                                           "KHR_materials_volume_scatter", "KHR_materials_specular"}
g["extensionsUsed"] = sorted(used)
json.dump(g, open(out_gltf, "w"), indent=1)

nodes, links = floor.node_tree.nodes, floor.node_tree.links
lambert = nodes.new("ShaderNodeBsdfDiffuse")
lambert.inputs["Color"].default_value = (0.5, 0.5, 0.5, 1)
lambert.inputs["Roughness"].default_value = 0.0
links.new(lambert.outputs["BSDF"], nodes["Material Output"].inputs["Surface"])
bc.set_white_world(scene)
bc.set_cycles_like_prism(scene, res, spp, 16, 2, out_exr)
bpy.ops.render.render(write_still=True)
print("volume-scatter peer done")
