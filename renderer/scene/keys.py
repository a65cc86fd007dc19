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

__all__ = ["Key", "KeyPack", "INTERPOLATIONS", "LOOPS", "MAX_KEYS", "MAX_TIME", "check_keys",
           "pose_at", "ease", "key_pose", "key_to_list"]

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
    """The local matrix ``T R S`` the keys give at time ``t`` (a pure function of its
    arguments): ``KeyPack``'s, so one node alone and many at once give the same bits."""
    return KeyPack([(keys, loop)]).matrices(t)[0]


_LOOP_CODE = {name: i for i, name in enumerate(LOOPS)}
_INTERP_CODE = {name: i for i, name in enumerate(INTERPOLATIONS)}  # linear 0, step 1, smooth 2


class KeyPack:
    """The keys of many Keyframes nodes as flat arrays, posed together in a few numpy passes
    (``matrices``): what ``pose_at`` does for one node, for all of them at once.

    ``tracks`` is a list of ``(keys, loop)``; a track with no keys gives the identity."""

    def __init__(self, tracks):
        self.n = len(tracks)
        counts = np.array([len(k) for k, _ in tracks], dtype=np.int64)
        self.counts = counts
        self.starts = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
        flat = [k for keys, _ in tracks for k in keys]
        self.times = np.array([k.time for k in flat], dtype=np.float64)
        self.trans = np.array([k.translation for k in flat], dtype=np.float64).reshape(-1, 3)
        self.scale = np.array([k.scale for k in flat], dtype=np.float64).reshape(-1, 3)
        self.quat = np.array([_quat(k.rotation).xyzw for k in flat], dtype=np.float64).reshape(-1, 4)
        self.interp = np.array([_INTERP_CODE[k.interpolation] for k in flat], dtype=np.int8)
        self.owner = np.repeat(np.arange(self.n), counts)
        self.loop = np.array([_LOOP_CODE[loop] for _, loop in tracks], dtype=np.int8)
        has = counts > 0
        self.has = has
        last = self.starts + np.maximum(counts - 1, 0)
        self.t0 = np.where(has, self.times[np.minimum(self.starts, len(flat) - 1)] if flat else 0.0, 0.0)
        self.t1 = np.where(has, self.times[np.minimum(last, len(flat) - 1)] if flat else 0.0, 0.0)

    def matrices(self, t: float, out: np.ndarray | None = None) -> np.ndarray:
        """``(n, 4, 4)``: each track's ``T R S`` at time ``t``."""
        n = self.n
        if out is None or out.shape != (n, 4, 4):
            out = np.zeros((n, 4, 4))
            out[:, 3, 3] = 1.0
        if not len(self.times):
            out[:] = np.eye(4)
            return out
        span = self.t1 - self.t0
        tl = np.full(n, float(t))
        looping = (self.loop != 0) & (span > 0)
        if looping.any():
            period = np.where(self.loop == 2, 2.0 * span, span)
            safe = np.where(looping, period, 1.0)
            u = np.mod(tl - self.t0, safe)
            u = np.where((self.loop == 2) & (u > span), 2.0 * span - u, u)
            tl = np.where(looping, self.t0 + u, tl)
        le = self.times <= tl[self.owner]
        count = np.zeros(n, dtype=np.int64)
        np.add.at(count, self.owner, le)
        i = count - 1  # the key at or before tl (-1: before the first)
        hi = np.maximum(self.counts - 1, 0)
        top = len(self.times) - 1  # (a track with no keys may start past the last key)
        a = np.minimum(self.starts + np.clip(i, 0, hi), top)
        b = np.minimum(self.starts + np.clip(i + 1, 0, hi), top)
        dt = self.times[b] - self.times[a]
        u = np.where(dt > 0, (tl - self.times[a]) / np.where(dt > 0, dt, 1.0), 0.0)
        u = np.clip(u, 0.0, 1.0)
        code = self.interp[a]
        w = np.where(code == 1, 0.0, np.where(code == 2, u * u * (3.0 - 2.0 * u), u))
        w = np.where(i < 0, 0.0, w)
        tr = self.trans[a] + w[:, None] * (self.trans[b] - self.trans[a])
        sc = self.scale[a] + w[:, None] * (self.scale[b] - self.scale[a])
        q = _slerp_many(self.quat[a], self.quat[b], w)
        x, y, z, qw = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
        r = out[:, :3, :3]
        r[:, 0, 0] = 1 - 2 * (y * y + z * z)
        r[:, 0, 1] = 2 * (x * y - z * qw)
        r[:, 0, 2] = 2 * (x * z + y * qw)
        r[:, 1, 0] = 2 * (x * y + z * qw)
        r[:, 1, 1] = 1 - 2 * (x * x + z * z)
        r[:, 1, 2] = 2 * (y * z - x * qw)
        r[:, 2, 0] = 2 * (x * z - y * qw)
        r[:, 2, 1] = 2 * (y * z + x * qw)
        r[:, 2, 2] = 1 - 2 * (x * x + y * y)
        r *= sc[:, None, :]  # R @ S: the columns scaled
        out[:, :3, 3] = tr
        out[:, 3, :3] = 0.0
        out[:, 3, 3] = 1.0
        if not self.has.all():
            out[~self.has] = np.eye(4)
        return out


def _slerp_many(qa: np.ndarray, qb: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Row-wise ``slerp(qa, qb, w)`` along the shorter arc (as ``math.slerp``), normalised."""
    d = np.einsum("ij,ij->i", qa, qb)
    qb = np.where(d[:, None] < 0, -qb, qb)
    d = np.abs(d)
    near = d > 0.9995
    theta = np.arccos(np.clip(d, -1.0, 1.0))
    s = np.sin(theta)
    s = np.where(near, 1.0, s)
    ka = np.where(near, 1.0 - w, np.sin((1.0 - w) * theta) / s)
    kb = np.where(near, w, np.sin(w * theta) / s)
    q = ka[:, None] * qa + kb[:, None] * qb
    return q / np.linalg.norm(q, axis=1, keepdims=True)
