# What the Blender Cycles peers (blender_envmap.py, blender_materials.py, blender_helmet.py)
# share: the numpy fix for Blender 3.4's glTF importer on Debian 12, a white world, the
# glTF-to-Blender axis conversion, a look-at camera, and Cycles set to
# prism's estimator (box pixel filter of 1 px, no denoising, no adaptive
# sampling, no sample clamping, no light threshold, no glossy filter,
# `depth` bounces of every kind, Standard view transform, 32-bit linear EXR).
# Imported from the scripts' folder: they put it on sys.path first.
import sys

import bpy
from mathutils import Vector


def fix_numpy(script):
    """Debian 12's numpy 1.24 dropped np.bool, which Blender 3.4's importer uses."""
    try:
        import numpy

        if not hasattr(numpy, "bool") or "bool" in getattr(numpy, "__former_attrs__", {}):
            numpy.bool = bool
    except ImportError:
        sys.exit(script + ": Blender's glTF importer needs numpy (apt-get install python3-numpy)")


def gltf_to_blender(text):
    x, y, z = (float(c) for c in text.split(","))
    return Vector((x, -z, y))  # the importer's axis conversion


def add_look_at_camera(scene, eye_text, at_text, yfov):
    """A perspective camera at glTF point eye looking at glTF point at."""
    cam_data = bpy.data.cameras.new("peer")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = float(yfov)
    cam_data.clip_start = 0.001
    cam = bpy.data.objects.new("peer", cam_data)
    eye, at = gltf_to_blender(eye_text), gltf_to_blender(at_text)
    cam.location = eye
    cam.rotation_euler = (at - eye).to_track_quat("-Z", "Y").to_euler()
    scene.collection.objects.link(cam)
    scene.camera = cam


def set_white_world(scene):
    """A uniform white world of strength 1 (radiance 1: prism's default environment)."""
    world = bpy.data.worlds.new("white")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    bg.inputs["Strength"].default_value = 1.0
    scene.world = world


def set_cycles_like_prism(scene, res, spp, depth, threads, out):
    w, h = (int(v) for v in res.split("x"))
    r = scene.render
    r.engine = "CYCLES"
    r.resolution_x, r.resolution_y, r.resolution_percentage = w, h, 100
    r.threads_mode = "FIXED"
    r.threads = int(threads)
    r.filepath = out
    r.image_settings.file_format = "OPEN_EXR"
    r.image_settings.color_depth = "32"
    r.image_settings.exr_codec = "ZIP"
    r.film_transparent = False
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0
    scene.view_settings.gamma = 1
    cy = scene.cycles
    cy.device = "CPU"
    cy.samples = int(spp)
    cy.use_adaptive_sampling = False
    cy.use_denoising = False
    cy.pixel_filter_type = "BOX"
    cy.filter_width = 1.0
    cy.sample_clamp_direct = 0
    cy.sample_clamp_indirect = 0
    cy.light_sampling_threshold = 0
    cy.blur_glossy = 0
    d = int(depth)
    cy.max_bounces = cy.diffuse_bounces = cy.glossy_bounces = cy.transmission_bounces = d
    cy.transparent_max_bounces = max(d, 8)
    cy.volume_bounces = 0
    return cy
