"""Colorimetry from Python against `prism spectrum --csv` and the published
CIEDE2000 test pairs (Sharma, Wu & Dalal 2005)."""
import csv
import io

import numpy as np
import pytest

from conftest import COLORCHECKER, REPO, cli_error_line, prism, run_cli


def test_colorimetry_equals_prism_spectrum():
    _, out, _ = run_cli("spectrum", COLORCHECKER, "--illuminant", "D65,FL11,A", "--csv")
    wl, values, names = prism.read_spectra(str(COLORCHECKER))
    r = prism.colorimetry(wl, values, names, illuminants=["D65", "FL11", "A"])
    for row in csv.DictReader(io.StringIO(out)):
        i, c = r["illuminants"].index(row["illuminant"]), r["names"].index(row["name"])
        for key, arr in (("X", r["xyz"][i, c, 0]), ("Y", r["xyz"][i, c, 1]), ("L", r["lab"][i, c, 0]),
                         ("b", r["lab"][i, c, 2]), ("srgb_g", r["srgb"][i, c, 1]), ("wrgb_r", r["wrgb"][i, c, 0])):
            assert "%.9g" % arr == row[key]
    # The single-spectrum functions agree with the table.
    assert np.array_equal(prism.spectrum_to_xyz(wl, values, "FL11"), r["xyz"][1])
    assert np.array_equal(prism.spectrum_to_lab(wl, values[3], "A"), r["lab"][2, 3])
    assert np.array_equal(prism.spectrum_to_rgb(wl, values, "D65", "wrgb"), r["wrgb"][0])


def test_ciede2000_sharma_pairs():
    rows = list(csv.reader(l for l in (REPO / "uplift/data/ciede2000_sharma2005_pairs.csv").read_text().splitlines()
                           if l and not l.startswith("#")))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert len(data) >= 30
    de = prism.ciede2000(data[:, 0:3], data[:, 3:6])
    assert np.allclose(de, data[:, 6], atol=1e-4)
    assert isinstance(prism.ciede2000([50, 2.6772, -79.7751], [50, 0, -82.7485]), float)


def test_illuminants_and_white():
    d65 = prism.illuminant("d65")
    assert d65.name == "D65" and d65.grid.shape == (471,)
    assert np.isclose(d65.white[1], 1.0)
    flat = prism.spectrum_to_rgb([360, 830], [0.25, 0.25], "FL11")
    assert np.allclose(flat, 0.25, atol=1e-9)
    assert len(prism.table1_illuminants()) == 24
    with pytest.raises(prism.Error) as e:
        prism.illuminant("D66")
    assert str(e.value) == cli_error_line("spectrum", COLORCHECKER, "--illuminant", "D66")
