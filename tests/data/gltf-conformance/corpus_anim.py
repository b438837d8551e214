"""Cases of the conformance corpus about animation (issue 33): skins posed by
an animation, animated morph weights, KHR_animation_pointer on a material,
a light and a camera, KHR_node_visibility, and two animations playing at
once. Each is rendered at given times (probes.txt entries FILE@t=SECONDS)
so that the probes see the feature's effect. See README.md; make_corpus.py
runs this."""
import math

from gltf_builder import Asset, UBYTE, FLOAT, CAMERA, QUAD_POS, QUAD_NRM, QUAD_IDX
from corpus_core import coloured, sun
from corpus_scene import SKIN_POS, SKIN_IDX, translation_mat4

CASES = []


def case(fn):
    CASES.append(fn)
    return fn


def keys(a, times):
    return a.plain([float(t) for t in times], FLOAT, "SCALAR", minmax=True)


def animate(a, name, channels):
    """channels: (target dict, times, values, accessor type[, interpolation])."""
    samplers, chans = [], []
    for c in channels:
        target, times, values, atype = c[:4]
        s = {"input": keys(a, times), "output": a.plain(values, FLOAT, atype)}
        if len(c) > 4:
            s["interpolation"] = c[4]
        samplers.append(s)
        chans.append({"sampler": len(samplers) - 1, "target": target})
    return a.add("animations", {"name": name, "samplers": samplers, "channels": chans})


def pointer(p):
    return {"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": p}}}


@case
def anim_skin_bend(d):
    """skin.gltf's two-joint quad at rest (no bend); an animation turns the upper
    joint from 0 to 90 degrees about z over 1 s."""
    a = Asset()
    joints = [(0, 0, 0, 0)] * 2 + [(0, 1, 0, 0)] * 2 + [(1, 0, 0, 0)] * 2
    weights = [(1.0, 0, 0, 0)] * 2 + [(0.5, 0.5, 0, 0)] * 2 + [(1.0, 0, 0, 0)] * 2
    attrs = {"POSITION": a.attr(SKIN_POS, minmax=True), "NORMAL": a.attr([(0, 0, 1)] * 6),
             "JOINTS_0": a.attr(joints, UBYTE, "VEC4"), "WEIGHTS_0": a.attr(weights, FLOAT, "VEC4")}
    mesh = a.add("meshes", {"primitives": [{"attributes": attrs, "indices": a.indices(SKIN_IDX)}]})
    ibm = a.plain([tuple(translation_mat4((0, 1, 0))), tuple(translation_mat4((0, 0, 0)))], FLOAT, "MAT4")
    j1 = a.node(name="upper joint", translation=[0.0, 1.0, 0.0])
    j0 = a.node(name="root joint", translation=[0.0, -1.0, 0.0], children=[j1])
    skin = a.add("skins", {"joints": [j0, j1], "inverseBindMatrices": ibm, "skeleton": j0})
    a.scene([a.node(mesh=mesh, skin=skin), j0])
    s = math.sin(math.radians(45))
    animate(a, "bend", [({"node": j1, "path": "rotation"}, [0, 1], [(0.0, 0.0, 0.0, 1.0), (0.0, 0.0, s, s)], "VEC4")])
    a.write_gltf(d + "/anim_skin_bend.gltf")


@case
def anim_morph_weights(d):
    """morph_targets.gltf's target (vertex 2 to the origin at weight 1) with
    mesh.weights [0] and a LINEAR weights channel 0 -> 1 over 1 s."""
    a = Asset()
    disp = [(0, 0, 0)] * 4
    disp[2] = (-1, -1, 0)
    prim = {"attributes": {"POSITION": a.attr(QUAD_POS, minmax=True), "NORMAL": a.attr(QUAD_NRM)},
            "indices": a.indices(QUAD_IDX), "targets": [{"POSITION": a.attr(disp, minmax=True)}]}
    mesh = a.add("meshes", {"primitives": [prim], "weights": [0.0]})
    n = a.node(mesh=mesh)
    a.scene([n])
    animate(a, "morph", [({"node": n, "path": "weights"}, [0, 1], [0.0, 1.0], "SCALAR")])
    a.write_gltf(d + "/anim_morph_weights.gltf")


@case
def anim_pointer_base_color(d):
    """KHR_animation_pointer on baseColorFactor: red at t = 0, blue at t = 1."""
    a = Asset()
    a.use_extension("KHR_animation_pointer")
    m = coloured(a, (1.0, 0.0, 0.0))
    a.scene([a.node(mesh=a.quad(m))])
    animate(a, "colour", [(pointer("/materials/%d/pbrMetallicRoughness/baseColorFactor" % m), [0, 1],
                           [(1.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1.0, 1.0)], "VEC4")])
    a.write_gltf(d + "/anim_pointer_base_color.gltf")


@case
def anim_pointer_light(d):
    """KHR_animation_pointer on the sun's intensity: 0 lux at t = 0 (black),
    pi lux at t = 1 (the lit grey quad); plus a pointer to occlusion strength,
    which prism does not render (ignored with one warning)."""
    a = Asset()
    a.use_extension("KHR_animation_pointer")
    m = coloured(a, (0.8, 0.8, 0.8))
    a.scene([a.node(mesh=a.quad(m)), sun(a)])
    animate(a, "dawn", [(pointer("/extensions/KHR_lights_punctual/lights/0/intensity"), [0, 1], [0.0, math.pi], "SCALAR"),
                        (pointer("/materials/%d/occlusionTexture/strength" % m), [0, 1], [0.0, 1.0], "SCALAR")])
    a.write_gltf(d + "/anim_pointer_light.gltf")


@case
def anim_pointer_yfov(d):
    """KHR_animation_pointer on the camera's yfov: the standard view at t = 0,
    2 atan(1/5) (the quad fills the image) at t = 1."""
    a = Asset()
    a.use_extension("KHR_animation_pointer")
    a.scene([a.node(mesh=a.quad())])
    y0 = CAMERA["perspective"]["yfov"]
    animate(a, "zoom", [(pointer("/cameras/0/perspective/yfov"), [0, 1], [y0, 2 * math.atan(0.2)], "SCALAR")])
    a.write_gltf(d + "/anim_pointer_yfov.gltf")


@case
def anim_node_visibility(d):
    """KHR_node_visibility: the quad's parent is hidden; a STEP pointer channel
    shows it from t = 1."""
    a = Asset()
    a.use_extension("KHR_node_visibility")
    a.use_extension("KHR_animation_pointer")
    q = a.node(mesh=a.quad())
    p = a.node(children=[q], extensions={"KHR_node_visibility": {"visible": False}})
    a.scene([p])
    animate(a, "show", [(pointer("/nodes/%d/extensions/KHR_node_visibility/visible" % p), [0, 1], [0.0, 1.0], "SCALAR",
                         "STEP")])
    a.write_gltf(d + "/anim_node_visibility.gltf")


@case
def anim_two_animations(d):
    """Animations as Blender exports animated objects, one each: 'left' moves a
    red half-size quad at x = -1 down from y = 0 to -1, 'right' a blue one at
    x = +1 up from y = 0 to +1, over 1 s. All play by default; the third,
    'clash', moves the red quad up to y = +1 and conflicts with 'left', which
    is listed first and wins (unless --animation puts 'clash' first)."""
    a = Asset()
    red = a.node(mesh=a.quad(coloured(a, (1.0, 0.0, 0.0))), translation=[-1.0, 0.0, 0.0], scale=[0.5, 0.5, 1.0])
    blue = a.node(mesh=a.quad(coloured(a, (0.0, 0.0, 1.0))), translation=[1.0, 0.0, 0.0], scale=[0.5, 0.5, 1.0])
    a.scene([red, blue])
    animate(a, "left", [({"node": red, "path": "translation"}, [0, 1], [(-1.0, 0.0, 0.0), (-1.0, -1.0, 0.0)], "VEC3")])
    animate(a, "right", [({"node": blue, "path": "translation"}, [0, 1], [(1.0, 0.0, 0.0), (1.0, 1.0, 0.0)], "VEC3")])
    animate(a, "clash", [({"node": red, "path": "translation"}, [0, 1], [(-1.0, 0.0, 0.0), (-1.0, 1.0, 0.0)], "VEC3")])
    a.write_gltf(d + "/anim_two_animations.gltf")


def make(d):
    for fn in CASES:
        fn(d)
