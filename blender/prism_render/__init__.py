# prism as a Blender render engine (docs/blender.md). F12 and animation
# renders export the scene with Blender's own glTF exporter into a temporary
# folder, run the `prism` executable on it (progress in the status bar,
# Esc cancels) and load its OpenEXR back as the render result, AOVs as
# passes. Written for Debian's Blender 3.4; the API calls it makes are also
# in the newest Blender API (docs/blender.md, "Blender versions").
bl_info = {
    "name": "prism spectral renderer",
    "author": "prism",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Render Properties > Render Engine > prism",
    "description": "Spectral path tracing with constrained moment uplifting (the prism executable)",
    "category": "Render",
}

import bpy  # noqa: E402

from . import engine, properties  # noqa: E402

classes = (properties.PrismPreferences, properties.PrismRenderSettings, engine.PrismRenderEngine,
           properties.PRISM_PT_render, properties.PRISM_PT_output)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.prism = bpy.props.PointerProperty(type=properties.PrismRenderSettings)
    # Blender's own panels that apply to any engine (dimensions, output, ...)
    # show for prism too.
    for panel in properties.compatible_panels():
        panel.COMPAT_ENGINES.add(engine.PrismRenderEngine.bl_idname)


def unregister():
    for panel in properties.compatible_panels():
        panel.COMPAT_ENGINES.discard(engine.PrismRenderEngine.bl_idname)
    del bpy.types.Scene.prism
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
