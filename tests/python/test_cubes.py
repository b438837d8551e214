"""Cube.query against `prism query`: the same CSV text, character for character
(the CSV prints %.7g, so equal text means equal floats to the CSV's precision;
the numbers themselves come from the same lookup, uplift_at)."""
import numpy as np
import pytest

from conftest import prism, run_cli


def csv_of(rgb, lambdas, refl):
    out = ["r,g,b" + "".join(",%g" % l for l in lambdas)]
    for v, r in zip(rgb, refl):
        out.append("%.9g,%.9g,%.9g" % tuple(v) + "".join(",%.7g" % x for x in r))
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("cube,interp", [("builtin-moment-srgb", "spectral"), ("builtin-sigmoid-srgb", "spectral"),
                                         ("builtin-sigmoid-srgb", "coeff"), ("builtin-sigmoid-wrgb", "coeff")])
def test_query_equals_cli_csv(tmp_path, cube, interp):
    rng = np.random.default_rng(7)
    # Inside, on and outside the cube (clamped), as float32 written exactly.
    rgb = rng.uniform(-0.2, 1.2, size=(300, 3)).astype(np.float32)
    rgb[:8] = [[0, 0, 0], [1, 1, 1], [0.5, 0.5, 0.5], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0.2, 0.4, 0.9], [1, 1, 0]]
    path = tmp_path / "rgb.csv"
    path.write_text("r,g,b\n" + "".join("%.9g,%.9g,%.9g\n" % tuple(v) for v in rgb))
    spec = "360:830:7"  # 68 wavelengths: the last group of 4 is padded
    _, out, _ = run_cli("query", "--cube", cube, "--rgb", path, "--wavelengths", spec, "--interp", interp)
    c = prism.Cube.load(cube)
    refl = c.query(rgb, spec, interp=interp)
    assert refl.dtype == np.float32 and refl.shape == (300, 68)
    lambdas = prism.Cube.wavelengths(spec)
    assert csv_of(rgb, lambdas, refl) == out
    # Any thread count, the same numbers (bit for bit).
    assert np.array_equal(c.query(rgb, spec, interp=interp, threads=1), refl)


def test_query_one_triple_and_array_wavelengths():
    c = prism.Cube.load("builtin-moment-srgb")
    one = c.query([0.3, 0.5, 0.2], np.array([450.0, 550.0, 650.0]))
    assert one.shape == (3,)
    grey = c.query([[0.5, 0.5, 0.5]], "400:700:50")
    assert np.allclose(grey, 0.5, atol=1e-3)


def test_cube_header_and_save(tmp_path):
    c = prism.Cube.load("builtin-moment-srgb")
    assert (c.model, c.space, c.res, c.illuminant) == ("moment", "srgb", 32, "D65")
    names = [n for n, s in c.constraints]
    assert len(names) == 24 and {s for _, s in c.constraints} <= {"seeded", "collision", "outside", "metamer"}
    names = [n for n, s in c.constraints if s == "seeded"]
    stored = c.stored_spectrum(names[0])
    assert stored.shape == (471,) and 0 <= stored.min() and stored.max() <= 1
    c.save(tmp_path / "m.cube")
    assert prism.Cube.load(str(tmp_path / "m.cube")).to_bytes() == c.to_bytes()
