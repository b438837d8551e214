#!/usr/bin/env python3
"""Checks the source tree's layering (renderer/README.md, "Folders").

Every #include "..." of a file in common/, uplift/ or renderer/ must name a
file that exists and belong to the file's own folder or to one the table
below lets it use. A folder never includes a folder that depends on it, so
the table is a DAG, checked here too. Exits 1 with one line per violation.
"""
import os
import re
import sys

# folder -> the folders it may include (besides itself)
ALLOWED = {
    "common": set(),
    "uplift": {"common"},
    "renderer/base": {"common", "uplift"},
    "renderer/scene": {"renderer/base", "common", "uplift"},
    "renderer/bsdf": {"renderer/base", "common", "uplift"},
    "renderer/film": {"renderer/base", "common", "uplift"},
    "renderer/gltf": {"renderer/scene", "renderer/base", "common", "uplift"},
    "renderer/shading": {"renderer/bsdf", "renderer/scene", "renderer/base", "common", "uplift"},
    "renderer/lights": {"renderer/shading", "renderer/bsdf", "renderer/scene", "renderer/base", "common", "uplift"},
    "renderer/integrator": {"renderer/lights", "renderer/shading", "renderer/bsdf", "renderer/film", "renderer/scene",
                            "renderer/base", "common", "uplift"},
    "renderer/job": {"renderer/integrator", "renderer/lights", "renderer/shading", "renderer/bsdf", "renderer/film",
                     "renderer/gltf", "renderer/scene", "renderer/base", "common", "uplift"},
}


def folder_of(path):
    parts = path.split("/")
    if parts[0] == "renderer" and len(parts) > 2:
        return "renderer/" + parts[1]  # gltf/material_extensions/ is part of gltf/
    return parts[0] if len(parts) > 1 else ""


def acyclic(graph):
    state = {}

    def visit(n):
        if state.get(n) == 1:
            return False
        if state.get(n) == 2:
            return True
        state[n] = 1
        ok = all(visit(m) for m in graph.get(n, ()))
        state[n] = 2
        return ok

    return all(visit(n) for n in graph)


def main(root):
    errors = []
    if not acyclic(ALLOWED):
        errors.append("check_layering.py: the ALLOWED table has a cycle")
    for top in ("common", "uplift", "renderer"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".h", ".cpp")):
                    continue
                path = os.path.relpath(os.path.join(dirpath, name), root)
                mine = folder_of(path)
                if mine not in ALLOWED:
                    errors.append(f"{path}: folder {mine or top} is not in the layering table")
                    continue
                with open(os.path.join(root, path), encoding="utf-8") as f:
                    for lineno, line in enumerate(f, 1):
                        m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                        if not m:
                            continue
                        target = m.group(1)
                        if not os.path.exists(os.path.join(root, target)):
                            errors.append(f"{path}:{lineno}: includes {target}, which does not exist")
                            continue
                        theirs = folder_of(target)
                        if theirs != mine and theirs not in ALLOWED[mine]:
                            errors.append(f"{path}:{lineno}: {mine} may not include {target} ({theirs})")
    for e in errors:
        print(e)
    print(f"layering: {len(errors)} violation(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")))
