#!/usr/bin/env python3
"""`prism eval --plot` with 1, 2 and 3 cubes (issue 29): each panel holds the
measured spectrum, the moment round trip and one uplift curve per cube, in
that cube's legend colour, with that cube's own data (the curve of cube k in
an n-cube sheet equals the curve of the 1-cube sheet of cube k), and titles
say "not seeded" only for spectra some moment cube did not seed.
  check_plot.py PRISM SPECTRA.csv OUT_DIR"""
import re
import subprocess
import sys

prism, spectra, out = sys.argv[1:4]
cubes = ["builtin-moment-srgb", "builtin-sigmoid-srgb", "builtin-sigmoid-wrgb"]


def sheet(cs, name):
    path = f"{out}/{name}.svg"
    args = [prism, "eval", "--constraints", spectra, "--illuminants", "D65", "--plot", path]
    for c in cs:
        args += ["--cube", c]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    svg = open(path).read()
    legend = re.findall(r'<line x1="\d+" y1="18" x2="\d+" y2="18" stroke="([^"]+)"[^>]*/><text[^>]*>([^<]*)</text>', svg)
    panels = []
    for block in re.split(r'(?=<text x="\d+" y="\d+" font-size="11">)', svg)[1:]:
        title = re.match(r'<text[^>]*>([^<]*)</text>', block).group(1)
        curves = re.findall(r'<polyline fill="none" stroke="([^"]+)"[^>]*points="([^"]*)"', block)
        panels.append((title, curves))
    return legend, panels


fail = []
single = {c: sheet([c], f"one-{i}") for i, c in enumerate(cubes)}
for n in (1, 2, 3):
    legend, panels = sheet(cubes[:n], f"sheet-{n}")
    if len(legend) != 2 + n:
        fail.append(f"{n} cubes: {len(legend)} legend entries, expected {2 + n}")
    for k in range(n):
        if legend[2 + k][1] != f"uplift: {cubes[k]}":
            fail.append(f"{n} cubes: legend entry {2 + k} is '{legend[2 + k][1]}'")
    for p, (title, curves) in enumerate(panels):
        if len(curves) != 2 + n:
            fail.append(f"{n} cubes, panel '{title}': {len(curves)} curves, expected {2 + n}")
            continue
        for k in range(2 + n):
            if curves[k][0] != legend[k][0]:
                fail.append(f"{n} cubes, panel '{title}': curve {k} drawn in {curves[k][0]}, legend {legend[k][0]}")
        for k in range(n):
            own = single[cubes[k]][1][p][1][2][1]
            if curves[2 + k][1] != own:
                fail.append(f"{n} cubes, panel '{title}': curve of {cubes[k]} is not that cube's uplift")
        # The ColorChecker is the built-in moment cube's own constraint set;
        # only cyan, outside the sRGB cube, is not seeded.
        if ("not seeded" in title) != title.startswith("cyan"):
            fail.append(f"{n} cubes: panel titled '{title}'")
    if n >= 2 and all(len(c[1]) >= 4 and c[1][2][1] == c[1][3][1] for c in panels):
        fail.append(f"{n} cubes: every panel shows the same curve for two different cubes")
if fail:
    print("FAIL:\n  " + "\n  ".join(fail[:20]))
    sys.exit(1)
print(f"ok: sheets with 1, 2, 3 cubes, {len(panels)} panels each")
