"""The two examples run headless (Agg) as they are, with small settings, and
write their figures."""
import os
import subprocess
import sys

from conftest import BUILD, REPO


def run_example(name, *args, tmp_path):
    env = dict(os.environ, PYTHONPATH=str(BUILD / "python"), MPLBACKEND="Agg")
    env.pop("DISPLAY", None)
    out = tmp_path / (name + ".png")
    r = subprocess.run([sys.executable, str(REPO / "examples" / (name + ".py")), "-o", str(out), *args],
                       capture_output=True, text=True, env=env, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10000 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return r.stdout


def test_figure5_atlas(tmp_path):
    out = run_example("figure5_atlas", "--columns", "4", "--lattice", "6", tmp_path=tmp_path)
    assert "Table 1 mean" in out


def test_metamerism(tmp_path):
    out = run_example("metamerism", "--spp", "2", "--res", "90x60", "--illuminants", "D65,FL11",
                      "--patches", "dark skin,blue sky", tmp_path=tmp_path)
    assert "FL11: rendered" in out
