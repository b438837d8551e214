# What the add-on hands to prism: the scene through Blender's own glTF
# exporter, the active camera as a look-at camera, and the world's
# Environment Texture (or background colour) as prism's environment.
import math
import os
import shutil

import bpy
from mathutils import Vector

# The add-on's lamp units -> the exporter's Lighting Mode.
EXPORTER_LIGHTING = {"standard": "SPEC", "unitless": "COMPAT", "raw": "RAW", "photometric": "SPEC"}


def gltf_vector(v):
    """Blender (Z up) to glTF (Y up), the exporter's export_yup conversion."""
    return (v.x, v.z, -v.y)


def triple(v):
    return ",".join("%.9g" % c for c in v)


def fix_numpy():
    """Debian 12's numpy 1.24 dropped np.bool, which Blender 3.4's glTF code uses."""
    try:
        import numpy

        if not hasattr(numpy, "bool") or "bool" in getattr(numpy, "__former_attrs__", {}):
            numpy.bool = bool
    except ImportError:
        pass


def export_gltf(path, lighting_mode, keep_originals=True):
    """The scene as .gltf + .bin + image files (no base64: faster to write and read)."""
    fix_numpy()
    op = bpy.ops.export_scene.gltf
    available = set(op.get_rna_type().properties.keys())
    options = dict(filepath=path, export_format="GLTF_SEPARATE", export_image_format="AUTO", use_selection=False,
                   use_renderable=True, use_active_scene=True, export_cameras=False, export_lights=True,
                   export_apply=True, export_yup=True, export_animations=False, export_extras=False,
                   export_keep_originals=keep_originals)
    # Blender 3.4 names the lighting option convert_lighting_mode; newer
    # exporters export_import_convert_lighting_mode.
    for name in ("convert_lighting_mode", "export_import_convert_lighting_mode"):
        if name in available:
            options[name] = EXPORTER_LIGHTING[lighting_mode]
    result = op(**{k: v for k, v in options.items() if k in available or k == "filepath"})
    if "FINISHED" not in result or not os.path.exists(path):
        raise RuntimeError("Blender's glTF exporter did not write " + path)


def camera_args(scene, depsgraph, width, height):
    """--look-from/--look-at/--up/--yfov of the scene camera (perspective only)."""
    cam = scene.camera
    if cam is None:
        raise RuntimeError("the scene has no active camera")
    cam_eval = cam.evaluated_get(depsgraph)
    data = cam_eval.data
    if data.type != "PERSP":
        raise RuntimeError(f"camera '{cam.name}': only perspective cameras carry over (it is {data.type.lower()})")
    m = cam_eval.matrix_world
    rot = m.to_3x3()
    eye = m.translation
    forward = (rot @ Vector((0, 0, -1))).normalized()
    up = (rot @ Vector((0, 1, 0))).normalized()
    fit = data.sensor_fit
    if fit == "AUTO":
        fit = "HORIZONTAL" if width >= height else "VERTICAL"
        sensor = data.sensor_width
    else:
        sensor = data.sensor_width if fit == "HORIZONTAL" else data.sensor_height
    half = math.atan(sensor / (2.0 * data.lens))
    yfov = 2.0 * math.atan(math.tan(half) * height / width) if fit == "HORIZONTAL" else 2.0 * half
    return ["--look-from", triple(gltf_vector(eye)), "--look-at", triple(gltf_vector(eye + forward)),
            "--up", triple(gltf_vector(up)), "--yfov", "%.9g" % yfov]


def _linked_node(socket):
    return socket.links[0].from_node if socket.is_linked else None


def world_args(scene, folder, warnings):
    """--env-map/--env-rotate/--env-strength from the world, or a uniform
    environment of the background's luminance, or --no-env."""
    world = scene.world
    if world is None:
        return ["--no-env"]
    if not world.use_nodes or world.node_tree is None:
        c = world.color
        y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
        return ["--env-strength", "%.9g" % y] if y > 0 else ["--no-env"]
    tree = world.node_tree
    output = next((n for n in tree.nodes if n.type == "OUTPUT_WORLD" and n.is_active_output), None)
    bg = _linked_node(output.inputs["Surface"]) if output else None
    if bg is None or bg.type != "BACKGROUND":
        if bg is not None:
            warnings.append(f"world: a '{bg.type}' shader is not carried over (only Background); no environment")
        return ["--no-env"]
    strength = bg.inputs["Strength"].default_value
    if bg.inputs["Strength"].is_linked:
        warnings.append("world: a linked Strength is not carried over; 1 is used")
        strength = 1.0
    tex = _linked_node(bg.inputs["Color"])
    if tex is None:
        c = bg.inputs["Color"].default_value
        y = strength * (0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2])
        if y <= 0:
            return ["--no-env"]
        if not (abs(c[0] - c[1]) < 1e-6 and abs(c[1] - c[2]) < 1e-6):
            warnings.append("world: the background colour's tint is not carried over (the uniform environment "
                            "emits the illuminant at its luminance)")
        return ["--env-strength", "%.9g" % y]
    if tex.type != "TEX_ENVIRONMENT" or tex.image is None:
        warnings.append(f"world: a '{tex.type}' node on the Background colour is not carried over; no environment")
        return ["--no-env"]
    image = tex.image
    path = bpy.path.abspath(image.filepath, library=image.library)
    if image.packed_file is not None or not os.path.exists(path):
        ext = os.path.splitext(image.filepath)[1].lower() or ".exr"
        path = os.path.join(folder, "environment" + ext)
        if image.packed_file is not None:
            with open(path, "wb") as f:
                f.write(image.packed_file.data)
        else:
            raise RuntimeError(f"world: the environment image '{image.name}' has no file ({image.filepath})")
    if os.path.splitext(path)[1].lower() not in (".exr", ".hdr"):
        raise RuntimeError(f"world: the environment image {path} is not .exr or .hdr (prism reads only those)")
    rotate = 0.0
    mapping = _linked_node(tex.inputs["Vector"])
    if mapping is not None and mapping.type == "MAPPING":
        rot = mapping.inputs["Rotation"].default_value
        if abs(rot[0]) > 1e-6 or abs(rot[1]) > 1e-6:
            warnings.append("world: only the Mapping node's Z rotation is carried over")
        rotate = math.degrees(rot[2])
    elif mapping is not None:
        warnings.append(f"world: a '{mapping.type}' node on the environment's vector is not carried over")
    return ["--env-map", path, "--env-strength", "%.9g" % strength, "--env-rotate", "%.9g" % rotate]


def copy_spectral(exr, folder, scene):
    folder = bpy.path.abspath(folder)
    os.makedirs(folder, exist_ok=True)
    dest = os.path.join(folder, "%s_%04d.exr" % (bpy.path.clean_name(scene.name), scene.frame_current))
    shutil.copyfile(exr, dest)
    return dest
