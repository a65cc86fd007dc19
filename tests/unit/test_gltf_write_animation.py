"""Spin and Keyframes nodes exported as glTF animations: the keys give the animator's own
motion, each path's glTF node is a target, and the validator accepts them."""

from __future__ import annotations

import numpy as np
import pygltflib
import pytest

from renderer.interchange.gltf_placement import quaternions
from renderer.interchange.gltf_write import write_gltf
from renderer.scene import Geometry, Group, Keyframes, Scene, Spin, Transform
from tests.support.gltf_validator import validate


def _data(doc, accessor):
    acc = doc.accessors[accessor]
    view = doc.bufferViews[acc.bufferView]
    cols = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[acc.type]
    raw = doc.binary_blob()[view.byteOffset:view.byteOffset + view.byteLength]
    return np.frombuffer(raw, np.float32).reshape(acc.count, cols)


def _slerp(a, b, u):
    d = float(np.clip(np.dot(a, b), -1.0, 1.0))
    w = np.arccos(d)
    return (np.sin((1 - u) * w) * a + np.sin(u * w) * b) / np.sin(w)


def test_a_spin_is_one_turn_of_exact_keys_on_every_path(tmp_path):
    root = Group("Root")
    spin = Spin("turn", axis=(1, 1, 0), rate=60.0, phase=30.0)
    spin.add_child(Geometry("cube", "cube"))
    for x in (-2.0, 2.0):
        root.add_child(Transform(name=f"at {x:g}", translation=(x, 0, 0))).add_child(spin)
    path = tmp_path / "spin.glb"
    write_gltf(Scene(root), path)
    doc = pygltflib.GLTF2.load(str(path))
    (anim,) = doc.animations
    assert anim.name == "turn"
    targets = sorted(c.target.node for c in anim.channels)
    assert [doc.nodes[t].name for t in targets] == ["turn", "turn"] and len(set(targets)) == 2
    sampler = anim.samplers[anim.channels[0].sampler]
    times, q = _data(doc, sampler.input)[:, 0], _data(doc, sampler.output)
    assert sampler.interpolation == "LINEAR" and times[-1] == pytest.approx(6.0)  # 360 / 60
    for t, key in zip(times, q, strict=True):
        want = quaternions(spin.matrix_at(float(t))[None, :3, :3])[0]
        assert min(np.abs(key - want).max(), np.abs(key + want).max()) < 1e-6
    # between keys the player's slerp is the spin itself (a constant rate about one axis)
    mid = _slerp(q[2].astype(np.float64), q[3].astype(np.float64), 0.5)
    want = quaternions(spin.matrix_at(float(times[2] + times[3]) / 2)[None, :3, :3])[0]
    assert min(np.abs(mid - want).max(), np.abs(mid + want).max()) < 1e-6
    assert validate([path])[str(path)]["errors"] == 0


def test_keyframes_linear_and_step(tmp_path):
    root = Group("Root")
    walk = root.add_child(Keyframes("walk", keys=[[0, [0, 0, 0], [0, 0, 0], [1, 1, 1], "linear"],
                                                  [2, [4, 0, 0], [0, 90, 0], [2, 1, 1], "linear"]]))
    walk.add_child(Geometry("cube", "a"))
    hop = root.add_child(Keyframes("hop", keys=[[0, [0, 0, 0], [0, 0, 0], [1, 1, 1], "step"],
                                                [1, [0, 3, 0], [0, 0, 0], [1, 1, 1], "step"]]))
    hop.add_child(Geometry("cube", "b"))
    path = tmp_path / "kf.glb"
    write_gltf(Scene(root), path)
    doc = pygltflib.GLTF2.load(str(path))
    anims = {a.name: a for a in doc.animations}
    walk_a = anims["walk"]
    tr = next(c for c in walk_a.channels if c.target.path == "translation")
    s = walk_a.samplers[tr.sampler]
    times, out = _data(doc, s.input)[:, 0], _data(doc, s.output)
    assert times[0] == 0.0 and times[-1] == 2.0 and len(times) == 61
    assert np.allclose(out[:, 0], 2.0 * times, atol=1e-5)  # linear from 0 to 4 over 2 s
    hop_a = anims["hop"]
    assert {hop_a.samplers[c.sampler].interpolation for c in hop_a.channels} == {"STEP"}
    assert validate([path])[str(path)]["errors"] == 0
