"""``Spin`` and ``Keyframes`` nodes as glTF animations, so other tools play them.

Frustum's animators are pure functions of time (``renderer.scene.animation``); glTF animates a
node's ``rotation``/``translation``/``scale`` by keyframes.  Each animator becomes one glTF
animation (named after it) targeting every glTF node written for it (one per path), over one
set of accessors:

* a ``Spin`` (``theta = phase + rate t`` about a fixed axis) is one full turn, ``360 / |rate|``
  seconds, as 9 rotation keys 45 degrees apart: glTF's LINEAR rotation is a slerp, which between
  two rotations about the same axis turns at a constant rate, so the keys give exactly the
  Spin's motion (a player loops the turn, as the Spin goes on turning);
* a ``Keyframes`` node is its keys' span once: with only ``step`` keys, STEP samplers at the key
  times; otherwise its pose sampled at the key times and 30 times a second between them (at most
  4,000 samples), LINEAR, which is its linear keys exactly and its smooth ones closely.  A
  ``loop`` or ``pingpong`` is played once (players loop a whole animation or not at all).

The glTF node keeps the static pose at the scene's current time (what is drawn now).  Frustum's
importer rebuilds the animator from ``extras.frustum`` and ignores the animation.
"""

from __future__ import annotations

import numpy as np
import pygltflib as g

from .gltf_buffers import BufferBuilder
from .gltf_placement import quaternions

__all__ = ["add_animations"]

_FPS = 30.0
_MAX_SAMPLES = 4000


def _continuous(q: np.ndarray) -> np.ndarray:
    """Quaternions with each on the same side as the one before (the short way round)."""
    q = q.copy()
    for i in range(1, len(q)):
        if np.dot(q[i], q[i - 1]) < 0:
            q[i] = -q[i]
    return q


def _spin_tracks(spin) -> dict | None:
    if spin.rate == 0.0:
        return None
    times = np.linspace(0.0, 360.0 / abs(spin.rate), 9)
    m = np.array([spin.matrix_at(t) for t in times])
    return {"times": times, "interpolation": "LINEAR",
            "rotation": _continuous(quaternions(m[:, :3, :3]))}


def _keyframes_tracks(node) -> dict | None:
    from ..scene.keys import key_pose

    keys = node.keys
    if len(keys) < 2 or keys[-1].time <= keys[0].time:
        return None
    t0, t1 = keys[0].time, keys[-1].time
    step = all(k.interpolation == "step" for k in keys[:-1])
    if step:
        times = np.array([k.time for k in keys])
    else:
        n = int(min(max((t1 - t0) * _FPS, 1), _MAX_SAMPLES))
        times = np.unique(np.concatenate([np.linspace(t0, t1, n + 1), [k.time for k in keys]]))
    poses = [key_pose(keys, t, "clamp") for t in times]
    return {"times": times, "interpolation": "STEP" if step else "LINEAR",
            "translation": np.array([p[0] for p in poses]),
            "rotation": _continuous(np.array([p[1].xyzw for p in poses])),
            "scale": np.array([p[2] for p in poses])}


def add_animations(doc: g.GLTF2, buffers: BufferBuilder, animated: list, notes: list) -> None:
    """Animations for ``animated``: ``(glTF node index, Spin or Keyframes node)`` pairs."""
    by_node: dict[str, tuple] = {}
    for index, node in animated:
        entry = by_node.get(node.id)
        if entry is None:
            tracks = _spin_tracks(node) if node.kind == "spin" else _keyframes_tracks(node)
            entry = by_node[node.id] = (node, tracks, [])
        entry[2].append(index)
    for node, tracks, targets in by_node.values():
        if tracks is None or not targets:
            continue
        times = buffers.accessor(tracks["times"].astype(np.float32), None, bounds=True)
        anim = g.Animation(name=node.name)
        for path in ("translation", "rotation", "scale"):
            if path not in tracks:
                continue
            out = buffers.accessor(np.asarray(tracks[path], dtype=np.float32), None)
            anim.samplers.append(g.AnimationSampler(input=times, output=out,
                                                    interpolation=tracks["interpolation"]))
            for target in targets:
                anim.channels.append(g.AnimationChannel(
                    sampler=len(anim.samplers) - 1,
                    target=g.AnimationChannelTarget(node=target, path=path)))
        doc.animations.append(anim)
