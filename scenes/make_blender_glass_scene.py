# Builds the issue-13 "Blender's own exporter" scene in Blender and exports it
# with Blender's glTF exporter (Debian's blender 3.4, io_scene_gltf2):
#
#   blender -b --factory-startup -noaudio -P scenes/make_blender_glass_scene.py -- \
#       [scenes/materials/blender-glass]
#
# A clear glass sphere (Principled BSDF, Transmission 1, IOR 1.5, Roughness 0),
# a rough glass sphere (Roughness 0.3), a water-IOR sphere (IOR 1.333) and a
# red paint sphere with a clear coat (Clearcoat 1, Clearcoat Roughness 0.03)
# over a floor wearing a 64x64 checker image texture. The exporter writes
# KHR_materials_transmission, KHR_materials_ior and KHR_materials_clearcoat
# (and no camera or lamp: bench/blender/blender_materials.sh gives both
# renderers the same look-at camera and a uniform white world).
#
# Two files: blender-glass.gltf is what the exporter writes for these
# materials as they are (transmission without KHR_materials_volume, which
# the glTF spec renders thin-walled: no refraction); blender-glass-volume.gltf
# adds the exporter's "glTF Material Output" group with Thickness = 1 (the
# sphere's diameter) to the three transmissive materials, so the exporter also
# writes KHR_materials_volume and the spheres are solid glass, as Cycles
# renders them.
import os
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
out_dir = os.path.abspath(argv[0] if argv else "scenes/materials/blender-glass")
os.makedirs(out_dir, exist_ok=True)

bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
for block in (bpy.data.meshes, bpy.data.materials, bpy.data.images):
    for item in list(block):
        block.remove(item)


def principled(name, color, roughness=0.5, metallic=0.0, transmission=0.0, ior=1.5, clearcoat=0.0,
               clearcoat_roughness=0.03):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    p = mat.node_tree.nodes["Principled BSDF"]
    p.inputs["Base Color"].default_value = (*color, 1.0)
    p.inputs["Roughness"].default_value = roughness
    p.inputs["Metallic"].default_value = metallic
    p.inputs["Transmission"].default_value = transmission
    p.inputs["IOR"].default_value = ior
    p.inputs["Clearcoat"].default_value = clearcoat
    p.inputs["Clearcoat Roughness"].default_value = clearcoat_roughness
    return mat, p


def sphere(name, mat, location, radius=0.5):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=48, ring_count=24, radius=radius, location=location)
    ob = bpy.context.active_object
    ob.name = name
    bpy.ops.object.shade_smooth()
    ob.data.materials.append(mat)
    return ob


# Floor: a 6 m square with a checker image (the exporter writes it as a PNG).
n = 64
img = bpy.data.images.new("checker", n, n, alpha=False)
px = []
for y in range(n):
    for x in range(n):
        c = (0.8, 0.8, 0.8) if ((x // 8) + (y // 8)) % 2 == 0 else (0.1, 0.25, 0.5)
        px += [*c, 1.0]
img.pixels = px
img.filepath_raw = os.path.join(out_dir, "checker.png")
img.file_format = "PNG"
img.save()

floor_mat, fp = principled("floor", (0.8, 0.8, 0.8), roughness=0.9)
tex = floor_mat.node_tree.nodes.new("ShaderNodeTexImage")
tex.image = img
tex.interpolation = "Closest"
floor_mat.node_tree.links.new(tex.outputs["Color"], fp.inputs["Base Color"])
bpy.ops.mesh.primitive_plane_add(size=6.0, location=(0, 0, 0))
floor = bpy.context.active_object
floor.name = "floor"
floor.data.materials.append(floor_mat)

clear, _ = principled("clear glass", (1, 1, 1), roughness=0.0, transmission=1.0, ior=1.5)
rough, _ = principled("rough glass", (1, 1, 1), roughness=0.3, transmission=1.0, ior=1.5)
water, _ = principled("water", (1, 1, 1), roughness=0.0, transmission=1.0, ior=1.333)
paint, _ = principled("clear-coated red paint", (0.6, 0.02, 0.03), roughness=0.45, clearcoat=1.0,
                      clearcoat_roughness=0.03)
sphere("clear glass", clear, (-1.65, 0, 0.5))
sphere("rough glass", rough, (-0.55, 0, 0.5))
sphere("water", water, (0.55, 0, 0.5))
sphere("paint", paint, (1.65, 0, 0.5))



def export(name):
    path = os.path.join(out_dir, name)
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLTF_SEPARATE", export_cameras=False,
                              export_lights=False, export_apply=True)
    print("make_blender_glass_scene: wrote", path)


export("blender-glass.gltf")

# The exporter reads thicknessFactor from a node group named "glTF Material
# Output" with a "Thickness" input (io_scene_gltf2's create_settings_group).
group = bpy.data.node_groups.new("glTF Material Output", "ShaderNodeTree")
group.inputs.new("NodeSocketFloat", "Occlusion")
group.inputs.new("NodeSocketFloat", "Thickness")
group.nodes.new("NodeGroupOutput")
group.nodes.new("NodeGroupInput")
for mat in (clear, rough, water):
    node = mat.node_tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    node.inputs["Thickness"].default_value = 1.0
export("blender-glass-volume.gltf")
