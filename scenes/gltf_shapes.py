"""Mesh shapes shared by the scene generators (scenes/default,
tests/reference/scenes): each returns flat lists (positions, normals, uvs,
indices) ready for a glTF buffer."""
import math


def box(sx, sy, sz):
    """The box |x| <= sx, |y| <= sy, |z| <= sz: 6 faces, 4 vertices each, outward normals."""
    pos, nrm, uv, idx = [], [], [], []
    faces = [((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
             ((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1))]
    for n, u, v in faces:
        base = len(pos) // 3
        for (a, b), (tu, tv) in zip([(-1, -1), (1, -1), (1, 1), (-1, 1)], [(0, 1), (1, 1), (1, 0), (0, 0)]):
            p = [n[i] + a * u[i] + b * v[i] for i in range(3)]
            pos += [p[0] * sx, p[1] * sy, p[2] * sz]
            nrm += list(n)
            uv += [tu, tv]
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, uv, idx


def sphere(r, slices, stacks, digits=None):
    """A UV sphere of radius r; positions and normals rounded to `digits` if given."""
    keep = (lambda x: x) if digits is None else (lambda x: round(x, digits))
    pos, nrm, uv, idx = [], [], [], []
    for j in range(stacks + 1):
        th = math.pi * j / stacks
        for i in range(slices + 1):
            ph = 2 * math.pi * i / slices
            n = (math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph))
            pos += [keep(r * c) for c in n]
            nrm += [keep(c) for c in n]
            uv += [i / slices, j / stacks]
    for j in range(stacks):
        for i in range(slices):
            a = j * (slices + 1) + i
            b = a + slices + 1
            idx += [a, b, a + 1, a + 1, b, b + 1]
    return pos, nrm, uv, idx
