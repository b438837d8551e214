# Run inside Blender (tests/blender/test_addon.py):
#   blender -b --factory-startup -noaudio --python render_scene.py -- OUT.exr [EXECUTABLE]
# Enables the add-on from the repository, builds a small scene (a floor, a
# sphere, a red cube, a point lamp, a grey world, a camera), sets prism as
# the render engine with AOVs and renders F12-style (bpy.ops.render.render)
# to a multilayer EXR. EXECUTABLE (optional) goes into the add-on's
# preferences; the export is kept, its folder printed ("prism: kept DIR").
import os
import sys

import addon_utils
import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender"))
argv = sys.argv[sys.argv.index("--") + 1:]
out = argv[0]
executable = argv[1] if len(argv) > 1 else ""

addon_utils.enable("prism_render", default_set=True, handle_error=None)
prefs = bpy.context.preferences.addons["prism_render"].preferences
prefs.executable = executable
prefs.keep_export = True

bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
scene = bpy.context.scene


def material(name, rgb, roughness=0.5):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1)
    bsdf.inputs["Roughness"].default_value = roughness
    return m


bpy.ops.mesh.primitive_plane_add(size=6, location=(0, 0, 0))
bpy.context.object.data.materials.append(material("floor", (0.6, 0.6, 0.55)))
bpy.ops.mesh.primitive_uv_sphere_add(radius=0.8, location=(-0.9, 0, 0.8), segments=32, ring_count=16)
bpy.ops.object.shade_smooth()
bpy.context.object.data.materials.append(material("blue", (0.1, 0.25, 0.7), 0.3))
bpy.ops.mesh.primitive_cube_add(size=1.0, location=(1.0, 0.3, 0.5), rotation=(0, 0, 0.5))
bpy.context.object.data.materials.append(material("red", (0.7, 0.08, 0.05)))
bpy.ops.object.light_add(type="POINT", location=(1.5, -2.0, 3.5))
bpy.context.object.data.energy = 800
bpy.ops.object.camera_add(location=(0, -6.5, 2.6), rotation=(1.2, 0, 0))
scene.camera = bpy.context.object
world = bpy.data.worlds.new("grey")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.3, 0.3, 0.3, 1)
scene.world = world

scene.render.engine = "PRISM"
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 96, 64, 100
s = scene.prism
s.spp, s.max_depth, s.seed, s.threads, s.illuminant, s.integrator = 16, 4, 7, 2, "FL11", "bdpt"
s.aov_albedo = s.aov_depth = s.aov_normal = True
scene.render.image_settings.file_format = "OPEN_EXR_MULTILAYER"
scene.render.image_settings.color_depth = "32"
scene.render.image_settings.exr_codec = "ZIP"
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
print("render_scene: done", flush=True)
