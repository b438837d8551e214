#!/usr/bin/env python3
"""Writes the hostile-input files of tests/cli/hostile/ (docs/DESIGN.md,
"Error policy").
Pure Python, deterministic. The three good_*.cube files are inputs (small
cubes fitted once with `prism fit --res 2`, see tests/README.md); every
damaged cube is derived from them, re-checksummed (XXH64, implemented here)
where the damage must get past the checksum to the check it targets.

Run: python3 tests/cli/hostile/make_hostile.py
"""
import base64, json, os, struct, sys, zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write(rel, data):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(path, "wb") as f:
        f.write(data)


# --- XXH64 (seed 0), as in the cube format -------------------------------------
M64 = (1 << 64) - 1
P1, P2, P3, P4, P5 = (11400714785074694791, 14029467366897019727, 1609587929392839161,
                      9650029242287828579, 2870177450012600261)


def rotl(x, r):
    return ((x << r) | (x >> (64 - r))) & M64


def xxh64(data, seed=0):
    n, i = len(data), 0

    def rnd(acc, lane):
        acc = (acc + lane * P2) & M64
        return (rotl(acc, 31) * P1) & M64

    def merge(acc, val):
        acc ^= rnd(0, val)
        return (acc * P1 + P4) & M64

    if n >= 32:
        v = [(seed + P1 + P2) & M64, (seed + P2) & M64, seed, (seed - P1) & M64]
        while i + 32 <= n:
            for k in range(4):
                v[k] = rnd(v[k], struct.unpack_from("<Q", data, i + 8 * k)[0])
            i += 32
        h = (rotl(v[0], 1) + rotl(v[1], 7) + rotl(v[2], 12) + rotl(v[3], 18)) & M64
        for k in range(4):
            h = merge(h, v[k])
    else:
        h = (seed + P5) & M64
    h = (h + n) & M64
    while i + 8 <= n:
        h ^= rnd(0, struct.unpack_from("<Q", data, i)[0])
        h = (rotl(h, 27) * P1 + P4) & M64
        i += 8
    if i + 4 <= n:
        h ^= (struct.unpack_from("<I", data, i)[0] * P1) & M64
        h = (rotl(h, 23) * P2 + P3) & M64
        i += 4
    while i < n:
        h ^= (data[i] * P5) & M64
        h = (rotl(h, 11) * P1) & M64
        i += 1
    h ^= h >> 33
    h = (h * P2) & M64
    h ^= h >> 29
    h = (h * P3) & M64
    h ^= h >> 32
    return h


def resum(body):
    """A cube file body (without checksum) plus its XXH64."""
    return body + struct.pack("<Q", xxh64(body))


# --- cubes ------------------------------------------------------------------
def cube(name):
    return open(os.path.join(HERE, "cube", name), "rb").read()


good = cube("good_sigmoid_srgb.cube")
moment = cube("good_moment_srgb.cube")
assert xxh64(good[:-8]) == struct.unpack("<Q", good[-8:])[0], "XXH64 implementation disagrees with prism"


def patched(src, offset, fmt, value):
    body = bytearray(src[:-8])
    struct.pack_into(fmt, body, offset, value)
    return resum(bytes(body))


write("cube/empty.cube", b"")
write("cube/truncated_header.cube", good[:20])
write("cube/truncated_payload.cube", good[:len(good) // 2 + 20])
write("cube/truncated_moment.cube", moment[:-40])
flipped = bytearray(good)
flipped[len(good) - 40] ^= 0x10  # a payload byte: the checksum no longer holds
write("cube/corrupted.cube", bytes(flipped))
write("cube/bad_magic.cube", b"PRISMCUX" + good[8:])
write("cube/png_renamed.cube", b"\x89PNG\r\n\x1a\n" + b"\0" * 64)
write("cube/future_version.cube", patched(good, 8, "<I", 9))
write("cube/unknown_model.cube", patched(good, 12, "<B", 7))
write("cube/unknown_space.cube", patched(good, 13, "<B", 5))
write("cube/res1.cube", patched(good, 16, "<I", 1))
write("cube/res100000.cube", patched(good, 16, "<I", 100000))
# the sigmoid file relabelled as a moment cube (and the reverse): valid container, wrong payload
write("cube/sigmoid_labelled_moment.cube", patched(good, 12, "<B", 2))
write("cube/moment_labelled_sigmoid.cube", patched(moment, 12, "<B", 1))
# header says the illuminant name is 4 GiB long
write("cube/huge_name.cube", patched(good, 28, "<I", 0xFFFFFFF0))
# payload length field far beyond the file
name_len = struct.unpack_from("<I", good, 28)[0]
set_off = 32 + name_len
set_len = struct.unpack_from("<I", good, set_off)[0]
pay_off = set_off + 4 + set_len
write("cube/huge_payload.cube", patched(good, pay_off, "<Q", 1 << 62))
# a NaN coefficient in a correctly checksummed sigmoid payload
write("cube/nan_coefficient.cube", patched(good, pay_off + 8, "<f", float("nan")))
# moment payload: K = 2^31 constraints declared
m_name = struct.unpack_from("<I", moment, 28)[0]
m_set_off = 32 + m_name
m_pay_off = m_set_off + 4 + struct.unpack_from("<I", moment, m_set_off)[0]
write("cube/moment_huge_count.cube", patched(moment, m_pay_off + 8, "<I", 0x7FFFFFFF))

# --- moment cube format v3: hostile octrees ---------------------------------------
# Synthetic files (res 2: one top voxel, no constraints) whose octree section
# is damaged; each must be refused with one line before anything is allocated.
def v3_moment(tree, depth=20, structure=1):
    payload = struct.pack("<I", 0) + struct.pack("<BB", structure, depth) + tree + struct.pack("<Q", 0)
    ill = b"D65"
    body = (b"PRISMCUB" + struct.pack("<IBBH", 3, 2, 0, 0) + struct.pack("<I", 2) + struct.pack("<d", 0.1) +
            struct.pack("<I", len(ill)) + ill + struct.pack("<I", 0) + struct.pack("<Q", len(payload)) + payload)
    return resum(body)


def voxel(index, nodes):
    out = struct.pack("<II", index, len(nodes))
    for children in nodes:
        out += struct.pack("<8i", *children)
    return out


def tree(*voxels):
    return struct.pack("<I", len(voxels)) + b"".join(voxels)


LEAVES = [0] * 8
write("cube/v3_bad_child.cube", v3_moment(tree(voxel(0, [[7, 0, 0, 0, 0, 0, 0, 0], LEAVES]))))
write("cube/v3_cycle.cube", v3_moment(tree(voxel(0, [[1, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 1, 0, 0, 0, 0]]))))
write("cube/v3_back_edge.cube", v3_moment(tree(voxel(0, [[1, 0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0, -3]]))))
write("cube/v3_two_parents.cube", v3_moment(tree(voxel(0, [[1, 1, 0, 0, 0, 0, 0, 0], LEAVES]))))
write("cube/v3_depth_bomb.cube", v3_moment(tree(voxel(0, [[j + 1, 0, 0, 0, 0, 0, 0, 0] for j in range(40)] + [LEAVES]))))
write("cube/v3_depth_limit.cube", v3_moment(tree(voxel(0, [LEAVES])), depth=99))
write("cube/v3_node_count.cube", v3_moment(struct.pack("<I", 1) + struct.pack("<II", 0, 1000000) + bytes(64)))
write("cube/v3_voxel_outside.cube", v3_moment(tree(voxel(5, [LEAVES]))))
write("cube/v3_refined_uniform.cube", v3_moment(tree(voxel(0, [LEAVES])), structure=0))


# --- moment cube format v4: the learned basis -----------------------------------
# res 2, no constraints, uniform: the basis section (u8 flag, 471 x 8 f32),
# then 8 points of one representation each: count 0 and 8 binary16 (a code).
def v4_moment(flag, table, halves):
    rep = struct.pack("<iB", -1, 0) + struct.pack("<8H", *halves)
    payload = (struct.pack("<I", 0) + struct.pack("<BB", 0, 0) + struct.pack("<I", 0) + struct.pack("<B", flag) + table +
               struct.pack("<Q", 8) + struct.pack("<8I", *([1] * 8)) + rep * 8)
    ill = b"D65"
    body = (b"PRISMCUB" + struct.pack("<IBBH", 4, 2, 0, 0) + struct.pack("<I", 2) + struct.pack("<d", 0.1) +
            struct.pack("<I", len(ill)) + ill + struct.pack("<I", 0) + struct.pack("<Q", len(payload)) + payload)
    return resum(body)


FLAT = [1.0 / 1024] + [0.0] * 7  # T_0 flat (res 2: 1 / 2^10), the rest 0
GREY = [0x6000] + [0] * 7        # h_0 = 512 (binary16 0x6000): the grey 0.5
write("cube/good_v4_basis.cube", v4_moment(1, struct.pack("<%df" % (471 * 8), *(FLAT * 471)), GREY))
write("cube/v4_code_without_basis.cube", v4_moment(0, b"", GREY))
write("cube/v4_basis_nan.cube", v4_moment(1, struct.pack("<%df" % (471 * 8), *([float("nan")] + FLAT[1:] + FLAT * 470)), GREY))
write("cube/v4_code_infinite.cube", v4_moment(1, struct.pack("<%df" % (471 * 8), *(FLAT * 471)), [0x7C00] + [0] * 7))
write("cube/v4_basis_truncated.cube", v4_moment(1, struct.pack("<100f", *([0.0] * 100)), GREY))

# --- spectra CSV (prism spectrum) ----------------------------------------------
write("csv/missing_column.csv", "wavelength_nm,a,b\n400,0.1,0.2\n410,0.1\n420,0.1,0.2\n")
write("csv/non_increasing.csv", "wavelength_nm,a\n400,0.1\n410,0.2\n410,0.3\n420,0.4\n")
write("csv/decreasing.csv", "wavelength_nm,a\n400,0.1\n420,0.2\n410,0.3\n")
write("csv/nan.csv", "wavelength_nm,a\n400,0.1\n410,nan\n420,0.3\n")
write("csv/inf.csv", "wavelength_nm,a\n400,0.1\n410,inf\n420,0.3\n")
write("csv/negative.csv", "wavelength_nm,a\n400,0.1\n410,-0.2\n420,0.3\n")
write("csv/not_a_number.csv", "wavelength_nm,a\n400,0.1\n410,0.2x\n420,0.3\n")
write("csv/duplicate_names.csv", "wavelength_nm,a,a\n400,0.1,0.1\n410,0.2,0.2\n")
write("csv/empty.csv", "")
# Observer / camera CSVs (issue 34): three sensitivity columns expected.
write("csv/observer_two_columns.csv", "wavelength_nm,x,y\n400,0.1,0.2\n500,0.3,0.4\n")
write("csv/observer_zero_column.csv", "wavelength_nm,x,y,z\n400,0.1,0,0.2\n500,0.3,0,0.4\n")
write("csv/observer_outside_range.csv", "wavelength_nm,x,y,z\n900,1,1,1\n1000,1,1,1\n")
write("csv/header_only.csv", "wavelength_nm,a\n")
write("csv/extra_column.csv", "wavelength_nm,a\n400,0.1\n410,0.2,0.5\n")
write("csv/html.csv", "<!DOCTYPE html>\n<html><body>404 Not Found</body></html>\n")

# --- RGB CSV (prism query) ------------------------------------------------------
write("rgb/nan.csv", "r,g,b\n0.5,0.5,0.5\nnan,0.2,0.3\n")
write("rgb/inf.csv", "r,g,b\n0.5,inf,0.5\n")
write("rgb/two_cells.csv", "r,g,b\n0.5,0.5\n")
write("rgb/bad_header.csv", "red,green,blue\n0.5,0.5,0.5\n")
write("rgb/not_a_number.csv", "r,g,b\n0.5,abc,0.5\n")
# out-of-gamut and negative: clamped by design (README), compared with the clamped rows
write("rgb/out_of_gamut.csv", "r,g,b\n-0.5,0.2,1.7\n-3,-3,-3\n2,2,2\n1e30,-1e30,0.5\n")
write("rgb/out_of_gamut_clamped.csv", "r,g,b\n0,0.2,1\n0,0,0\n1,1,1\n1,0,0.5\n")


# --- glTF ----------------------------------------------------------------------
def b64(data):
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode()


def triangle_gltf(positions=None, indices=(0, 1, 2), pos_accessor=None, idx_accessor=None, extra=None,
                  buffer_uri=None, nodes=None):
    pos = positions if positions is not None else [0, 0, 0, 1, 0, 0, 0, 1, 0]
    pbytes = struct.pack("<%df" % len(pos), *pos)
    ibytes = struct.pack("<%dI" % len(indices), *indices)
    data = pbytes + ibytes
    g = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
         "nodes": nodes if nodes is not None else [{"mesh": 0}],
         "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
         "buffers": [{"uri": buffer_uri if buffer_uri else b64(data), "byteLength": len(data)}],
         "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pbytes)},
                         {"buffer": 0, "byteOffset": len(pbytes), "byteLength": len(ibytes)}],
         "accessors": [dict({"bufferView": 0, "componentType": 5126, "count": len(pos) // 3, "type": "VEC3"},
                            **(pos_accessor or {})),
                       dict({"bufferView": 1, "componentType": 5125, "count": len(indices), "type": "SCALAR"},
                            **(idx_accessor or {}))]}
    if extra:
        g.update(extra)
    return g, data


def gltf(rel, g):
    write(rel, json.dumps(g, indent=1, sort_keys=True) + "\n")


gltf("gltf/good.gltf", triangle_gltf()[0])
gltf("gltf/bad_indices.gltf", triangle_gltf(indices=(0, 1, 7))[0])
gltf("gltf/wrong_position_type.gltf", triangle_gltf(pos_accessor={"type": "VEC2", "count": 4})[0])
gltf("gltf/wrong_component_type.gltf", triangle_gltf(pos_accessor={"componentType": 5121})[0])
gltf("gltf/float_indices.gltf", triangle_gltf(idx_accessor={"componentType": 5126})[0])
gltf("gltf/nan_position.gltf", triangle_gltf(positions=[0, 0, 0, float("nan"), 0, 0, 0, 1, 0])[0])
gltf("gltf/inf_position.gltf", triangle_gltf(positions=[0, 0, 0, 1, 0, 0, 0, float("inf"), 0])[0])
gltf("gltf/missing_buffer.gltf", triangle_gltf(buffer_uri="missing.bin")[0])
gltf("gltf/recursive_nodes.gltf", triangle_gltf(nodes=[{"children": [1]}, {"mesh": 0, "children": [0]}])[0])
gltf("gltf/self_child.gltf", triangle_gltf(nodes=[{"mesh": 0, "children": [0]}])[0])
deep = [{"children": [i + 1]} for i in range(2000)] + [{"mesh": 0}]
gltf("gltf/deep_nodes.gltf", triangle_gltf(nodes=deep)[0])
gltf("gltf/enormous_count.gltf", triangle_gltf(pos_accessor={"count": 1 << 40})[0])
gltf("gltf/count_past_view.gltf", triangle_gltf(pos_accessor={"count": 1000})[0])
g, data = triangle_gltf()
g["bufferViews"][1]["byteLength"] = 1 << 30
gltf("gltf/view_past_buffer.gltf", g)
g, data = triangle_gltf()
g["buffers"][0]["byteLength"] = 1 << 20
gltf("gltf/buffer_shorter_than_declared.gltf", g)
# a 6 KB data URI that holds fewer bytes than byteLength: the error names the
# buffer and both sizes, never the payload (run_case.sh also bounds the line length)
g, data = triangle_gltf()
g["buffers"][0]["uri"] = b64(data * 100)
g["buffers"][0]["byteLength"] = len(data) * 100 + 4096
gltf("gltf/buffer_data_uri_short_large.gltf", g)
g, data = triangle_gltf()
g["buffers"][0]["byteLength"] = len(data) - 8
gltf("gltf/buffer_data_uri_longer.gltf", g)
# a percent-encoded data URI (RFC 2397 without ;base64, valid since issue 33)
# of the wrong size: one line naming the buffer and both sizes (never read as a file)
g, data = triangle_gltf()
g["buffers"][0]["uri"] = "data:application/octet-stream," + "%00" * 2000
gltf("gltf/buffer_data_uri_not_base64.gltf", g)
# issue 33: the invalid neighbours of what the loader now reads leniently
g, data = triangle_gltf()
g["buffers"][0]["uri"] = "data:application/octet-stream," + "%00" * 40 + "%0G" + "%00" * 7
gltf("gltf/data_uri_bad_percent.gltf", g)
g, data = triangle_gltf()
g["meshes"][0]["primitives"][0]["indices"] = 1.5
gltf("gltf/index_not_integer.gltf", g)
g, data = triangle_gltf()
g["nodes"][0]["mesh"] = -1.0
gltf("gltf/index_negative_float.gltf", g)
g, data = triangle_gltf()
g["meshes"][0]["primitives"][0]["indices"] = 1.0  # the schema's integer written as 1.0: valid
g["accessors"][0]["count"] = 3.0
gltf("gltf/integers_as_floats.gltf", g)
# two animations; the first's key times go back (0, 1, 0.5): it is skipped with
# a warning, the second plays (the render does not need the broken one)
times = struct.pack("<3f", 0.0, 1.0, 0.5) + struct.pack("<2f", 0.0, 1.0)
moves = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 0, 0) + struct.pack("<6f", 0, 0, 0, 0, 1, 0)
g, data = triangle_gltf()
base = len(data)
data = data + times + moves
g["buffers"][0] = {"uri": b64(data), "byteLength": len(data)}
g["bufferViews"] += [{"buffer": 0, "byteOffset": base, "byteLength": 12}, {"buffer": 0, "byteOffset": base + 12, "byteLength": 8},
                     {"buffer": 0, "byteOffset": base + 20, "byteLength": 36}, {"buffer": 0, "byteOffset": base + 56, "byteLength": 24}]
g["accessors"] += [{"bufferView": 2, "componentType": 5126, "count": 3, "type": "SCALAR", "min": [0], "max": [1]},
                   {"bufferView": 3, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                   {"bufferView": 4, "componentType": 5126, "count": 3, "type": "VEC3"},
                   {"bufferView": 5, "componentType": 5126, "count": 2, "type": "VEC3"}]
g["animations"] = [{"name": "backwards", "samplers": [{"input": 2, "output": 4}],
                    "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]},
                   {"name": "good", "samplers": [{"input": 3, "output": 5}],
                    "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]}]
gltf("gltf/animation_times_not_increasing.gltf", g)
# material extensions of issue 33 with values outside their ranges: one line each
g, data = triangle_gltf(extra={"extensionsUsed": ["KHR_materials_pbrSpecularGlossiness"]})
g["materials"] = [{"extensions": {"KHR_materials_pbrSpecularGlossiness": {"diffuseFactor": [1, 2, 0, 1]}}}]
g["meshes"][0]["primitives"][0]["material"] = 0
gltf("gltf/spec_gloss_bad_diffuse.gltf", g)
g, data = triangle_gltf(extra={"extensionsUsed": ["KHR_materials_volume_scatter"]})
g["materials"] = [{"extensions": {"KHR_materials_volume_scatter": {"scatterAnisotropy": 1.0}}}]
g["meshes"][0]["primitives"][0]["material"] = 0
gltf("gltf/volume_scatter_bad_anisotropy.gltf", g)


# prism:fluorescence (issue 34, docs/fluorescence.md): malformed spectra and
# re-radiation matrices, one line each; bdpt refuses a fluorescent scene.
def fluorescent_gltf(rel, fluorescence):
    g, _ = triangle_gltf()
    g["materials"] = [{"extras": {"prism:fluorescence": fluorescence}}]
    g["meshes"][0]["primitives"][0]["material"] = 0
    gltf(rel, g)


fluorescent_gltf("gltf/fluorescence_good.gltf", {})
fluorescent_gltf("gltf/fluorescence_negative_emission.gltf", {"emission": [[400, 1], [450, -1]]})
fluorescent_gltf("gltf/fluorescence_yield_above_one.gltf", {"quantum_yield": 1.5})
fluorescent_gltf("gltf/fluorescence_unknown_field.gltf", {"quantum_yeild": 0.5})
fluorescent_gltf("gltf/fluorescence_matrix_missing.gltf", {"matrix": "no_such_matrix.csv"})
for name, text in [("anti_stokes", "excitation_nm,absorptance,420,430\n440,0.5,0.01,0\n450,0.5,0,0\n"),
                   ("yield", "excitation_nm,absorptance,420,430\n340,0.5,0.04,0.02\n350,0.5,0,0\n"),
                   ("ragged", "excitation_nm,absorptance,420,430\n340,0.5,0.01\n350,0.5,0,0\n")]:
    write("gltf/fluorescence_matrix_%s.csv" % name, text)
    fluorescent_gltf("gltf/fluorescence_matrix_%s.gltf" % name, {"matrix": "fluorescence_matrix_%s.csv" % name})
g, data = triangle_gltf()
g["meshes"][0]["primitives"][0]["indices"] = 9
gltf("gltf/accessor_index_out_of_range.gltf", g)
g, data = triangle_gltf()
g["nodes"][0]["mesh"] = 3
gltf("gltf/mesh_index_out_of_range.gltf", g)
g, data = triangle_gltf(extra={"extensionsRequired": ["KHR_draco_mesh_compression"],
                               "extensionsUsed": ["KHR_draco_mesh_compression"]})
gltf("gltf/required_extension.gltf", g)
# URIs that leave the scene's folder (outside.bin exists one level up)
gltf("gltf/outside_uri.gltf", triangle_gltf(buffer_uri="../outside.bin")[0])
gltf("gltf/absolute_uri.gltf", triangle_gltf(buffer_uri="/etc/hostname")[0])
gltf("gltf/file_uri.gltf", triangle_gltf(buffer_uri="file:///etc/hostname")[0])
write("outside.bin", triangle_gltf()[1])
gltf("gltf/windows_uri.gltf", triangle_gltf(buffer_uri="C:\\Windows\\win.ini")[0])
gltf("gltf/encoded_absolute_uri.gltf", triangle_gltf(buffer_uri="%2Fetc%2Fhostname")[0])
gltf("gltf/remote_uri.gltf", triangle_gltf(buffer_uri="https://example.com/scene.bin")[0])
# an image whose PNG header declares 100000 x 100000 pixels
def png_header_only(w, h):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b""))
g, data = triangle_gltf()
g["images"] = [{"uri": "missing.png"}]
g["textures"] = [{"source": 0}]
g["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
g["meshes"][0]["primitives"][0]["material"] = 0
gltf("gltf/missing_image.gltf", g)
g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png_header_only(20000, 100)).decode()}]
gltf("gltf/huge_image.gltf", g)
g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png_header_only(16000, 16000)).decode()}]
gltf("gltf/huge_image_texels.gltf", g)
g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png_header_only(100, 20000)).decode()}]
gltf("gltf/huge_image_height.gltf", g)
g["images"] = [{"uri": "file:///etc/passwd"}]
gltf("gltf/image_absolute_uri.gltf", g)
g["images"] = [{"uri": "data:image/webp;base64," + base64.b64encode(bytes(range(256)) * 16).decode()}]
gltf("gltf/image_data_uri_unsupported.gltf", g)
# a 4x4 PNG whose IDAT chunk declares 2 GB (found by fuzz_gltf: stb_image
# allocates the declared chunk length before noticing the data is missing)
def png_huge_idat():
    def chunk(t, d, length=None):
        return (struct.pack(">I", len(d) if length is None else length) + t + d +
                struct.pack(">I", zlib.crc32(t + d) & 0xffffffff))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 4, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(b"\0" * 52), length=0x7A778018) + chunk(b"IEND", b""))
g["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png_huge_idat()).decode()}]
gltf("gltf/png_huge_idat.gltf", g)
# a 4x4 baseline JPEG header (SOI, SOF0) followed by a DHT segment that
# declares 16 KB in a file of a few dozen bytes
def jpeg_huge_segment():
    sof = struct.pack(">BHHB", 8, 4, 4, 3) + bytes([1, 0x11, 0, 2, 0x11, 1, 3, 0x11, 1])
    return (b"\xff\xd8" + b"\xff\xc0" + struct.pack(">H", 2 + len(sof)) + sof +
            b"\xff\xc4" + struct.pack(">H", 0x4000) + b"\0" * 20 + b"\xff\xd9")
g["images"] = [{"uri": "data:image/jpeg;base64," + base64.b64encode(jpeg_huge_segment()).decode()}]
gltf("gltf/jpeg_huge_segment.gltf", g)
g, data = triangle_gltf()
g["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": [2, -1, 0.5, 1]}, "emissiveFactor": [3, -2, 0.5]}]
g["meshes"][0]["primitives"][0]["material"] = 0
gltf("gltf/out_of_gamut_colour.gltf", g)
html = "<!DOCTYPE html>\n<html><head><title>Sign in</title></head><body>Please sign in to download.</body></html>\n"
write("gltf/html.glb", html)
write("gltf/html.gltf", html)
write("gltf/empty.gltf", "")
write("gltf/truncated_json.gltf", json.dumps(triangle_gltf()[0])[:200])
write("gltf/not_gltf.glb", b"PK\x03\x04" + b"\0" * 60)


def glb(js, bin_chunk, declared_length=None, json_len=None, bin_len=None):
    j = json.dumps(js).encode()
    j += b" " * ((4 - len(j) % 4) % 4)
    b = bin_chunk + b"\0" * ((4 - len(bin_chunk) % 4) % 4)
    body = (struct.pack("<II", json_len if json_len is not None else len(j), 0x4E4F534A) + j +
            struct.pack("<II", bin_len if bin_len is not None else len(b), 0x004E4942) + b)
    total = 12 + len(body)
    return struct.pack("<III", 0x46546C67, 2, declared_length if declared_length is not None else total) + body


g, data = triangle_gltf()
del g["buffers"][0]["uri"]
write("gltf/good.glb", glb(g, data))
write("gltf/glb_truncated.glb", glb(g, data)[:40])
write("gltf/glb_length_mismatch.glb", glb(g, data, declared_length=1 << 20))
write("gltf/glb_bin_past_end.glb", glb(g, data, bin_len=1 << 20))
write("gltf/glb_json_past_end.glb", glb(g, data, json_len=1 << 20))
v1 = bytearray(glb(g, data))
struct.pack_into("<I", v1, 4, 1)
write("gltf/glb_version1.glb", bytes(v1))


# --- issue 12: compressed meshes, WebP, quantization, variants, instancing -------------
# Built on the conformance corpus' writer and its embedded payloads (Draco and
# meshopt streams made by glTF Transform, WebP made by cwebp: see
# tests/data/gltf-conformance/blobs.py), each damaged in one way.
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(HERE, "..", "..", "data", "gltf-conformance"))
import blobs  # noqa: E402
import gltf_builder as gb  # noqa: E402


def glb_parts(data):
    jl = struct.unpack_from("<I", data, 12)[0]
    bl = struct.unpack_from("<I", data, 20 + jl)[0]
    return json.loads(data[20:20 + jl]), bytearray(data[28 + jl:28 + jl + bl])


def glb_pack(js, binary):
    return gb.glb_bytes(json.dumps(js, sort_keys=True).encode(), bytes(binary))


# Draco: the payload's bytes after its 11-byte header ("DRACO", version,
# encoder type and method, flags) replaced by a fixed pseudo-random pattern
# (the Draco decoder refuses it: checked with draco3dgltf 1.5.9).
js, binary = glb_parts(blobs.DRACO_CUBE_GLB)
dv = js["bufferViews"][js["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"]]
for i in range(dv["byteOffset"] + 11, dv["byteOffset"] + dv["byteLength"]):
    binary[i] = (i * 73 + 41) & 0xFF
write("gltf/draco_corrupt.glb", glb_pack(js, binary))
# Draco: an intact payload (24 vertices, 36 indices) whose accessors claim 30 vertices
js, binary = glb_parts(blobs.DRACO_CUBE_GLB)
for name in ("POSITION", "NORMAL", "TEXCOORD_0"):
    js["accessors"][js["meshes"][0]["primitives"][0]["attributes"][name]]["count"] = 30
write("gltf/draco_wrong_count.glb", glb_pack(js, binary))

# meshopt: the POSITION stream (bufferView 3, ATTRIBUTES) with its body
# garbled after the 0xA0 header byte, and cut to 40 of its 109 bytes (the
# decoder refuses it: checked with meshoptimizer.js 1.2.0)
js, binary = glb_parts(blobs.MESHOPT_CUBE_GLB)
ext = js["bufferViews"][3]["extensions"]["EXT_meshopt_compression"]
for i in range(ext["byteOffset"] + 1, ext["byteOffset"] + ext["byteLength"]):
    binary[i] = (i * 151 + 7) & 0xFF
ext["byteLength"] = 40
write("gltf/meshopt_corrupt.glb", glb_pack(js, binary))
# meshopt: the extension says 30 elements of 8 bytes, the view holds 24 (192 bytes)
js, binary = glb_parts(blobs.MESHOPT_CUBE_GLB)
js["bufferViews"][3]["extensions"]["EXT_meshopt_compression"]["count"] = 30
write("gltf/meshopt_count_mismatch.glb", glb_pack(js, binary))
# meshopt: the extension's byteStride 12 disagrees with the view's byteStride 8
js, binary = glb_parts(blobs.MESHOPT_CUBE_GLB)
js["bufferViews"][3]["extensions"]["EXT_meshopt_compression"]["byteStride"] = 12
write("gltf/meshopt_stride_mismatch.glb", glb_pack(js, binary))


def webp_texture_gltf(image_bytes, fallback=False):
    """The standard textured quad whose only texture is EXT_texture_webp (required)."""
    a = gb.Asset()
    a.use_extension("EXT_texture_webp", required=True)
    t = a.add("textures", {"extensions": {"EXT_texture_webp": {"source": a.image(image_bytes, "image/webp")}}})
    m = a.material({"pbrMetallicRoughness": {"baseColorTexture": {"index": t}}})
    a.scene([a.node(mesh=a.quad(m))])
    return a


def riff_webp(*chunks):
    body = b"".join(t + struct.pack("<I", len(p)) + p + b"\0" * (len(p) & 1) for t, p in chunks)
    return b"RIFF" + struct.pack("<I", 4 + len(body)) + b"WEBP" + body


# a lossless (VP8L) header declaring 16383 x 16383 texels (2.7e8 > 2^27) over 64 bytes of data
vp8l = bytes([0x2F]) + struct.pack("<I", (16383 - 1) | ((16383 - 1) << 14)) + bytes(range(64))
webp_texture_gltf(riff_webp((b"VP8L", vp8l))).write_gltf(os.path.join(HERE, "gltf/webp_bomb.gltf"))
# an extended (VP8X) header whose canvas is 20000 x 64 (VP8X allows 2^24 per side)
vp8x = bytes([0, 0, 0, 0]) + struct.pack("<I", 20000 - 1)[:3] + struct.pack("<I", 64 - 1)[:3]
webp_texture_gltf(riff_webp((b"VP8X", vp8x), (b"VP8L", vp8l))).write_gltf(
    os.path.join(HERE, "gltf/webp_bomb_side.gltf"))
# the valid 4x4 lossless WebP of the corpus cut after 30 of its 38 bytes
webp_texture_gltf(blobs.WEBP_LOSSLESS_4X4[:30]).write_gltf(os.path.join(HERE, "gltf/webp_truncated.gltf"))

# KHR_mesh_quantization: POSITION as normalized shorts (+-32767) whose min/max say +-100
a = gb.Asset()
a.use_extension("KHR_mesh_quantization", required=True)
pos = a.attr([(x * 32767, y * 32767, 0) for x, y, _ in gb.QUAD_POS], gb.SHORT, "VEC3", normalized=True)
a.g["accessors"][pos].update({"min": [-100, -100, 0], "max": [100, 100, 0]})
a.scene([a.node(mesh=a.add("meshes", {"primitives": [{"attributes": {"POSITION": pos}, "indices": a.indices(gb.QUAD_IDX)}]}))])
a.write_gltf(os.path.join(HERE, "gltf/quant_minmax_mismatch.gltf"))


def variants_gltf(mapping):
    a = gb.Asset()
    a.use_extension("KHR_materials_variants")
    mats = [a.material({"pbrMetallicRoughness": {"baseColorFactor": c}}) for c in ([0.5, 0.5, 0.5, 1.0], [1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0])]
    mesh = a.quad(mats[0])
    a.g["meshes"][mesh]["primitives"][0]["extensions"] = {"KHR_materials_variants": {"mappings": mapping}}
    a.g["extensions"] = {"KHR_materials_variants": {"variants": [{"name": "red paint"}, {"name": "blue paint"}]}}
    a.scene([a.node(mesh=mesh)])
    return a


variants_gltf([{"material": 1, "variants": [0]}, {"material": 7, "variants": [1]}]).write_gltf(
    os.path.join(HERE, "gltf/variants_missing_material.gltf"))
variants_gltf([{"material": 1, "variants": [0]}, {"material": 2, "variants": [5]}]).write_gltf(
    os.path.join(HERE, "gltf/variants_missing_variant.gltf"))

# required extensions prism cannot honour: Basis textures without a fallback
# source, and an extension that does not exist; the same one merely used
a = gb.Asset()
a.use_extension("KHR_texture_basisu", required=True)
t = a.add("textures", {"extensions": {"KHR_texture_basisu": {"source": a.image(b"\xabKTX 20\xbb\r\n\x1a\n" + bytes(68), "image/ktx2")}}})
a.scene([a.node(mesh=a.quad(a.material({"pbrMetallicRoughness": {"baseColorTexture": {"index": t}}})))])
a.write_gltf(os.path.join(HERE, "gltf/basisu_no_fallback.gltf"))
for name, required in (("required_fictional", True), ("optional_fictional", False)):
    a = gb.Asset()
    a.use_extension("EXT_fictional", required=required)
    a.scene([a.node(mesh=a.quad(), extensions={"EXT_fictional": {"level": 11}})])
    a.write_gltf(os.path.join(HERE, "gltf/%s.gltf" % name))

# EXT_mesh_gpu_instancing: 4 translations, 3 rotations
a = gb.Asset()
a.use_extension("EXT_mesh_gpu_instancing")
inst = {"TRANSLATION": a.plain([(-0.6, 0.6, 0.0), (0.6, 0.6, 0.0), (-0.6, -0.6, 0.0), (0.6, -0.6, 0.0)], gb.FLOAT, "VEC3"),
        "ROTATION": a.plain([(0.0, 0.0, 0.0, 1.0)] * 3, gb.FLOAT, "VEC4")}
a.scene([a.node(mesh=a.quad(), extensions={"EXT_mesh_gpu_instancing": {"attributes": inst}})])
a.write_gltf(os.path.join(HERE, "gltf/instancing_count_mismatch.gltf"))

# more payload damage: a Draco attribute id the payload does not have; a plain
# bufferView reading the meshopt fallback buffer (which has no data); the
# OCTAHEDRAL filter on a 2-byte stride (the extension allows 4 or 8)
js, binary = glb_parts(blobs.DRACO_CUBE_GLB)
js["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["TEXCOORD_0"] = 9
write("gltf/draco_missing_attribute.glb", glb_pack(js, binary))
# Draco: POSITION's accessor declared VEC2 (the decoder then yields 2
# floats per vertex; found by fuzz_gltf, issue 28)
js, binary = glb_parts(blobs.DRACO_CUBE_GLB)
js["accessors"][js["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]["type"] = "VEC2"
write("gltf/draco_position_vec2.glb", glb_pack(js, binary))
js, binary = glb_parts(blobs.MESHOPT_CUBE_GLB)
del js["bufferViews"][3]["extensions"]  # POSITION now reads buffer 1 directly: the fallback, no data
write("gltf/meshopt_fallback_read.glb", glb_pack(js, binary))
js, binary = glb_parts(blobs.MESHOPT_CUBE_GLB)
js["bufferViews"][2]["extensions"]["EXT_meshopt_compression"]["byteStride"] = 2
js["bufferViews"][2]["extensions"]["EXT_meshopt_compression"]["count"] = 48
write("gltf/meshopt_filter_stride.glb", glb_pack(js, binary))

# KHR_texture_transform's texCoord names TEXCOORD_3, which the primitive lacks
a = gb.Asset()
a.use_extension("KHR_texture_transform")
t = a.add("textures", {"source": a.image(gb.solid_png((255, 0, 0)))})
tex = {"index": t, "extensions": {"KHR_texture_transform": {"texCoord": 3}}}
a.scene([a.node(mesh=a.quad(a.material({"pbrMetallicRoughness": {"baseColorTexture": tex}})))])
a.write_gltf(os.path.join(HERE, "gltf/texture_transform_missing_texcoord.gltf"))

# EXT_mesh_gpu_instancing: a NaN translation
a = gb.Asset()
a.use_extension("EXT_mesh_gpu_instancing")
inst = {"TRANSLATION": a.plain([(0.0, 0.0, 0.0), (float("nan"), 0.0, 0.0)], gb.FLOAT, "VEC3")}
a.scene([a.node(mesh=a.quad(), extensions={"EXT_mesh_gpu_instancing": {"attributes": inst}})])
a.write_gltf(os.path.join(HERE, "gltf/instancing_nan.gltf"))

# a valid variants file, for --variant with an unknown name
variants_gltf([{"material": 1, "variants": [0]}, {"material": 2, "variants": [1]}]).write_gltf(
    os.path.join(HERE, "gltf/variants_good.gltf"))

# a .gltf starting with a UTF-8 byte order mark (invalid JSON for glTF: the
# error must say so rather than "not a glTF file")
write("gltf/bom.gltf", b"\xef\xbb\xbf" + (json.dumps(triangle_gltf()[0], indent=1, sort_keys=True) + "\n").encode())
# Numbers beyond a double's range (|x| > 1.8e308) in every numeric field
# class: JSON allows them, nlohmann's parser refuses them with its own
# exception type; the loader must name the file and the JSON pointer. The
# sentinel 7.25e+77 is replaced in the text (Python's json writes no 1e309).
OOR = 7.25e77


def oor_gltf(rel, g, value="1e309", binary=None):
    text = json.dumps(g, indent=1, sort_keys=True)
    assert text.count("7.25e+77") == 1, rel
    text = text.replace("7.25e+77", value)
    if binary is None:
        write(rel, text + "\n")
    else:
        write(rel, gb.glb_bytes(text.encode(), bytes(binary)))


def with_camera(cam):
    g, _ = triangle_gltf(nodes=[{"mesh": 0}, {"camera": 0, "translation": [0, 0, 3]}])
    g["scenes"][0]["nodes"] = [0, 1]
    g["cameras"] = [cam]
    return g


g = triangle_gltf(nodes=[{"mesh": 0, "translation": [OOR, 0, 0]}])[0]
oor_gltf("gltf/oor_translation.gltf", g)
g = triangle_gltf(nodes=[{"mesh": 0, "rotation": [0, 0, OOR, 1]}])[0]
oor_gltf("gltf/oor_rotation.gltf", g)
g = triangle_gltf(nodes=[{"mesh": 0, "scale": [1, OOR, 1]}])[0]
oor_gltf("gltf/oor_scale_negative.gltf", g, "-1e309")
g = triangle_gltf(nodes=[{"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, OOR, 0, 1]}])[0]
oor_gltf("gltf/oor_matrix.gltf", g, "2.5e400")
oor_gltf("gltf/oor_camera_znear.gltf", with_camera({"type": "perspective", "perspective": {"yfov": 0.7, "znear": OOR}}))
oor_gltf("gltf/oor_camera_yfov.gltf", with_camera({"type": "perspective", "perspective": {"yfov": OOR, "znear": 0.1}}))
oor_gltf("gltf/oor_camera_xmag.gltf", with_camera({"type": "orthographic", "orthographic": {"xmag": OOR, "ymag": 1, "znear": 0.1, "zfar": 10}}))
g = triangle_gltf()[0]
g["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, OOR, 1]}}]
g["meshes"][0]["primitives"][0]["material"] = 0
oor_gltf("gltf/oor_base_color_factor.gltf", g)
g["materials"] = [{"pbrMetallicRoughness": {"metallicFactor": OOR}}]
oor_gltf("gltf/oor_metallic_factor.gltf", g, "-1e309")
g["materials"] = [{"emissiveFactor": [OOR, 0, 0]}]
oor_gltf("gltf/oor_emissive_factor.gltf", g)
g = triangle_gltf(pos_accessor={"min": [0, 0, 0], "max": [1, OOR, 0]})[0]
oor_gltf("gltf/oor_accessor_max.gltf", g)
g = triangle_gltf(pos_accessor={"min": [OOR, 0, 0], "max": [1, 1, 0]})[0]
oor_gltf("gltf/oor_accessor_min.gltf", g, "-1e309")
g = triangle_gltf(pos_accessor={"count": OOR})[0]
oor_gltf("gltf/oor_accessor_count.gltf", g)
g = triangle_gltf(extra={"extensionsUsed": ["KHR_materials_ior"]})[0]
g["materials"] = [{"extensions": {"KHR_materials_ior": {"ior": OOR}}}]
g["meshes"][0]["primitives"][0]["material"] = 0
oor_gltf("gltf/oor_ext_ior.gltf", g)
g = triangle_gltf(nodes=[{"mesh": 0}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}],
                  extra={"extensionsUsed": ["KHR_lights_punctual"],
                         "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": OOR}]}}})[0]
g["scenes"][0]["nodes"] = [0, 1]
oor_gltf("gltf/oor_ext_light_intensity.gltf", g)
g = triangle_gltf(extra={"extensionsUsed": ["KHR_materials_emissive_strength"]})[0]
g["materials"] = [{"emissiveFactor": [1, 1, 1], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": OOR}}}]
g["meshes"][0]["primitives"][0]["material"] = 0
oor_gltf("gltf/oor_ext_emissive_strength.gltf", g)
# in a GLB's JSON chunk (the same parser, reached through the container)
g, data = triangle_gltf(nodes=[{"mesh": 0, "translation": [0, 0, OOR]}])
del g["buffers"][0]["uri"]
oor_gltf("gltf/oor_translation.glb", g, "1e309", binary=data)

print("wrote", HERE)


# --- skins, morph targets, animation (issue 33) -----------------------------------------
def skinned_gltf(joints=(0, 0, 0, 0) * 3, joint_type=5121, weights=(1.0, 0, 0, 0) * 3, skin_joints=(1,),
                 ibm_count=None, target_count=None):
    """The good triangle skinned to node 1 (identity bind), or damaged as asked."""
    g, data = triangle_gltf(nodes=[{"mesh": 0, "skin": 0}, {"translation": [0, 0, 0]}])
    data = bytearray(data)
    g["scenes"][0]["nodes"] = [0, 1]

    def add(blob, ctype, atype, count):
        while len(data) % 4:
            data.append(0)
        g["bufferViews"].append({"buffer": 0, "byteOffset": len(data), "byteLength": len(blob)})
        data.extend(blob)
        g["accessors"].append({"bufferView": len(g["bufferViews"]) - 1, "componentType": ctype, "count": count,
                               "type": atype})
        return len(g["accessors"]) - 1
    jfmt = {5121: "B", 5123: "H", 5126: "f"}[joint_type]
    j = add(struct.pack("<%d%s" % (len(joints), jfmt), *joints), joint_type, "VEC4", 3)
    w = add(struct.pack("<%df" % len(weights), *weights), 5126, "VEC4", 3)
    ident = [1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0]
    n_ibm = len(skin_joints) if ibm_count is None else ibm_count
    ibm = add(struct.pack("<%df" % (16 * n_ibm), *(ident * n_ibm)), 5126, "MAT4", n_ibm)
    prim = g["meshes"][0]["primitives"][0]
    prim["attributes"].update({"JOINTS_0": j, "WEIGHTS_0": w})
    if target_count is not None:
        prim["targets"] = [{"POSITION": add(struct.pack("<%df" % (3 * target_count), *([0.0] * 3 * target_count)),
                                            5126, "VEC3", target_count)}]
    g["skins"] = [{"joints": list(skin_joints), "inverseBindMatrices": ibm}]
    g["buffers"][0] = {"uri": b64(bytes(data)), "byteLength": len(data)}
    return g


gltf("gltf/skin_good.gltf", skinned_gltf())
gltf("gltf/skin_joint_not_a_node.gltf", skinned_gltf(skin_joints=(7,)))
gltf("gltf/skin_joints_float.gltf", skinned_gltf(joint_type=5126))
gltf("gltf/skin_joint_beyond_skin.gltf", skinned_gltf(joints=(3, 0, 0, 0) * 3))
gltf("gltf/skin_too_few_inverse_binds.gltf", skinned_gltf(skin_joints=(1, 0), ibm_count=1))
gltf("gltf/skin_negative_weight.gltf", skinned_gltf(weights=(1.0, 0, 0, 0, -1.0, 0, 0, 0, 1.0, 0, 0, 0)))
gltf("gltf/morph_target_count_mismatch.gltf", skinned_gltf(target_count=2))
