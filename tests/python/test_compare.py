"""prism.compare against `prism compare`: the table's rows (table.csv, same
formatting) and the images (DIR/<channel>-<illuminant>.exr, half float)."""
import csv
import io

import numpy as np

from conftest import REPO, prism, run_cli

BOOTH = REPO / "scenes" / "colorchecker-booth"


def test_compare_equals_cli(tmp_path):
    opts = ["--spp", "2", "--res", "40x30", "--illuminant", "D65,FL11", "--channels", "truth,moment,sigmoid"]
    run_cli("compare", BOOTH / "texture.gltf", "--truth", BOOTH / "materials.gltf", *opts, "-o", tmp_path)
    r = prism.compare(str(BOOTH / "texture.gltf"), truth=str(BOOTH / "materials.gltf"), spp=2, res=(40, 30),
                      illuminants=["D65", "FL11"], channels="truth,moment,sigmoid")
    assert r["reference"] == "truth" and r["channels"] == ["truth", "moment", "sigmoid"]
    rows = list(csv.DictReader(io.StringIO((tmp_path / "table.csv").read_text())))
    assert len(rows) == len(r["table"]) == 4
    for a, b in zip(rows, r["table"]):
        assert (a["channel"], a["illuminant"]) == (b["channel"], b["illuminant"])
        for k in ("mean_de00", "p95_de00", "max_de00"):
            assert a[k] == "%.6f" % b[k]
    for (channel, il), im in r["images"].items():
        ch = prism.read_exr(str(tmp_path / f"{channel}-{il}.exr"))["channels"]
        exr = np.stack([ch["R"], ch["G"], ch["B"]], -1)
        assert np.array_equal(exr, im.rgb.astype(np.float16).astype(np.float32)), (channel, il)
    assert r["delta_e00"][("sigmoid", "FL11")].shape == (30, 40)
