"""Cases of the conformance corpus for issue 33's "a loader that refuses only
what it must read": valid files that an over-strict reader refuses. Each
is valid per the Khronos validator; what prism does with it is in README.md,
"Lenient reading". make_corpus.py runs this."""
import base64, json, math, urllib.parse

from gltf_builder import Asset, FLOAT, OCTET, glb_bytes, write
from corpus_core import quad_scene, textured

CASES = []


def case(fn):
    CASES.append(fn)
    return fn


@case
def buffer_view_no_data_unused(d):
    """A bufferView on a buffer without uri (no data), and nothing reads the view."""
    a = Asset()
    quad_scene(a)
    b = len(a.g.get("buffers", [])) + 1  # buffer 0 is the data URI finish_buffer inserts
    a.add("buffers", {"byteLength": 64})
    a.add("bufferViews", {"buffer": b, "byteLength": 64})
    a.write_gltf(d + "/buffer_view_no_data_unused.gltf")


@case
def glb_view_no_data_unused(d):
    """The same in a GLB: a second buffer without uri and an unused view on it."""
    a = Asset(glb=True)
    quad_scene(a)
    a.add("buffers", {"byteLength": 64})
    a.add("bufferViews", {"buffer": 1, "byteLength": 64})
    a.write_glb(d + "/glb_view_no_data_unused.glb")


def _floats(o):
    """Every integer of the document written with a fractional part (1 -> 1.0)."""
    if isinstance(o, bool):
        return o
    if isinstance(o, int):
        return float(o)
    if isinstance(o, list):
        return [_floats(x) for x in o]
    if isinstance(o, dict):
        return {k: _floats(v) for k, v in o.items()}
    return o


@case
def integers_as_floats(d):
    """Every integer (indices, counts, offsets, component types, modes, sampler
    codes, texture and node indices, children) written as N.0: JSON Schema's
    integer is any number with a zero fractional part."""
    a = Asset()
    m = textured(a)
    parent = a.node(children=[a.node(mesh=a.quad(m))])
    a.scene([parent])
    a.finish_buffer(OCTET + base64.b64encode(a.pad()).decode())
    a.g = _floats(a.g)
    write(d + "/integers_as_floats.gltf", a.json_text())


@case
def data_uri_percent_encoded(d):
    """Buffer and image as data URIs without ;base64: RFC 2397's percent-encoded
    bytes (unreserved characters as themselves, every other byte %XX)."""
    a = Asset()
    m = textured(a)
    img = a.g["images"][0]
    raw = base64.b64decode(img["uri"].split(",", 1)[1])
    img["uri"] = "data:image/png," + urllib.parse.quote(raw, safe="")
    a.scene([a.node(mesh=a.quad(m))])
    a.finish_buffer("data:application/octet-stream," + urllib.parse.quote(a.pad(), safe=""))
    write(d + "/data_uri_percent_encoded.gltf", a.json_text())


@case
def animation_input_no_buffer_view(d):
    """A rotation animation whose input accessor has no bufferView: two keys, both
    at t = 0 (zeros). prism holds the last key (90 degrees about z) at every time."""
    a = Asset()
    n = a.node(mesh=a.quad(textured(a)))
    t = a.accessor(None, FLOAT, "SCALAR", 2, minmax=([0.0], [0.0]))
    s = math.sin(math.radians(45))
    r = a.plain([(0.0, 0.0, 0.0, 1.0), (0.0, 0.0, s, s)], FLOAT, "VEC4")
    a.add("animations", {"name": "snap", "samplers": [{"input": t, "output": r}],
                         "channels": [{"sampler": 0, "target": {"node": n, "path": "rotation"}}]})
    a.scene([n])
    a.write_gltf(d + "/animation_input_no_buffer_view.gltf")


def make(d):
    for fn in CASES:
        fn(d)
