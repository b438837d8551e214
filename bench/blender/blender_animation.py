# The Cycles peer of animated glTF (issue 33). Builds a scene in Blender,
# exports it with Blender's glTF exporter (animations, skins, shape keys,
# cameras, lights), imports that glTF into an empty Blender and renders the
# asked frames in Cycles under a white world of strength 1, so that Cycles
# and prism see the same file:
#   blender -b --factory-startup -noaudio -P bench/blender/blender_animation.py -- \
#       character|shot OUT_DIR RES SPP FRAME [FRAME ...] [blend=B] [peer=import|source]
# character: a tube skinned to a two-bone armature that bends (bone 2 by 80°
#   about x, bone 1 by 30° about z) while a shape key bulges its middle, on a
#   ground plane, frames 1-24 at 24 fps; lit by the world alone (rings=25
#   segments=32 by default: the tube's vertices, rings x segments).
# shot: boxes on a ground plane, an animated camera (a dolly and pan over
#   frames 1-30) and an animated spot light (moving and turning), exported in
#   the exporter's default lighting mode (Standard). blend=B: the spot's
#   blend (default 0, a hard edge: Cycles' smoothstep blend and glTF's
#   squared linear falloff between the cone angles differ at the pool's rim,
#   which is not what this peer measures).
# The imported Principled BSDFs are rewritten to the spec's opaque dielectric
# (blender_spec_materials.py, prism's diffuse weight), as the materials peer does.
# Writes OUT_DIR/SCENE.gltf and OUT_DIR/cycles-FRAME.exr, and prints one line
# per frame: "frame F t SECONDS" (the glTF time prism renders it at).
import math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402

import blender_common  # noqa: E402
from blender_spec_materials import microfacet_rewrite  # noqa: E402

blender_common.fix_numpy("blender_animation.py")
args = sys.argv[sys.argv.index("--") + 1:]
kind, out_dir, res, spp = args[:4]
frames = [int(f) for f in args[4:] if "=" not in f]
keys = dict(a.split("=", 1) for a in args[4:] if "=" in a)
spot_blend = float(keys.get("blend", "0"))
os.makedirs(out_dir, exist_ok=True)
gltf = os.path.join(out_dir, kind + ".gltf")
W, H = (int(v) for v in res.split("x"))


def material(name, rgb, roughness=0.6):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    p = m.node_tree.nodes["Principled BSDF"]
    p.inputs["Base Color"].default_value = tuple(rgb) + (1.0,)
    p.inputs["Roughness"].default_value = roughness
    return m


def ground(size=10):
    bpy.ops.mesh.primitive_plane_add(size=size, location=(0, 0, 0))
    bpy.context.object.data.materials.append(material("ground", (0.5, 0.5, 0.5), 0.9))


def camera(location, target, yfov=0.7):
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = yfov
    cam = bpy.data.objects.new("camera", data)
    cam.location = location
    cam.rotation_euler = (Vector(target) - Vector(location)).to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.scene.camera = cam
    return cam


def build_character(scene):
    ground()
    rings, segments, radius = int(keys.get("rings", "25")), int(keys.get("segments", "32")), 0.3
    verts, faces = [], []
    for k in range(rings):
        z = 2.0 * k / (rings - 1)
        for s in range(segments):
            a = 2 * math.pi * s / segments
            verts.append((radius * math.cos(a), radius * math.sin(a), z))
    for k in range(rings - 1):
        for s in range(segments):
            a, b = k * segments + s, k * segments + (s + 1) % segments
            faces.append((a, b, b + segments, a + segments))
    mesh = bpy.data.meshes.new("tube")
    mesh.from_pydata(verts, [], faces)
    for p in mesh.polygons:
        p.use_smooth = True
    tube = bpy.data.objects.new("tube", mesh)
    scene.collection.objects.link(tube)
    mesh.materials.append(material("skin", (0.8, 0.35, 0.2), 0.5))
    # Shape key: the middle bulges (radius × 1.5 at z = 1, smoothly to 1 at z = 0.4 and 1.6).
    tube.shape_key_add(name="Basis")
    bulge = tube.shape_key_add(name="Bulge")
    for i, v in enumerate(verts):
        f = max(0.0, 1 - abs(v[2] - 1.0) / 0.6)
        g = 1 + 0.5 * (0.5 - 0.5 * math.cos(math.pi * f))
        bulge.data[i].co = (v[0] * g, v[1] * g, v[2])
    bulge.value = 0.0
    bulge.keyframe_insert("value", frame=1)
    bulge.value = 1.0
    bulge.keyframe_insert("value", frame=24)
    # Armature: bone 1 from z = 0 to 1, bone 2 from 1 to 2.
    arm_data = bpy.data.armatures.new("rig")
    rig = bpy.data.objects.new("rig", arm_data)
    scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    b1 = arm_data.edit_bones.new("bone1")
    b1.head, b1.tail = (0, 0, 0), (0, 0, 1)
    b2 = arm_data.edit_bones.new("bone2")
    b2.head, b2.tail = (0, 0, 1), (0, 0, 2)
    b2.parent = b1
    b2.use_connect = True
    bpy.ops.object.mode_set(mode="OBJECT")
    g1, g2 = tube.vertex_groups.new(name="bone1"), tube.vertex_groups.new(name="bone2")
    for i, v in enumerate(verts):
        w2 = min(1.0, max(0.0, (v[2] - 0.7) / 0.6))
        if w2 < 1:
            g1.add([i], 1 - w2, "REPLACE")
        if w2 > 0:
            g2.add([i], w2, "REPLACE")
    tube.parent = rig
    mod = tube.modifiers.new("rig", "ARMATURE")
    mod.object = rig
    pb1, pb2 = rig.pose.bones["bone1"], rig.pose.bones["bone2"]
    for pb in (pb1, pb2):
        pb.rotation_mode = "QUATERNION"
    for frame, a1, a2 in ((1, 0.0, 0.0), (24, 30.0, 80.0)):
        pb1.rotation_quaternion = (math.cos(math.radians(a1) / 2), 0, math.sin(math.radians(a1) / 2), 0)  # about the bone's y = world z
        pb2.rotation_quaternion = (math.cos(math.radians(a2) / 2), math.sin(math.radians(a2) / 2), 0, 0)
        pb1.keyframe_insert("rotation_quaternion", frame=frame)
        pb2.keyframe_insert("rotation_quaternion", frame=frame)
    camera((3.5, -4.5, 2.2), (0, 0, 1.0))
    scene.frame_start, scene.frame_end = 1, 24


def build_shot(scene):
    ground(14)
    for loc, size, rgb in (((0, 0, 0.5), 1.0, (0.8, 0.2, 0.2)), ((1.8, 1.0, 0.75), 1.5, (0.2, 0.6, 0.8)),
                           ((-1.8, 0.8, 0.4), 0.8, (0.8, 0.8, 0.3))):
        bpy.ops.mesh.primitive_cube_add(size=size, location=loc)
        bpy.context.object.data.materials.append(material("box", rgb, 0.5))
    cam = camera((-5, -6, 3), (0, 0, 0.5))
    cam.keyframe_insert("location", frame=1)
    cam.keyframe_insert("rotation_euler", frame=1)
    cam.location = (5, -6, 2.5)
    cam.rotation_euler = (Vector((0, 0.5, 0.5)) - cam.location).to_track_quat("-Z", "Y").to_euler()
    cam.keyframe_insert("location", frame=30)
    cam.keyframe_insert("rotation_euler", frame=30)
    spot = bpy.data.lights.new("spot", "SPOT")
    spot.energy = 800
    spot.spot_size = math.radians(60)
    spot.spot_blend = spot_blend
    spot.shadow_soft_size = 0
    so = bpy.data.objects.new("spot", spot)
    scene.collection.objects.link(so)
    for frame, loc, target in ((1, (-3, -2, 4), (-1, 0, 0)), (30, (3, -2, 4), (1.5, 1, 0))):
        so.location = loc
        so.rotation_euler = (Vector(target) - Vector(loc)).to_track_quat("-Z", "Y").to_euler()
        so.keyframe_insert("location", frame=frame)
        so.keyframe_insert("rotation_euler", frame=frame)
    scene.frame_start, scene.frame_end = 1, 30


# 1. Build and export.
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 24
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = W, H, 100
(build_character if kind == "character" else build_shot)(scene)
bpy.ops.export_scene.gltf(filepath=gltf, export_format="GLTF_SEPARATE", export_animations=True, export_skins=True,
                          export_morph=True, export_cameras=True, export_lights=True, export_yup=True,
                          export_force_sampling=True, export_frame_range=True)

# 2. Import the glTF into an empty Blender and render it in Cycles
# (peer=source: render the scene as built instead, without the round trip).
if keys.get("peer", "import") == "import":
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    bpy.ops.import_scene.gltf(filepath=gltf)
    scene = bpy.context.scene
    cams = [o for o in scene.objects if o.type == "CAMERA"]
    scene.camera = cams[0]
blender_common.set_white_world(scene)
# The importer's Principled BSDFs rewritten to the spec's opaque dielectric
# with prism's diffuse weight (the materials peer's opaque=microfacet
# diffuse_weight=vndf): Principled v1's Burley diffuse makes rough floors
# seen at grazing angles 13-17% brighter (docs/measurements/peers.md).
for mat in bpy.data.materials:
    if mat.use_nodes:
        for node in list(mat.node_tree.nodes):
            if node.type == "BSDF_PRINCIPLED":
                line = microfacet_rewrite(mat, node, "vndf")
                if line:
                    print("blender-animation:", line)
cy = blender_common.set_cycles_like_prism(scene, res, spp, 12, 2, "")
# The imported keys: glTF time 0 is the first keyframe of the actions.
first = min(a.frame_range[0] for a in bpy.data.actions)
fps = scene.render.fps / scene.render.fps_base
for f in frames:
    scene.frame_set(int(round(first)) + f - 1)
    scene.render.filepath = os.path.join(out_dir, "cycles-%04d.exr" % f)
    bpy.ops.render.render(write_still=True)
    print("frame %d t %.6f" % (f, scene.frame_current / fps))  # the importer keys glTF time t at frame t * fps
print("animation-peer done: first key at frame %g, %g fps" % (first, fps))
