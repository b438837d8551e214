"""Cubes fitted from Python are the files `prism fit` writes (the same bytes),
and evaluate() gives `prism eval --csv`'s round trips."""
import numpy as np

from conftest import cli_error_line, prism, run_cli


def test_sigmoid_fit_equals_cli(tmp_path):
    run_cli("fit", "--model", "sigmoid", "--space", "wrgb", "--lattice", "6", "--illuminant", "D50", "-o", tmp_path / "cli.cube")
    fractions = []
    cube = prism.fit_sigmoid_cube(space="wrgb", lattice=6, illuminant="D50", progress=fractions.append)
    cube.save(str(tmp_path / "py.cube"))
    assert (tmp_path / "py.cube").read_bytes() == (tmp_path / "cli.cube").read_bytes()
    assert "sigmoid wrgb 6^3 under D50" in cube.report
    assert all(0 <= f <= 1 for f in fractions)


def test_moment_fit_from_arrays_equals_cli(tmp_path, cc3):
    opts = ["--lattice", "6", "--max-coefficients", "16", "--structure", "uniform", "--metamer-tolerance", "1e-4"]
    run_cli("fit", "--model", "moment", "--constraints", cc3, *opts, "-o", tmp_path / "cli.cube")
    wl, values, names = prism.read_spectra(str(cc3))
    assert values.shape == (3, len(wl))
    cube = prism.fit_moment_cube(wl, values, names, source=str(cc3), lattice=6, max_coefficients=16,
                                 structure="uniform", metamer_tolerance=1e-4, threads=1)
    cube.save(str(tmp_path / "py.cube"))
    assert (tmp_path / "py.cube").read_bytes() == (tmp_path / "cli.cube").read_bytes()
    assert [n for n, _ in cube.constraints] == names

    # evaluate() against prism eval --csv, number for number.
    _, out, _ = run_cli("eval", "--constraints", cc3, "--cube", tmp_path / "cli.cube", "--illuminants", "D65,FL11,A", "--csv")
    rows = [l.split(",") for l in out.strip().splitlines()[1:]]
    [r] = prism.evaluate(wl, values, names, cubes=[cube], illuminants="D65,FL11,A")
    for _, constraint, seeded, il, de in rows:
        i, j = r["constraints"].index(constraint), r["illuminants"].index(il)
        assert "%.6f" % r["delta_e00"][i, j] == de
        assert bool(int(seeded)) == r["seeded"][i]


def test_fit_errors_are_the_cli_messages(cc3):
    cases = [
        (dict(lattice=1), ["--lattice", "1"]),
        (dict(max_storage_de=-1), ["--max-storage-de", "-1"]),
        (dict(structure="octree"), ["--structure", "octree"]),
        (dict(keep="nobody"), ["--keep", "nobody"]),
        (dict(illuminant="D66"), ["--illuminant", "D66"]),
    ]
    wl, values, names = prism.read_spectra(str(cc3))
    for kwargs, argv in cases:
        expected = cli_error_line("fit", "--model", "moment", "--constraints", cc3, "--lattice", "4", *argv, "-o", "/tmp/x.cube")
        try:
            prism.fit_moment_cube(wl, values, names, source=str(cc3), **{"lattice": 4, **kwargs})
        except prism.Error as e:
            assert str(e) == expected, (kwargs, str(e), expected)
        else:
            raise AssertionError(f"{kwargs}: no prism.Error")
    # Arrays are checked as a spectra CSV is.
    bad = values.copy()
    bad[1, 3] = -0.5
    for args in [(wl[::-1], values, names), (wl, bad, names), (wl, values, ["a", "a", "b"]), (wl, values[:, :5], names)]:
        try:
            prism.fit_moment_cube(*args, lattice=4)
        except prism.Error as e:
            assert str(e).startswith("constraints: ")
        else:
            raise AssertionError("no prism.Error")
