#!/usr/bin/env python3
"""Writes the spectral OpenEXR files of tests/cli/hostile/exr/ (issue 17):
one good file of the layout of Fichet, Pacanowski & Wilkie (JCGT 2021) and
damaged ones that `prism spectrum-at` must refuse with one line. Pure Python:
uncompressed single-part scanline OpenEXR written byte by byte.

Run: python3 tests/cli/hostile/make_hostile_exr.py
"""
import math, os, struct

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "exr")
FLOAT = 2


def attr(name, type_, value):
    return name.encode() + b"\0" + type_.encode() + b"\0" + struct.pack("<i", len(value)) + value


def exr(width, height, channels, pixel, strings=(), sort=True):
    """channels: names (FLOAT); pixel(x, y, name) -> value. strings: (name, value)."""
    names = sorted(channels) if sort else list(channels)
    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", FLOAT, 0, 1, 1) for n in names) + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (attr("channels", "chlist", chlist) + attr("compression", "compression", b"\0") +
              attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box) +
              attr("lineOrder", "lineOrder", b"\0") + attr("pixelAspectRatio", "float", struct.pack("<f", 1)) +
              attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
              attr("screenWindowWidth", "float", struct.pack("<f", 1)))
    for k, v in strings:
        header += attr(k, "string", v.encode())
    head = struct.pack("<Ii", 20000630, 2) + header + b"\0"
    blocks = []
    for y in range(height):
        data = b"".join(struct.pack("<f", pixel(x, y, n)) for n in names for x in range(width))
        blocks.append(struct.pack("<ii", y, len(data)) + data)
    offsets, pos = [], len(head) + 8 * height
    for b in blocks:
        offsets.append(pos)
        pos += len(b)
    return head + b"".join(struct.pack("<Q", o) for o in offsets) + b"".join(blocks)


def write(name, data):
    os.makedirs(HERE, exist_ok=True)
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


LAYOUT = [("spectralLayoutVersion", "1.0"), ("emissiveUnits", "W.m^-2.sr^-1")]
WL = [400, 500, 600, 700]
S0 = ["S0.%d,000000nm" % w for w in WL]


def value(x, y, n):
    if n in "RGB":
        return 0.5
    digits = "".join(ch for ch in n[3:6] if ch.isdigit())
    return (x + 1) * 0.1 + y * 0.01 + float(digits or 0) / 1000.0


def main():
    rgb = ["R", "G", "B"]
    write("good_spectral.exr", exr(3, 2, rgb + S0, value, LAYOUT))
    write("missing_version.exr", exr(3, 2, rgb + S0, value, LAYOUT[1:]))
    write("missing_units.exr", exr(3, 2, rgb + S0, value, LAYOUT[:1]))
    write("wrong_version.exr", exr(3, 2, S0, value, [("spectralLayoutVersion", "2.7")] + LAYOUT[1:]))
    # Two channels of one wavelength: not strictly increasing.
    write("duplicate_wavelength.exr", exr(3, 2, S0 + ["S0.500nm"], value, LAYOUT))
    # The channel list out of name order: OpenEXR itself requires it sorted.
    write("unsorted_channels.exr", exr(3, 2, ["S0.700,000000nm", "S0.400,000000nm"], value, LAYOUT, sort=False))
    write("nan_value.exr", exr(3, 2, S0, lambda x, y, n: math.nan if (x, y, n) == (2, 1, S0[2]) else value(x, y, n), LAYOUT))
    write("inf_value.exr", exr(3, 2, S0, lambda x, y, n: math.inf if (x, y) == (0, 0) else value(x, y, n), LAYOUT))
    write("bad_wavelength_name.exr", exr(3, 2, S0 + ["S0.5x0nm"], value, LAYOUT))
    write("rgb_only.exr", exr(3, 2, rgb, value, LAYOUT))
    write("not_exr.exr", b"P3\n1 1\n255\n0 0 0\n")
    write("truncated.exr", exr(3, 2, S0, value, LAYOUT)[:-20])
    # Memory bombs OpenEXR would allocate for before finding the file short
    # (issue 28, found by tests/fuzz): a string attribute claiming 1.6 GB, a
    # chunk claiming 1.6 GB of pixel data, a line offset table of 65536
    # chunks in a file of a few hundred bytes.
    good = exr(3, 2, rgb + S0, value, LAYOUT)
    at = good.index(b"emissiveUnits\0string\0") + len(b"emissiveUnits\0string\0")
    write("attribute_past_end.exr", good[:at] + struct.pack("<i", 1634231040) + good[at + 4:])
    first_chunk = struct.unpack_from("<Q", good, len(good) - 2 * (8 + 3 * 4 * len(rgb + S0)) - 16)[0]
    write("chunk_past_end.exr", good[:first_chunk + 4] + struct.pack("<i", 1634231040) + good[first_chunk + 8:])
    box = struct.pack("<iiii", 0, 0, 2, 1)
    tall = good.replace(b"dataWindow\0box2i\0" + struct.pack("<i", 16) + box,
                        b"dataWindow\0box2i\0" + struct.pack("<i", 16) + struct.pack("<iiii", 0, 0, 2, 65535), 1)
    write("offsets_past_end.exr", tall)
    # A line offset near 2^64: the structure check must not wrap (found by
    # fuzz_env_map in that check itself; OpenEXR then refuses the file).
    table = len(good) - 2 * (8 + 3 * 4 * len(rgb + S0)) - 16
    write("offset_wraps.exr", good[:table] + struct.pack("<Q", 2**64 - 5) + good[table + 8:])


if __name__ == "__main__":
    main()
