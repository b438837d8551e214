#!/usr/bin/env python3
"""Writes the glTF conformance corpus of tests/data/gltf-conformance/ (issue 12):
small valid files, one concern each, listed with what they check and how they
look in README.md. Python standard library only and deterministic: running
it re-creates the committed files byte for byte. Every file is checked valid
(0 errors) by the Khronos validator with tools/check_gltf_conformance.sh.

Run: python3 tests/data/gltf-conformance/make_corpus.py
The cases live in corpus_core.py (accessors, strides, geometry, core
materials), corpus_scene.py (buffers, URIs, GLB, scenes, nodes, cameras,
skins, animation, lights, unknown values), corpus_ext.py (extensions) and
corpus_lenient.py (valid files an over-strict reader refuses, issue 33);
gltf_builder.py writes the files.
"""
import os, sys

sys.dont_write_bytecode = True  # no __pycache__ beside the committed files

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import corpus_anim, corpus_core, corpus_ext, corpus_lenient, corpus_scene, gltf_builder  # noqa: E402

if __name__ == "__main__":
    corpus_core.make(HERE)
    corpus_scene.make(HERE)
    corpus_ext.make(HERE)
    corpus_anim.make(HERE)
    corpus_lenient.make(HERE)
    names = gltf_builder.WRITTEN
    assert len(names) == len(set(names)), "two cases write the same file"
    print("wrote %d files in %s" % (len(names), HERE))
