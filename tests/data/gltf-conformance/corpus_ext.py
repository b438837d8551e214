"""Extension cases of the conformance corpus: KHR_mesh_quantization,
KHR_texture_transform, KHR_materials_variants, EXT_mesh_gpu_instancing,
texture formats (KHR_texture_basisu, EXT_texture_webp), Draco and meshopt
compression, and one file per material extension. See README.md;
make_corpus.py runs this."""
import base64, json, math, struct

from gltf_builder import (Asset, BYTE, UBYTE, SHORT, USHORT, FLOAT, OCTET, QUAD_POS, QUAD_UV, QUAD_IDX,
                          solid_png, quadrant_png, checker_png, png, write)
from corpus_core import QUADRANTS, normal_map, quad_scene, sun, textured
import blobs

CASES = []


def case(fn):
    CASES.append(fn)
    return fn


QUANT = "KHR_mesh_quantization"


# --- KHR_mesh_quantization ------------------------------------------------------------
# POSITION in every component type the extension allows, with the node
# transform that maps the integers back onto the quad over [-1, 1]^2 (as
# gltfpack and glTF Transform write them).
POSITION_FORMS = [  # name, componentType, normalized, integer for "+1" (or the span), signed
    ("byte", BYTE, False, 100, True), ("byte_normalized", BYTE, True, 127, True),
    ("ubyte", UBYTE, False, 200, False), ("ubyte_normalized", UBYTE, True, 255, False),
    ("short", SHORT, False, 10000, True), ("short_normalized", SHORT, True, 32767, True),
    ("ushort", USHORT, False, 20000, False), ("ushort_normalized", USHORT, True, 65535, False),
]


def quant_position(d, name, ct, norm, one, signed):
    a = Asset()
    a.use_extension(QUANT, required=True)
    if signed:
        vals = [(x * one, y * one, 0) for x, y, _ in QUAD_POS]
        unit = 1.0 if norm else 1.0 / one
        node = {"scale": [unit, unit, unit]}
    else:  # 0 .. one maps to -1 .. 1: scale 2 / one, translate -1
        vals = [((x + 1) // 2 * one, (y + 1) // 2 * one, 0) for x, y, _ in QUAD_POS]
        unit = 2.0 if norm else 2.0 / one
        node = {"scale": [unit, unit, unit], "translation": [-1.0, -1.0, 0.0]}
    pos = a.attr(vals, ct, "VEC3", normalized=norm, minmax=True)
    m = a.add("meshes", {"primitives": [{"attributes": {"POSITION": pos, "NORMAL": a.attr([(0, 0, 1)] * 4)},
                                         "indices": a.indices(QUAD_IDX)}]})
    a.scene([a.node(mesh=m, **node)])
    a.write_gltf(d + "/quant_position_%s.gltf" % name)


for _f in POSITION_FORMS:
    CASES.append(lambda d, f=_f: quant_position(d, *f))


def quant_normal(d, name, ct, one):
    a = Asset()
    a.use_extension(QUANT, required=True)
    quad_scene(a, lit=True, normal=False, extra={"NORMAL": a.attr([(0, 0, one)] * 4, ct, "VEC3", normalized=True)})
    a.write_gltf(d + "/quant_normal_%s.gltf" % name)


def quant_tangent(d, name, ct, one):
    a = Asset()
    a.use_extension(QUANT, required=True)
    m = a.material({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0},
                    "normalTexture": {"index": a.texture(normal_map())}})
    quad_scene(a, m, lit=True, extra={"TANGENT": a.attr([(one, 0, 0, one)] * 4, ct, "VEC4", normalized=True)})
    a.write_gltf(d + "/quant_tangent_%s.gltf" % name)


TEXCOORD_FORMS = [("byte", BYTE, False, 1), ("byte_normalized", BYTE, True, 127), ("ubyte", UBYTE, False, 1),
                  ("short", SHORT, False, 1), ("short_normalized", SHORT, True, 32767), ("ushort", USHORT, False, 1)]


def quant_texcoord(d, name, ct, norm, one):
    a = Asset()
    a.use_extension(QUANT, required=True)
    uv = a.attr([(u * one, v * one) for u, v in QUAD_UV], ct, "VEC2", normalized=norm)
    quad_scene(a, textured(a), uv=False, extra={"TEXCOORD_0": uv})
    a.write_gltf(d + "/quant_texcoord_%s.gltf" % name)


CASES += [lambda d: quant_normal(d, "byte_normalized", BYTE, 127),
          lambda d: quant_normal(d, "short_normalized", SHORT, 32767),
          lambda d: quant_tangent(d, "byte_normalized", BYTE, 127),
          lambda d: quant_tangent(d, "short_normalized", SHORT, 32767)]
for _f in TEXCOORD_FORMS:
    CASES.append(lambda d, f=_f: quant_texcoord(d, *f))


@case
def quant_morph_target(d):
    """A POSITION morph target as normalized shorts (allowed by KHR_mesh_quantization)."""
    a = Asset()
    a.use_extension(QUANT, required=True)
    disp = [(0, 0, 0)] * 4
    disp[2] = (-32767, -32767, 0)  # vertex 2 to the origin at weight 1
    prim = {"attributes": {"POSITION": a.attr(QUAD_POS, minmax=True), "NORMAL": a.attr([(0, 0, 1)] * 4)},
            "indices": a.indices(QUAD_IDX), "targets": [{"POSITION": a.attr(disp, SHORT, "VEC3", normalized=True, minmax=True)}]}
    a.scene([a.node(mesh=a.add("meshes", {"primitives": [prim], "weights": [1.0]}))])
    a.write_gltf(d + "/quant_morph_target.gltf")


@case
def quant_gltfpack_style(d):
    """One interleaved stream as packers write it: ushort POSITION with a node
    transform, byte NORMAL, TANGENT, ushort TEXCOORD_0 dequantized by
    KHR_texture_transform; 20-byte stride."""
    a = Asset()
    a.use_extension(QUANT, required=True)
    a.use_extension("KHR_texture_transform")
    data = b"".join(struct.pack("<3H2x4b4b2H", (x + 1) * 512, (y + 1) * 512, 0, 0, 0, 127, 0, 127, 0, 0, 127,
                                int(u * 1000), int(v * 1000))
                    for (x, y, _), (u, v) in zip(QUAD_POS, QUAD_UV))
    view = a.view(data, stride=20, target=34962)
    pos = a.accessor(view, USHORT, "VEC3", 4, minmax=([0, 0, 0], [1024, 1024, 0]))
    nrm = a.accessor(view, BYTE, "VEC3", 4, offset=8, normalized=True)
    tan = a.accessor(view, BYTE, "VEC4", 4, offset=12, normalized=True)
    uv = a.accessor(view, USHORT, "VEC2", 4, offset=16)
    tex = {"index": a.texture(QUADRANTS), "extensions": {"KHR_texture_transform": {"scale": [0.001, 0.001]}}}
    m = a.material({"pbrMetallicRoughness": {"baseColorTexture": tex, "metallicFactor": 0.0},
                    "normalTexture": {"index": a.texture(normal_map()),
                                      "extensions": {"KHR_texture_transform": {"scale": [0.001, 0.001]}}}})
    mesh = a.add("meshes", {"primitives": [{"attributes": {"POSITION": pos, "NORMAL": nrm, "TANGENT": tan, "TEXCOORD_0": uv},
                                            "indices": a.indices(QUAD_IDX), "material": m}]})
    s = 2.0 / 1024
    a.scene([a.node(mesh=mesh, scale=[s, s, s], translation=[-1.0, -1.0, 0.0]), sun(a)])
    a.write_gltf(d + "/quant_gltfpack_style.gltf")


# --- KHR_texture_transform texCoord override ----------------------------------------------------
@case
def texture_transform_texcoord(d):
    a = Asset()
    a.use_extension("KHR_texture_transform")
    nearest = a.add("samplers", {"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071})
    tex = {"index": a.texture(QUADRANTS, sampler=nearest), "texCoord": 0,
           "extensions": {"KHR_texture_transform": {"texCoord": 1}}}
    m = a.material({"pbrMetallicRoughness": {"baseColorTexture": tex, "metallicFactor": 0.0}})
    quad_scene(a, m, uv=False, extra={"TEXCOORD_0": a.attr([(0, 0)] * 4), "TEXCOORD_1": a.attr(QUAD_UV)})
    a.write_gltf(d + "/texture_transform_texcoord.gltf")


# --- KHR_materials_variants -----------------------------------------------------------------------
@case
def materials_variants(d):
    a = Asset()
    a.use_extension("KHR_materials_variants")
    grey = a.material({"name": "grey", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1.0], "metallicFactor": 0.0}})
    red = a.material({"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.0, 0.0, 1.0], "metallicFactor": 0.0}})
    blue = a.material({"name": "blue", "pbrMetallicRoughness": {"baseColorFactor": [0.0, 0.0, 1.0, 1.0], "metallicFactor": 0.0}})
    mesh = a.quad(grey)
    a.g["meshes"][mesh]["primitives"][0]["extensions"] = {"KHR_materials_variants": {"mappings": [
        {"material": red, "variants": [0]}, {"material": blue, "variants": [1]}]}}
    a.g["extensions"] = {"KHR_materials_variants": {"variants": [{"name": "red paint"}, {"name": "blue paint"}]}}
    a.scene([a.node(mesh=mesh)])
    a.write_gltf(d + "/materials_variants.gltf")


# --- EXT_mesh_gpu_instancing -----------------------------------------------------------------------
ARROW = quadrant_png((255, 0, 0), (255, 255, 255), (255, 255, 255), (255, 255, 255))  # red top-left corner


def instancing(d, name, rot_ct):
    a = Asset()
    a.use_extension("EXT_mesh_gpu_instancing")
    mesh = a.quad(textured(a, ARROW))
    t = [(-0.6, 0.6, 0.0), (0.6, 0.6, 0.0), (-0.6, -0.6, 0.0), (0.6, -0.6, 0.0)]
    rots = []
    for k in range(4):  # k * 90 degrees about +z
        s, c = math.sin(k * math.pi / 4), math.cos(k * math.pi / 4)
        rots.append((0.0, 0.0, s, c))
    if rot_ct != FLOAT:
        one = {BYTE: 127, SHORT: 32767}[rot_ct]
        rots = [tuple(int(round(c * one)) for c in q) for q in rots]
    attrs = {"TRANSLATION": a.plain(t, FLOAT, "VEC3"),
             "ROTATION": a.plain(rots, rot_ct, "VEC4", normalized=rot_ct != FLOAT),
             "SCALE": a.plain([(0.4, 0.4, 0.4), (0.3, 0.3, 0.3), (0.4, 0.4, 0.4), (0.3, 0.3, 0.3)], FLOAT, "VEC3")}
    a.scene([a.node(mesh=mesh, extensions={"EXT_mesh_gpu_instancing": {"attributes": attrs}})])
    a.write_gltf(d + "/%s.gltf" % name)


CASES += [lambda d: instancing(d, "instancing_float", FLOAT),
          lambda d: instancing(d, "instancing_rotation_short_normalized", SHORT),
          lambda d: instancing(d, "instancing_rotation_byte_normalized", BYTE)]


# --- texture formats ----------------------------------------------------------------------------------
def ktx2_uastc(w=4, h=4):
    """A KTX2 container (UASTC 4x4 blocks, one level, no supercompression) whose
    one block is zeros: a well-formed container, not a meaningful image (Debian
    has no Basis decoder; the loader must use the PNG fallback and never decode it)."""
    block = bytes(16 * ((w + 3) // 4) * ((h + 3) // 4))
    basic = struct.pack("<IHH", 0, 2, 24 + 16) + bytes([166, 1, 2, 0, 3, 3, 0, 0, 16, 0, 0, 0, 0, 0, 0, 0])
    sample = struct.pack("<HBB4BII", 0, 127, 0, 0, 0, 0, 0, 0, 0xFFFFFFFF)
    dfd = struct.pack("<I", 4 + len(basic) + len(sample)) + basic + sample
    dfd_off = 12 + 9 * 4 + 4 * 4 + 2 * 8 + 24
    data_off = (dfd_off + len(dfd) + 15) // 16 * 16
    out = b"\xabKTX 20\xbb\r\n\x1a\n" + struct.pack("<9I", 0, 1, w, h, 0, 0, 1, 1, 0)
    out += struct.pack("<IIIIQQ", dfd_off, len(dfd), 0, 0, 0, 0) + struct.pack("<QQQ", data_off, len(block), len(block))
    out += dfd
    return out + bytes(data_off - len(out)) + block


@case
def basisu_fallback(d):
    a = Asset()
    a.use_extension("KHR_texture_basisu")
    fallback = a.image(QUADRANTS)
    ktx = a.image(ktx2_uastc(), "image/ktx2")
    t = a.add("textures", {"source": fallback, "extensions": {"KHR_texture_basisu": {"source": ktx}}})
    quad_scene(a, a.material({"pbrMetallicRoughness": {"baseColorTexture": {"index": t}, "metallicFactor": 0.0}}))
    a.write_gltf(d + "/basisu_fallback.gltf")


@case
def basisu_optional_no_source(d):
    """KHR_texture_basisu used (not required) on a texture without `source`:
    a viewer without Basis support has no image for it and must drop the
    texture (with a warning), not the file."""
    a = Asset()
    a.use_extension("KHR_texture_basisu")
    t = a.add("textures", {"extensions": {"KHR_texture_basisu": {"source": a.image(ktx2_uastc(), "image/ktx2")}}})
    quad_scene(a, a.material({"pbrMetallicRoughness": {"baseColorFactor": [0.05, 0.1, 1.0, 1.0], "baseColorTexture": {"index": t},
                                                       "metallicFactor": 0.0}}))
    a.write_gltf(d + "/basisu_optional_no_source.gltf")


def webp_case(d, name, webp, fallback):
    a = Asset()
    a.use_extension("EXT_texture_webp", required=not fallback)
    t = {"extensions": {"EXT_texture_webp": {"source": a.image(webp, "image/webp")}}}
    if fallback:
        t["source"] = a.image(solid_png((255, 0, 255)))  # magenta: shown only if the WebP is ignored
    ti = a.add("textures", t)
    quad_scene(a, a.material({"pbrMetallicRoughness": {"baseColorTexture": {"index": ti}, "metallicFactor": 0.0}}))
    a.write_gltf(d + "/%s.gltf" % name)


CASES += [lambda d: webp_case(d, "webp_fallback", blobs.WEBP_LOSSLESS_4X4, True),
          lambda d: webp_case(d, "webp_only", blobs.WEBP_LOSSLESS_4X4, False),
          lambda d: webp_case(d, "webp_lossy", blobs.WEBP_LOSSY_8X8, False)]


# --- Draco and meshopt (payloads made by glTF Transform, see blobs.py) ---------------------------------
def glb_split(data):
    jl = struct.unpack_from("<I", data, 12)[0]
    js = json.loads(data[20:20 + jl])
    bl = struct.unpack_from("<I", data, 20 + jl)[0]
    return js, data[28 + jl:28 + jl + bl]


@case
def draco_cube(d):
    write(d + "/draco_cube.glb", blobs.DRACO_CUBE_GLB)


@case
def meshopt_cube(d):
    write(d + "/meshopt_cube.glb", blobs.MESHOPT_CUBE_GLB)


@case
def meshopt_cube_fallback_gltf(d):
    """The meshopt cube as .gltf: buffer 0 (the compressed streams) a data URI,
    buffer 1 the fallback buffer without uri that nothing may read."""
    js, binary = glb_split(blobs.MESHOPT_CUBE_GLB)
    js["buffers"][0]["uri"] = OCTET + base64.b64encode(binary[:js["buffers"][0]["byteLength"]]).decode()
    write(d + "/meshopt_cube_fallback.gltf", json.dumps(js, indent=1, sort_keys=True) + "\n")


# --- material extensions -----------------------------------------------------------------------------------
def tex(a, rgb):
    return {"index": a.texture(checker_png(rgb, tuple(c // 2 for c in rgb)))}


BACKDROP = checker_png((230, 230, 230), (40, 40, 40), size=8)


def backdrop(a):
    """An 8x8 checker quad at z = -2 filling the view, to see through transmissive materials."""
    m = a.material({"pbrMetallicRoughness": {"baseColorTexture": {"index": a.texture(BACKDROP)}, "metallicFactor": 0.0}})
    return a.node(mesh=a.quad(m), translation=[0.0, 0.0, -2.0], scale=[3.0, 3.0, 3.0])


def material_case(d, name, ext, body, cube=False, tangent=False, base=None, behind=False, lit=False):
    """One material extension on the standard quad (or a turned cube); behind:
    a checker backdrop (for transmission); lit: the sun (for normal maps)."""
    a = Asset()
    exts = {}
    for e, b in ([(ext, body)] if isinstance(ext, str) else zip(ext, body)):
        a.use_extension(e)
        exts[e] = b(a) if callable(b) else b
    base = base(a) if callable(base) else base
    m = {"pbrMetallicRoughness": base or {"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0},
         "extensions": exts}
    if "KHR_materials_emissive_strength" in exts:
        m["emissiveFactor"] = [1.0, 0.5, 0.25]
        m["emissiveTexture"] = tex(a, (255, 255, 255))
    mi = a.material(m)
    extra = ([backdrop(a)] if behind else []) + ([sun(a)] if lit else [])
    if cube:
        a.scene([a.node(mesh=a.cube(mi, tangent=tangent), rotation=[0.2, 0.3, 0.0, math.sqrt(1 - 0.13)], scale=[0.7, 0.7, 0.7])] + extra)
    else:
        a.scene([a.node(mesh=a.quad(mi, tangent=tangent))] + extra)
    a.write_gltf(d + "/material_%s.gltf" % name)


TRANSMISSION = lambda a: {"transmissionFactor": 1.0, "transmissionTexture": tex(a, (255, 255, 255))}  # noqa: E731
VOLUME = lambda a: {"thicknessFactor": 1.0, "thicknessTexture": tex(a, (0, 255, 0)),  # noqa: E731
                    "attenuationDistance": 0.5, "attenuationColor": [1.0, 0.6, 0.2]}
CASES += [
    lambda d: material_case(d, "unlit", "KHR_materials_unlit", {},
                            base=lambda a: {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "baseColorTexture": {"index": a.texture(QUADRANTS)}}),
    lambda d: material_case(d, "specular", "KHR_materials_specular", lambda a: {
        "specularFactor": 0.5, "specularTexture": tex(a, (255, 255, 255, 255)),
        "specularColorFactor": [1.0, 0.5, 0.5], "specularColorTexture": tex(a, (255, 128, 0))}),
    lambda d: material_case(d, "transmission", "KHR_materials_transmission", TRANSMISSION, behind=True),
    lambda d: material_case(d, "ior", ["KHR_materials_ior", "KHR_materials_transmission"], [{"ior": 1.8}, TRANSMISSION], cube=True, behind=True),
    lambda d: material_case(d, "volume", ["KHR_materials_transmission", "KHR_materials_volume"], [TRANSMISSION, VOLUME], cube=True, behind=True),
    lambda d: material_case(d, "dispersion", ["KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_dispersion"],
                            [TRANSMISSION, VOLUME, {"dispersion": 0.5}], cube=True, behind=True),
    lambda d: material_case(d, "iridescence", "KHR_materials_iridescence", lambda a: {
        "iridescenceFactor": 1.0, "iridescenceTexture": tex(a, (255, 0, 0)), "iridescenceIor": 1.3,
        "iridescenceThicknessMinimum": 100.0, "iridescenceThicknessMaximum": 400.0,
        "iridescenceThicknessTexture": tex(a, (0, 255, 0))}),
    lambda d: material_case(d, "clearcoat", "KHR_materials_clearcoat", lambda a: {
        "clearcoatFactor": 1.0, "clearcoatTexture": tex(a, (255, 0, 0)), "clearcoatRoughnessFactor": 0.5,
        "clearcoatRoughnessTexture": tex(a, (0, 255, 0)),
        "clearcoatNormalTexture": {"index": a.texture(normal_map()), "scale": 1.0}}, tangent=True, lit=True),
    lambda d: material_case(d, "sheen", "KHR_materials_sheen", lambda a: {
        "sheenColorFactor": [1.0, 0.5, 0.5], "sheenColorTexture": tex(a, (255, 255, 0)),
        "sheenRoughnessFactor": 0.5, "sheenRoughnessTexture": tex(a, (255, 255, 255, 255))}),
    lambda d: material_case(d, "anisotropy", "KHR_materials_anisotropy", lambda a: {
        "anisotropyStrength": 0.8, "anisotropyRotation": 0.5,
        "anisotropyTexture": {"index": a.texture(solid_png((255, 128, 255)))}},
        base={"baseColorFactor": [1.0, 0.766, 0.336, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.4}, tangent=True),
    lambda d: material_case(d, "diffuse_transmission", "KHR_materials_diffuse_transmission", lambda a: {
        "diffuseTransmissionFactor": 0.5, "diffuseTransmissionTexture": tex(a, (255, 255, 255, 255)),
        "diffuseTransmissionColorFactor": [1.0, 0.5, 0.5], "diffuseTransmissionColorTexture": tex(a, (255, 128, 0))},
        behind=True),
    lambda d: material_case(d, "emissive_strength", "KHR_materials_emissive_strength", {"emissiveStrength": 5.0}),
    # draft (PR #2453): a scattering medium in the cube, orange multi-scatter albedo, grey extinction
    lambda d: material_case(d, "volume_scatter",
                            ["KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_volume_scatter"],
                            [{"transmissionFactor": 1.0},
                             {"thicknessFactor": 1.0, "attenuationDistance": 0.2, "attenuationColor": [0.5, 0.5, 0.5]},
                             {"multiscatterColor": [1.0, 0.5, 0.1], "scatterAnisotropy": 0.3}],
                            cube=True),
    # archived, still in old files; used (not required); converted to metal/rough + specular + ior
    lambda d: material_case(d, "pbr_specular_glossiness", "KHR_materials_pbrSpecularGlossiness", lambda a: {
        "diffuseFactor": [1.0, 0.5, 0.0, 1.0], "diffuseTexture": tex(a, (255, 255, 255)),
        "specularFactor": [0.2, 0.2, 0.2], "glossinessFactor": 0.5}),
]


# Spec-gloss with both textures, and its hand-converted metal/rough twin
# (roughness texture G = 255 (1 - glossiness x A), specular colour = the
# spec-gloss RGB, ior 0 so that F0 = specular colour): the two must render alike.
SG_DIFFUSE = checker_png((255, 255, 255), (150, 150, 150))
SG_RGB = [(255, 200, 120), (120, 200, 255)]
SG_ALPHA = [255, 64]
SG_GLOSS = 0.8


def _sg_texture(rgba):
    return png(4, 4, [rgba(x, y) for y in range(4) for x in range(4)])


def _sg_lamp(a):
    """A point lamp beside the camera: its highlight on the quad shows the roughness."""
    a.use_extension("KHR_lights_punctual")
    a.g["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 30.0}]}}
    return a.node(translation=[-0.875, 0.875, 3.0], extensions={"KHR_lights_punctual": {"light": 0}})


def _sg_pixel(x, y):
    k = (x + y) % 2
    return SG_RGB[k] + (SG_ALPHA[(x // 2 + y // 2) % 2],)


@case
def material_pbr_specular_glossiness_textured(d):
    a = Asset()
    a.use_extension("KHR_materials_pbrSpecularGlossiness")
    m = a.material({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0},
                    "extensions": {"KHR_materials_pbrSpecularGlossiness": {
                        "diffuseFactor": [1.0, 0.6, 0.2, 1.0], "diffuseTexture": {"index": a.texture(SG_DIFFUSE)},
                        "specularFactor": [0.5, 0.5, 0.5], "glossinessFactor": SG_GLOSS,
                        "specularGlossinessTexture": {"index": a.texture(_sg_texture(_sg_pixel))}}}})
    a.scene([a.node(mesh=a.quad(m)), _sg_lamp(a)])
    a.write_gltf(d + "/material_pbr_specular_glossiness_textured.gltf")


@case
def material_pbr_specular_glossiness_twin(d):
    a = Asset()
    a.use_extension("KHR_materials_specular")
    a.use_extension("KHR_materials_ior")
    rough = lambda x, y: (0, int(round(255 * (1 - SG_GLOSS * _sg_pixel(x, y)[3] / 255.0))), 0)  # noqa: E731
    m = a.material({"pbrMetallicRoughness": {
        "baseColorFactor": [1.0, 0.6, 0.2, 1.0], "baseColorTexture": {"index": a.texture(SG_DIFFUSE)},
        "metallicFactor": 0.0, "roughnessFactor": 1.0,
        "metallicRoughnessTexture": {"index": a.texture(_sg_texture(rough))}},
        "extensions": {"KHR_materials_specular": {
            "specularColorFactor": [0.5, 0.5, 0.5],
            "specularColorTexture": {"index": a.texture(_sg_texture(lambda x, y: _sg_pixel(x, y)[:3]))}},
            "KHR_materials_ior": {"ior": 0.0}}})
    a.scene([a.node(mesh=a.quad(m)), _sg_lamp(a)])
    a.write_gltf(d + "/material_pbr_specular_glossiness_twin.gltf")


def make(d):
    for fn in CASES:
        fn(d)
