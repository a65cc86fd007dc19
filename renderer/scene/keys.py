"""Keyframes: a pose (translation, rotation, scale) at a time, and the pose between two keys.

A ``Key`` is one full pose at one ``time`` (seconds), plus how the segment that starts at it is
interpolated: ``"step"`` holds the key's pose until the next key, ``"linear"`` moves at a
constant rate, ``"smooth"`` eases in and out (smoothstep, ``3u^2 - 2u^3``: zero velocity at
both keys).  Translation and scale interpolate component by component; the rotation, stored
as Euler angles in degrees applied x, then y, then z (a Transform's default ``rotation_order``
"XYZ"), interpolates by quaternion slerp, so it turns about one fixed axis at a constant rate
along the shorter arc (keys more than 180 degrees apart go the short way; a Spin node turns
any number of times).

``pose_at(keys, t, loop)`` is a pure function of its arguments: the same time always gives the
same matrix, whatever times were asked before (the clock can seek anywhere).  Before the first
key the pose is the first key's, after the last the last key's (``loop="clamp"``), or the keys
repeat (``"loop"``) or play forwards then backwards (``"pingpong"``).

``check_keys`` is the field validator: it accepts keys as ``Key`` tuples, as lists
``[time, [tx, ty, tz], [rx, ry, rz], [sx, sy, sz], interpolation]`` (the file form) or as
objects with those names, sorts them by time and refuses (one line naming the node, the
field, the key and the value) a time or a number that is not finite, two keys at one time, a
zero scale (it would flatten everything below) or an unknown interpolation.
"""

from __future__ import annotations

import bisect
import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from .. import math as fm
from .fields import quote, vec

__all__ = ["Key", "INTERPOLATIONS", "LOOPS", "MAX_KEYS", "MAX_TIME", "check_keys", "pose_at",
           "ease", "key_pose", "key_to_list"]

INTERPOLATIONS = ("linear", "step", "smooth")
LOOPS = ("clamp", "loop", "pingpong")
MAX_KEYS = 10_000
MAX_TIME = 1e6  # seconds (11 days): beyond it a float keeps too few digits of a frame time

_ZERO, _ONE = (0.0, 0.0, 0.0), (1.0, 1.0, 1.0)
_VEC3 = vec(3)


class Key(NamedTuple):
    """One keyframe: the pose at ``time`` and the interpolation towards the next key."""

    time: float
    translation: tuple = _ZERO
    rotation: tuple = _ZERO  # Euler degrees, x then y then z (order "XYZ")
    scale: tuple = _ONE
    interpolation: str = "linear"


def _time(value, label) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ValueError(f"{label}: expected a time in seconds, got {quote(value)}")
    v = float(value)
    if not math.isfinite(v) or abs(v) > MAX_TIME:
        raise ValueError(f"{label}: {quote(value)} is not a time between -{MAX_TIME:g} and "
                         f"{MAX_TIME:g} seconds")
    return v


def _one_key(value, label) -> Key:
    names = Key._fields
    if isinstance(value, dict):
        extra = set(value) - set(names)
        if extra:
            raise ValueError(f"{label}: unknown key field {quote(sorted(extra)[0])} "
                             f"(known: {', '.join(names)})")
        if "time" not in value:
            raise ValueError(f"{label}: a key needs a 'time'")
        parts = {k: value[k] for k in names if k in value}
    elif isinstance(value, list | tuple) and 1 <= len(value) <= len(names):
        parts = dict(zip(names, value, strict=False))
    else:
        raise ValueError(f"{label}: a key is [time, translation, rotation, scale, interpolation] "
                         f"or an object with those names, got {quote(value)}")
    t = _time(parts["time"], f"{label} time")
    tr = _VEC3(parts.get("translation", _ZERO), f"{label} translation")
    rot = _VEC3(parts.get("rotation", _ZERO), f"{label} rotation")
    sc = _VEC3(parts.get("scale", _ONE), f"{label} scale")
    if any(abs(s) < 1e-12 for s in sc):
        raise ValueError(f"{label} scale: {quote(list(sc))} has a zero component; it would "
                         "flatten everything below")
    interp = parts.get("interpolation", "linear")
    if interp not in INTERPOLATIONS:
        raise ValueError(f"{label} interpolation: {quote(interp)} is not one of "
                         f"{', '.join(INTERPOLATIONS)}")
    return Key(t, tr, rot, sc, interp)


def check_keys(value, label) -> tuple[Key, ...]:
    """The validator of a Keyframes node's ``keys`` field (see the module docstring)."""
    if isinstance(value, str | bytes | dict) or not isinstance(value, list | tuple):
        raise ValueError(f"{label}: expected a list of keys, got {quote(value)}")
    if len(value) > MAX_KEYS:
        raise ValueError(f"{label}: {len(value):,} keys; the limit is {MAX_KEYS:,}")
    keys = [_one_key(k, f"{label}[{i}]") for i, k in enumerate(value)]
    keys.sort(key=lambda k: k.time)
    for a, b in zip(keys, keys[1:], strict=False):
        if a.time == b.time:
            raise ValueError(f"{label}: two keys at time {a.time:g} s; each key needs its own time")
    return tuple(keys)


check_keys.kind, check_keys.info = "keys", {}


def key_to_list(k: Key) -> list:
    """The file form of a key: ``[time, [t], [r], [s], interpolation]``."""
    return [k.time, list(k.translation), list(k.rotation), list(k.scale), k.interpolation]


def ease(u: float, interpolation: str) -> float:
    """How far (0 to 1) along a segment the pose is at fraction ``u`` of its time."""
    if interpolation == "step":
        return 0.0
    if interpolation == "smooth":
        return u * u * (3.0 - 2.0 * u)
    return u


@lru_cache(maxsize=4096)
def _quat(rotation: tuple) -> fm.Quat:
    return fm.Quat.from_matrix(fm.euler_matrix(rotation, "XYZ"))


def _loop_time(t: float, t0: float, t1: float, loop: str) -> float:
    span = t1 - t0
    if loop == "clamp" or span <= 0.0:
        return t
    u = (t - t0) % (2.0 * span if loop == "pingpong" else span)
    if loop == "pingpong" and u > span:
        u = 2.0 * span - u
    return t0 + u


def _matrix(translation, q: fm.Quat, scale) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = q.matrix3() * np.asarray(scale)  # R @ S: columns scaled
    m[:3, 3] = translation
    return m


def key_pose(keys: tuple[Key, ...], t: float, loop: str = "clamp"):
    """``(translation, rotation quaternion, scale)`` at time ``t`` (identity with no keys)."""
    if not keys:
        return np.zeros(3), fm.Quat(), np.ones(3)
    t = _loop_time(float(t), keys[0].time, keys[-1].time, loop)
    times = [k.time for k in keys]
    i = bisect.bisect_right(times, t) - 1
    if i < 0:
        k = keys[0]
        return np.array(k.translation), _quat(k.rotation), np.array(k.scale)
    a = keys[i]
    if i == len(keys) - 1 or a.interpolation == "step":
        return np.array(a.translation), _quat(a.rotation), np.array(a.scale)
    b = keys[i + 1]
    w = ease((t - a.time) / (b.time - a.time), a.interpolation)
    ta, tb = np.array(a.translation), np.array(b.translation)
    sa, sb = np.array(a.scale), np.array(b.scale)
    return ta + w * (tb - ta), fm.slerp(_quat(a.rotation), _quat(b.rotation), w), sa + w * (sb - sa)


def pose_at(keys: tuple[Key, ...], t: float, loop: str = "clamp") -> np.ndarray:
    """The local matrix ``T R S`` the keys give at time ``t`` (a pure function of its arguments)."""
    tr, q, sc = key_pose(keys, t, loop)
    return _matrix(tr, q, sc)
