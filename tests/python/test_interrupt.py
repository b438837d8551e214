"""Stopping a render: from another thread (StopToken), from the progress
callback, and by Ctrl-C (SIGINT) — each returns the image of the samples
done, with its spp, and that image is bit for bit the render of that spp."""
import os
import signal
import subprocess
import sys
import textwrap
import threading

import numpy as np

from conftest import BUILD, SCENE, prism

OPTS = dict(res=(64, 36), seed=5, threads=2)
MANY = 1 << 16  # far more samples than the test waits for


def test_stop_token_from_another_thread():
    token = prism.StopToken()
    fractions = []

    def progress(f):
        fractions.append(f)
        if f > 0 and not token.is_set():
            threading.Timer(0.2, token.set).start()

    im = prism.render(str(SCENE), spp=MANY, stop=token, progress=progress, **OPTS)
    assert im.stopped and not im.interrupted
    assert 0 < im.spp < MANY and im.spp % 8 == 0 and im.spp_requested == MANY
    assert fractions == sorted(fractions) and fractions[-1] < 1
    # Exact sums: the partial image is the render of that many samples.
    full = prism.render(str(SCENE), spp=im.spp, **OPTS)
    assert not full.stopped
    assert np.array_equal(full.xyz, im.xyz) and np.array_equal(full.rgb, im.rgb)


def test_progress_returning_false_stops():
    calls = []

    def progress(f):
        calls.append(f)
        return len(calls) < 3

    im = prism.render(str(SCENE), spp=MANY, progress=progress, **OPTS)
    assert im.stopped and 0 < im.spp < MANY


def test_progress_exception_propagates():
    def progress(f):
        raise KeyError("from the callback")

    try:
        prism.render(str(SCENE), spp=MANY, progress=progress, **OPTS)
    except KeyError as e:
        assert "from the callback" in str(e)
    else:
        raise AssertionError("the callback's exception was swallowed")


def test_ctrl_c_returns_the_partial_image(tmp_path):
    # SIGINT to a Python process rendering in its main thread, as Ctrl-C sends it.
    script = textwrap.dedent(f"""
        import os, signal, sys, threading
        sys.path.insert(0, {str(BUILD / 'python')!r})
        import prism
        started = threading.Event()
        def progress(f):
            if f > 0 and not started.is_set():
                started.set()
                threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT)).start()
        im = prism.render({str(SCENE)!r}, spp={MANY}, progress=progress, res=(64, 36), seed=5, threads=2)
        print(im.spp, im.interrupted, im.stopped)
        im.save({str(tmp_path / 'part.exr')!r})
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    spp, interrupted, stopped = r.stdout.split()
    assert interrupted == "True" and stopped == "True" and 0 < int(spp) < MANY
    exr = prism.read_exr(str(tmp_path / "part.exr"))
    assert str(exr["attributes"]["prism:spp"]) == spp


def test_stopped_partial_render_writes_nothing(tmp_path):
    # A partial EXR records its sample range: stopped early, it would claim
    # samples it does not hold, so it is not written.
    token = prism.StopToken()
    threading.Timer(0.3, token.set).start()
    part = tmp_path / "part.exr"
    try:
        prism.render(str(SCENE), spp=MANY, samples=f"0:{MANY}", o=str(part), stop=token, **OPTS)
    except prism.Error as e:
        assert "stopped before the range was rendered; no partial EXR written" in str(e)
    else:
        raise AssertionError("no prism.Error")
    assert not part.exists() and not list(tmp_path.iterdir())
