"""prism.render against `prism render`: the arrays equal the EXR the CLI writes
with the same options (values, spectral bins, AOVs), Image.save writes the
same bytes, and bad options raise prism.Error with the CLI's line."""
import numpy as np
import pytest

from conftest import SCENE, cli_error_line, prism, run_cli

OPTS = dict(spp=4, res=(48, 27), seed=3, illuminant="FL11", spectral="400:700:50",
            aov=["albedo", "normal", "depth", "uv", "material"], threads=2)
ARGV = ["--spp", "4", "--res", "48x27", "--seed", "3", "--illuminant", "FL11", "--spectral", "400:700:50",
        "--aov", "albedo,normal,depth,uv,material", "--threads", "2"]


@pytest.fixture(scope="module")
def cli_exr(tmp_path_factory):
    out = tmp_path_factory.mktemp("render") / "cli.exr"
    run_cli("render", SCENE, "-o", out, *ARGV)
    return out


def test_arrays_equal_cli_exr(cli_exr):
    im = prism.render(str(SCENE), **OPTS)
    exr = prism.read_exr(str(cli_exr))
    ch = exr["channels"]
    assert (im.width, im.height, im.spp) == (48, 27, 4) and exr["attributes"]["prism:spp"] == "4"
    assert np.array_equal(np.stack([ch["R"], ch["G"], ch["B"]], axis=-1), im.rgb)
    assert np.array_equal(im.wavelengths, np.arange(400, 701, 50))
    for i, nm in enumerate(im.wavelengths):
        name = "S0." + ("%.6f" % nm).replace(".", ",") + "nm"  # the layout's sample code, "S0.400,000000nm"
        assert np.array_equal(ch[name], im.spectral[..., i]), nm
    assert np.array_equal(np.stack([ch["albedo.R"], ch["albedo.G"], ch["albedo.B"]], -1), im.aov["albedo"])
    assert np.array_equal(np.stack([ch["N.X"], ch["N.Y"], ch["N.Z"]], -1), im.aov["normal"])
    assert np.array_equal(ch["Z"], im.aov["depth"])
    assert np.array_equal(np.stack([ch["UV.U"], ch["UV.V"]], -1), im.aov["uv"])
    assert np.array_equal(ch["IndexMA.X"], im.aov["material"])
    assert set(im.aov) == {"albedo", "normal", "depth", "uv", "material"}


def test_save_writes_the_cli_bytes(cli_exr, tmp_path):
    im = prism.render(str(SCENE), **OPTS)
    im.save(str(tmp_path / "py.exr"))
    assert (tmp_path / "py.exr").read_bytes() == cli_exr.read_bytes()
    assert (tmp_path / "py.png").read_bytes() == cli_exr.with_suffix(".png").read_bytes()
    # o= writes the files during the render, as -o does.
    prism.render(str(SCENE), o=str(tmp_path / "o.exr"), **OPTS)
    assert (tmp_path / "o.exr").read_bytes() == cli_exr.read_bytes()


def test_xyz_is_the_film(tmp_path):
    run_cli("render", SCENE, "-o", tmp_path / "x.exr", "--spp", "2", "--res", "32x18", "--xyz", "--uplift", "sigmoid")
    im = prism.render(str(SCENE), spp=2, res="32x18", xyz=True, uplift="sigmoid")
    ch = prism.read_exr(str(tmp_path / "x.exr"))["channels"]
    assert np.array_equal(np.stack([ch["R"], ch["G"], ch["B"]], -1), im.xyz)


def test_arrays_are_views():
    im = prism.render(str(SCENE), spp=1, res=(16, 9), spectral="450:650:100")
    for a in (im.xyz, im.rgb, im.spectral):
        assert a.base is not None and not a.flags.owndata and a.dtype == np.float32
    # The same buffer every time: a view, not a copy.
    assert im.xyz.__array_interface__["data"][0] == im.xyz.__array_interface__["data"][0]


BAD = [
    (dict(spp=0), ["--spp", "0"]),
    (dict(spp="many"), ["--spp", "many"]),
    (dict(res="640by360"), ["--res", "640by360"]),
    (dict(illuminant="D66"), ["--illuminant", "D66"]),
    (dict(uplift="neural"), ["--uplift", "neural"]),
    (dict(lighting_mode="watts"), ["--lighting-mode", "watts"]),
    (dict(look_from="1,2"), ["--look-from", "1,2"]),
    (dict(aov="albedo,glow"), ["--aov", "albedo,glow"]),
    (dict(spectral="300:900:5"), ["--spectral", "300:900:5"]),
    (dict(frames="5:2"), ["--frames", "5:2"]),
    (dict(tonemap="filmic"), ["--tonemap", "filmic"]),
    (dict(sppp=4), ["--sppp", "4"]),
    (dict(cube="/nonexistent.cube"), ["--cube", "/nonexistent.cube"]),
]


@pytest.mark.parametrize("kwargs,argv", BAD, ids=[next(iter(k)) for k, _ in BAD])
def test_bad_options_raise_the_cli_message(tmp_path, kwargs, argv):
    expected = cli_error_line("render", SCENE, *argv, "-o", tmp_path / "x.exr")
    with pytest.raises(prism.Error) as e:
        prism.render(str(SCENE), **kwargs)
    assert str(e.value) == expected


def test_missing_scene(tmp_path):
    expected = cli_error_line("render", tmp_path / "none.gltf", "-o", tmp_path / "x.exr")
    with pytest.raises(prism.Error, match="no such file") as e:
        prism.render(str(tmp_path / "none.gltf"))
    assert str(e.value) == expected
