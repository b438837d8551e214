#!/usr/bin/python3
"""The Python module against the C++ it wraps (issue 31's targets), in
rotated rounds, printing tables (a benchmark, not a test):

1. Cube.query of 10^6 RGBs at 360:830:5 (95 wavelengths) against the same
   lookups in C++ (build/bin/bench_query, the same RGBs), 1 thread and all.
2. prism.render of DamagedHelmet 640x360 16 spp against `prism render` with
   the same options, whole processes (start-up, load, render, write).

    bench/bench_python.py [BUILD_DIR] [ROUNDS] [query|render]
"""
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BUILD = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "build"
ROUNDS = int(sys.argv[2]) if len(sys.argv) > 2 else 3
sys.path.insert(0, str(BUILD / "python"))
import numpy as np  # noqa: E402

import prism  # noqa: E402

HELMET = REPO / "tests/data/models/DamagedHelmet/DamagedHelmet.gltf"
RENDER = dict(spp=16, res="640x360", threads=0)


def query_bench(tmp):
    rgb = np.random.default_rng(1).uniform(0, 1, size=(1_000_000, 3)).astype(np.float32)
    raw = Path(tmp) / "rgb.f32"
    rgb.tofile(raw)
    cube = prism.Cube.load("builtin-moment-srgb")
    cube.query(rgb[:1000])  # decode the cube once, as the C++ loop has it loaded
    lookups = rgb.shape[0] * 95
    py = {"1": [], "all": []}
    pyout = {"1": [], "all": []}
    cpp = {"1": [], "all": []}
    cppfresh = {"1": [], "all": []}
    result = np.full((rgb.shape[0], 95), 0.5, np.float32)  # out=: touched once (np.zeros would not), as the C++ output
    for _ in range(ROUNDS):
        out = subprocess.run([str(BUILD / "bin/bench_query"), "builtin-moment-srgb", str(raw), "1"],
                             capture_output=True, text=True, check=True).stdout
        for mode, t, s in re.findall(r"(warm|fresh) threads (\w+): ([\d.]+) s", out):
            (cpp if mode == "warm" else cppfresh)[t].append(float(s))
        for t, threads in (("1", 1), ("all", 0)):
            t0 = time.perf_counter()
            cube.query(rgb, "360:830:5", threads=threads)
            py[t].append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            cube.query(rgb, "360:830:5", threads=threads, out=result)
            pyout[t].append(time.perf_counter() - t0)
    print("\nCube.query of 10^6 RGBs x 95 wavelengths (builtin-moment-srgb), median of %d rounds" % ROUNDS)
    print("(C++ warm: bench_query's output allocated and touched before timing; C++ fresh: allocated in the")
    print(" timed region and first touched by the lookups. Python new: a new result array, against C++ warm")
    print(" and against C++ fresh; Python out=: into a touched array, against C++ warm.)")
    print("%-8s %12s %12s %12s %7s %7s %12s %7s" % ("threads", "C++ warm/s", "C++ fresh/s", "Python new", "/warm",
                                                  "/fresh", "Python out=", "/warm"))
    for t in ("1", "all"):
        c, cf = statistics.median(cpp[t]), statistics.median(cppfresh[t])
        p, q = statistics.median(py[t]), statistics.median(pyout[t])
        print("%-8s %12.4g %12.4g %12.4g %7.3f %7.3f %12.4g %7.3f" % (t, lookups / c, lookups / cf, lookups / p, c / p,
                                                                     cf / p, lookups / q, c / q))


def render_bench(tmp):
    argv = []
    for k, v in RENDER.items():
        argv += ["--" + k.replace("_", "-"), str(v)]
    cli_cmd = [str(BUILD / "bin/prism"), "render", str(HELMET), "-o", f"{tmp}/cli.exr", *argv]
    code = ("import sys; sys.path.insert(0, %r); import prism; prism.render(%r, o=%r, **%r)"
            % (str(BUILD / "python"), str(HELMET), f"{tmp}/py.exr", RENDER))
    py_cmd = [sys.executable, "-c", code]
    code_mem = ("import sys; sys.path.insert(0, %r); import prism; prism.render(%r, **%r)"
                % (str(BUILD / "python"), str(HELMET), RENDER))
    py_mem = [sys.executable, "-c", code_mem]
    times = {"prism render": [], "prism.render(o=...)": [], "prism.render()": []}
    for r in range(ROUNDS):
        order = list(times.items())
        order = order[r % 3:] + order[: r % 3]  # rotated rounds
        for name, _ in order:
            cmd = {"prism render": cli_cmd, "prism.render(o=...)": py_cmd, "prism.render()": py_mem}[name]
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            times[name].append(time.perf_counter() - t0)
    base = statistics.median(times["prism render"])
    print("\nDamagedHelmet 640x360 16 spp, whole process, median of %d rotated rounds" % ROUNDS)
    print("%-22s %10s %8s   %s" % ("", "seconds", "ratio", "rounds"))
    for name, t in times.items():
        print("%-22s %10.2f %8.3f   %s" % (name, statistics.median(t), statistics.median(t) / base,
                                          " ".join("%.2f" % x for x in t)))


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        print("machine load:", os.getloadavg())
        only = sys.argv[3] if len(sys.argv) > 3 else ""
        if only in ("", "query"):
            query_bench(tmp)
        if only in ("", "render"):
            render_bench(tmp)
