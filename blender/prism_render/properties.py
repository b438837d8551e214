# The add-on's settings: the prism executable (preferences) and the render
# settings of a scene (Render Properties), each one `prism render` option.
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty, StringProperty  # noqa: F401

ADDON = __package__

# The built-in illuminants a look-dev artist is likely to want; any other
# (or a measured lamp) through "CSV file".
ILLUMINANTS = ["D65", "D50", "D55", "D75", "A", "FL1", "FL2", "FL3", "FL4", "FL5", "FL6", "FL7", "FL8", "FL9", "FL10",
               "FL11", "FL12", "HP1", "HP2", "HP3", "HP4", "HP5", "LED-B1", "LED-B2", "LED-B3", "LED-B4", "LED-B5",
               "LED-BH1", "LED-RGB1", "LED-V1", "LED-V2"]


def preferences(context=None):
    context = context or bpy.context
    addon = context.preferences.addons.get(ADDON)
    return addon.preferences if addon else None


class PrismPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON
    executable: StringProperty(
        name="prism executable", subtype="FILE_PATH", default="",
        description="Path of the prism executable (build/bin/prism); empty: 'prism' on PATH, "
                    "else the build/bin/prism of the repository the add-on is in")
    keep_export: BoolProperty(
        name="Keep the exported scene", default=False,
        description="Keep the temporary glTF export and prism's EXR (their folder is printed) for debugging")

    def draw(self, context):
        self.layout.prop(self, "executable")
        self.layout.prop(self, "keep_export")


class PrismRenderSettings(bpy.types.PropertyGroup):
    illuminant: EnumProperty(
        name="Illuminant", default="D65",
        items=[(n, n, f"CIE {n}") for n in ILLUMINANTS] + [("CSV", "CSV file", "A measured SPD (spectra CSV)")],
        description="The spectrum every light emits (--illuminant)")
    illuminant_csv: StringProperty(name="Illuminant CSV", subtype="FILE_PATH",
                                   description="Spectra CSV whose first column is the SPD")
    uplift: EnumProperty(
        name="Uplift", default="moment",
        items=[("moment", "Moment (built-in)", "constrained moment cube, sRGB 32^3"),
               ("sigmoid", "Sigmoid (built-in)", "Jakob-Hanika sigmoid cube, 64^3"),
               ("cube", "Cube file", "a cube written by prism fit")],
        description="How RGB becomes a spectrum (--uplift / --cube)")
    cube: StringProperty(name="Cube", subtype="FILE_PATH", description="cube file (--cube)")
    spp: IntProperty(name="Samples", default=64, min=1, max=1 << 20, description="samples per pixel (--spp)")
    noise_threshold: FloatProperty(
        name="Noise threshold", default=0.0, min=0.0, max=1.0, precision=4,
        description="adaptive sampling (--noise-threshold): a pixel stops when its relative standard error is below "
                    "this; Samples is then the most. 0: off")
    min_spp: IntProperty(name="Min samples", default=16, min=1, max=1 << 20,
                         description="adaptive sampling: samples every pixel gets first (--min-spp)")
    integrator: EnumProperty(
        name="Integrator", default="path",
        items=[("path", "Path tracing", "unidirectional path tracing: open scenes, daylight, HDRIs; the fastest per "
                                        "sample"),
               ("bdpt", "Bidirectional", "bidirectional path tracing: caustics, small lamps behind glass "
                                         "(docs/bdpt.md); not with spectral output or depth of "
                                         "field")],
        description="Light transport (--integrator)")
    max_depth: IntProperty(name="Max depth", default=12, min=0, max=1000, description="bounces (--max-depth)")
    seed: IntProperty(name="Seed", default=0, min=0, description="random seed (--seed); animated: seed + frame if set")
    seed_per_frame: BoolProperty(name="Seed per frame", default=False, description="add the frame number to the seed")
    threads: IntProperty(name="Threads", default=0, min=0, max=1024, description="0: all cores (--threads)")
    lighting_mode: EnumProperty(
        name="Lamp units", default="standard",
        items=[("standard", "Standard", "the exporter's Standard lighting mode (keeps Cycles' lamp/world balance)"),
               ("unitless", "Unitless", "the exporter's Unitless mode"),
               ("raw", "Raw", "the exporter's Raw mode"),
               ("photometric", "Photometric", "the glTF's units as glTF defines them")],
        description="How lamp intensities are read (--lighting-mode; docs/lighting.md)")
    keep_original_textures: BoolProperty(
        name="Keep original textures", default=True,
        description="Export image textures as their original files instead of re-encoding them (the glTF "
                    "exporter's Keep original: much faster; wrong only when separate images feed metallic, roughness "
                    "or occlusion, which the exporter would otherwise combine)")
    spectral: BoolProperty(name="Spectral output", default=False,
                           description="also write the binned spectral radiance (--spectral)")
    spectral_range: StringProperty(name="Bins", default="380:780:5", description="LO:HI:STEP in nm")
    spectral_dir: StringProperty(name="Spectral folder", subtype="DIR_PATH", default="//spectral/",
                                 description="where the spectral EXR of each frame goes (<scene>_<frame>.exr)")
    aov_albedo: BoolProperty(name="Albedo", default=False)
    aov_normal: BoolProperty(name="Normal", default=False)
    aov_depth: BoolProperty(name="Depth", default=False)
    aov_position: BoolProperty(name="Position", default=False)
    aov_uv: BoolProperty(name="UV", default=False)
    aov_material: BoolProperty(name="Material index", default=False)
    aov_instance: BoolProperty(name="Object index", default=False)


# (prism --aov name, Blender pass name, channels, channel ids, pass type,
#  the view layer flag that makes Blender add the pass itself)
AOVS = [("albedo", "Albedo", 3, "RGB", "COLOR", None),
        ("normal", "Normal", 3, "XYZ", "VECTOR", "use_pass_normal"),
        ("depth", "Depth", 1, "Z", "VALUE", "use_pass_z"),
        ("position", "Position", 3, "XYZ", "VECTOR", "use_pass_position"),
        ("uv", "UV", 3, "UVA", "VECTOR", "use_pass_uv"),
        ("material", "IndexMA", 1, "X", "VALUE", "use_pass_material_index"),
        ("instance", "IndexOB", 1, "X", "VALUE", "use_pass_object_index")]


class PRISM_PT_render(bpy.types.Panel):
    bl_label = "prism"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"PRISM"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        s = context.scene.prism
        col = self.layout.column()
        col.prop(s, "illuminant")
        if s.illuminant == "CSV":
            col.prop(s, "illuminant_csv")
        col.prop(s, "uplift")
        if s.uplift == "cube":
            col.prop(s, "cube")
        col.prop(s, "integrator")
        col.prop(s, "spp")
        col.prop(s, "noise_threshold")
        if s.noise_threshold > 0:
            col.prop(s, "min_spp")
        col.prop(s, "max_depth")
        col.prop(s, "seed")
        col.prop(s, "seed_per_frame")
        col.prop(s, "threads")
        col.prop(s, "lighting_mode")
        col.prop(s, "keep_original_textures")


class PRISM_PT_output(bpy.types.Panel):
    bl_label = "prism passes"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"PRISM"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        s = context.scene.prism
        col = self.layout.column()
        col.prop(s, "spectral")
        if s.spectral:
            col.prop(s, "spectral_range")
            col.prop(s, "spectral_dir")
        for name, *_ in AOVS:
            col.prop(s, "aov_" + name)


def compatible_panels():
    """Blender's render / output panels that every engine shares."""
    names = ["RENDER_PT_format", "RENDER_PT_frame_range", "RENDER_PT_output", "RENDER_PT_color_management",
             "RENDER_PT_dimensions", "RENDER_PT_encoding", "VIEWLAYER_PT_layer", "DATA_PT_camera", "DATA_PT_lens",
             "DATA_PT_light", "DATA_PT_EEVEE_light", "WORLD_PT_context_world", "MATERIAL_PT_preview"]
    return [getattr(bpy.types, n) for n in names if hasattr(getattr(bpy.types, n, None), "COMPAT_ENGINES")]
