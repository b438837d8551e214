"""Fixtures of the Python module's tests (tests/python/README.md): the built
module and the `prism` executable of the same build tree, and the repository."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("PRISM_BUILD_DIR", REPO / "build"))
PRISM = BUILD / "bin" / "prism"
sys.path.insert(0, str(BUILD / "python"))

import prism  # noqa: E402  (the module built in BUILD/python)

SCENE = REPO / "scenes" / "default" / "default.gltf"
COLORCHECKER = REPO / "uplift" / "data" / "reflectances" / "colorchecker_n_ohta.csv"


def run_cli(*args, check=True):
    """Runs the prism executable; returns (returncode, stdout, stderr)."""
    r = subprocess.run([str(PRISM), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"prism {' '.join(map(str, args))} failed: {r.stderr}")
    return r.returncode, r.stdout, r.stderr


def cli_error_line(*args):
    """The first line the CLI prints for a bad invocation, without 'prism: '."""
    rc, _, err = run_cli(*args, check=False)
    assert rc != 0, f"prism {args} succeeded"
    line = err.strip().splitlines()[0]
    return line[len("prism: "):] if line.startswith("prism: ") else line


@pytest.fixture(scope="session")
def cc3(tmp_path_factory):
    """Three ColorChecker patches as a spectra CSV (a fit of seconds)."""
    path = tmp_path_factory.mktemp("cc") / "cc3.csv"
    lines = [l for l in COLORCHECKER.read_text().splitlines() if not l.startswith("#")]
    path.write_text("\n".join(",".join(l.split(",")[:4]) for l in lines) + "\n")
    return path
