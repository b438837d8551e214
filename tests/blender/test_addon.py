"""The Blender add-on (blender/prism_render) in Debian's Blender: a small
scene rendered F12-style with the prism engine equals `prism render` of the
glTF the add-on exported, with the same command line (the same film: both
are prism's output for the same file and options); the AOV passes are in
Blender's render result; a missing executable is a clear report."""
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("PRISM_BUILD_DIR", REPO / "build"))
PRISM = BUILD / "bin" / "prism"
sys.path.insert(0, str(BUILD / "python"))
import prism  # noqa: E402

BLENDER = os.environ.get("BLENDER", "blender")


def blender(out, executable):
    r = subprocess.run([BLENDER, "-b", "--factory-startup", "-noaudio", "--python", str(Path(__file__).parent / "render_scene.py"),
                        "--", str(out), str(executable)], capture_output=True, text=True, timeout=600)
    return r.returncode, r.stdout + r.stderr


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    out = tmp_path_factory.mktemp("blender") / "frame.exr"
    rc, log = blender(out, PRISM)
    assert rc == 0 and "render_scene: done" in log, log
    yield out, log
    kept = re.search(r"^prism: kept (.*)$", log, re.M)
    if kept and kept.group(1).startswith(tempfile.gettempdir()):
        shutil.rmtree(kept.group(1), ignore_errors=True)


def test_render_equals_prism_of_the_export(rendered, tmp_path):
    out, log = rendered
    cmd = shlex.split(re.search(r"^prism: command: (.*)$", log, re.M).group(1))
    assert re.search(r"^prism: kept (.*)$", log, re.M)
    # prism itself on the exported glTF, the same options, another output.
    cmd[cmd.index("-o") + 1] = str(tmp_path / "cli.exr")
    subprocess.run([str(PRISM), *cmd[1:]], check=True, capture_output=True)
    cli = prism.read_exr(str(tmp_path / "cli.exr"))["channels"]
    ours = prism.read_exr(str(out))["channels"]
    combined = np.stack([ours["ViewLayer.Combined." + c] for c in "RGB"], -1)
    ref = np.stack([cli[c] for c in "RGB"], -1)
    assert combined.shape == (64, 96, 3)
    assert combined.mean() > 0.01
    # Within noise is the requirement; it is the same render, so equal.
    assert np.allclose(combined, ref, rtol=1e-6, atol=1e-7), np.abs(combined - ref).max()
    # The illuminant, camera and lamp carried over.
    assert "--illuminant FL11" in " ".join(cmd) and "--look-from" in cmd and "--spp" in cmd
    assert "--lighting-mode standard" in " ".join(cmd)
    assert "--integrator bdpt" in " ".join(cmd)  # the Integrator setting reaches prism


def test_aov_passes_present(rendered, tmp_path):
    out, log = rendered
    ch = prism.read_exr(str(out))["channels"]
    for name in ["ViewLayer.Albedo.R", "ViewLayer.Albedo.B", "ViewLayer.Depth.Z", "ViewLayer.Normal.X"]:
        assert name in ch, sorted(ch)
    cmd = shlex.split(re.search(r"^prism: command: (.*)$", log, re.M).group(1))
    cmd[cmd.index("-o") + 1] = str(tmp_path / "cli.exr")
    subprocess.run([str(PRISM), *cmd[1:]], check=True, capture_output=True)
    cli = prism.read_exr(str(tmp_path / "cli.exr"))["channels"]
    assert np.array_equal(ch["ViewLayer.Depth.Z"], cli["Z"])
    assert np.array_equal(ch["ViewLayer.Albedo.G"], cli["albedo.G"])


def test_missing_executable_is_a_clear_report(tmp_path):
    rc, log = blender(tmp_path / "x.exr", "/nonexistent/prism")
    assert "prism executable not found: /nonexistent/prism (set it in Preferences > Add-ons > prism)" in log, log
    assert "prism: command:" not in log  # nothing was run


def test_camera_carries_over(rendered):
    """The depth pass against the floor seen through Blender's camera
    (render_scene.py: at (0, -6.5, 2.6), tilted 1.2 rad about X, 50 mm lens
    on a 36 mm sensor, AUTO fit at 96x64): the planar depth of the floor
    plane z = 0 along the centre column, from Blender's conventions alone, so
    a wrong axis conversion or field of view fails."""
    out, _ = rendered
    depth = prism.read_exr(str(out))["channels"]["ViewLayer.Depth.Z"]
    w, h = 96, 64
    tan_x = 18.0 / 50.0  # AUTO fit, landscape: the sensor width spans the image width
    tan_y = tan_x * h / w
    a = 1.2
    forward = np.array([0, np.sin(a), -np.cos(a)])
    up = np.array([0, np.cos(a), np.sin(a)])
    eye = np.array([0, -6.5, 2.6])
    # Blender saves rows top first in the EXR, as prism does.
    for row in (20, 32, 44, 56):  # hits on the 6 m floor, between the sphere and the cube
        v = (1 - 2 * (row + 0.5) / h) * tan_y
        d = forward + v * up
        t = -eye[2] / d[2]  # along d, whose forward component is 1: the planar depth
        assert abs(depth[row, w // 2] - t) < 0.02 * t, (row, depth[row, w // 2], t)
