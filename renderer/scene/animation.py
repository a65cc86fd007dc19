"""Animation: nodes whose local matrix is a function of the scene's clock, and that clock.

The course animates by changing an angle every frame (``theta += 1.0f`` before
``glRotatef(theta, 1, 1, 0)``; section 2.2's ``updateScene(root, timeElapsed)``).  Frustum keeps
the course's shape but makes the pose a *pure function of time*:

- ``Spin`` is the course's ``glRotatef(theta, x, y, z)`` with ``theta = phase + rate * t``:
  a rotation of ``rate`` degrees per second about ``axis``, starting at ``phase`` degrees.
- ``Keyframes`` is ``T R S`` interpolated between keys (``keys``: translation, rotation by
  quaternion slerp, scale; step, linear or smooth; see ``keys``), clamped, looped or ping-ponged.

Both are transform-like nodes that multiply their children, like a ``Transform``: each owns a
slot of the matrix pool, so the world-matrix cache, the renderer, picking and the CTM dialog
see them with no special case.  Their fields (rate, keys, ...) are what is saved and edited;
the matrix is never stored, it is recomputed from the fields and ``Scene.time``.

``seek(scene, t)`` sets ``scene.time`` and poses every animated node at ``t``: all Spins in one
vectorised numpy pass written to the pool with one ``write_many`` (the same path as
``TransformBatch``), then all Keyframes nodes the same way (``keys.KeyPack``);
``Scene.update(dt)`` (``advance``) seeks to ``time + dt`` and then calls ``update(dt)`` on the
nodes that override it (the course's ``SceneObject::update``), depth-first.  The nodes to pose
are found once per topology or animator edit, not per frame.  Since the state at time T depends
only on T, rendering at T twice gives the same image, and the clock can jump anywhere
(``frustum render --time T``).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from .fields import Field, choice, number, quote, vec
from .keys import LOOPS, MAX_TIME, Key, KeyPack, _loop_time, check_keys, key_pose, pose_at
from .node import Node
from .pool import POOL
from .scene import SceneEvent
from .transform import _Posed

__all__ = ["Spin", "Keyframes", "seek", "advance", "animated_nodes", "check_time", "axis_check",
           "spin_matrices"]

_edits = itertools.count(1)  # bumped by any animator edit: the pose index is rebuilt
_EDIT = [0]
_VEC3 = vec(3)


def check_time(value, what: str = "time") -> float:
    """``value`` as seconds on the animation clock, or a one-line ValueError."""
    if isinstance(value, bool):
        raise ValueError(f"{what}: expected a number of seconds, got {quote(value)}")
    try:
        t = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{what}: expected a number of seconds, got {quote(value)}") from None
    if not math.isfinite(t) or abs(t) > MAX_TIME:
        raise ValueError(f"{what}: {quote(value)} is not a time between -{MAX_TIME:g} and "
                         f"{MAX_TIME:g} seconds")
    return t


def axis_check(value, label):
    """A rotation axis: three finite numbers whose length is from 1e-9 to 1e9 (it is normalised
    where it is used; shorter has no reliable direction, longer overflows), or a ValueError."""
    v = _VEC3(value, label)
    big = max(abs(x) for x in v)
    n = big * math.sqrt(sum((x / big) ** 2 for x in v)) if big > 0 else 0.0
    if not 1e-9 <= n <= 1e9:
        why = "a rotation needs a direction" if n < 1e-9 else "its length is over 1e9"
        raise ValueError(f"{label}: {quote(list(v))} is not an axis ({why})")
    return v


axis_check.kind, axis_check.info = "vec", {"n": 3}
_axis = axis_check


def spin_matrices(axes: np.ndarray, degrees: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """``(n, 4, 4)`` rotations by ``degrees[i]`` about unit ``axes[i]`` (glRotate's matrix)."""
    n = len(degrees)
    if out is None or out.shape != (n, 4, 4):
        out = np.zeros((n, 4, 4))
        out[:, 3, 3] = 1.0
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    t = 1.0 - c
    x, y, z = axes[:, 0], axes[:, 1], axes[:, 2]
    out[:, 0, 0] = x * x * t + c
    out[:, 0, 1] = x * y * t - z * s
    out[:, 0, 2] = x * z * t + y * s
    out[:, 1, 0] = y * x * t + z * s
    out[:, 1, 1] = y * y * t + c
    out[:, 1, 2] = y * z * t - x * s
    out[:, 2, 0] = x * z * t - y * s
    out[:, 2, 1] = y * z * t + x * s
    out[:, 2, 2] = z * z * t + c
    return out


class _Animated(_Posed):
    """A node with a pool slot whose matrix is ``matrix_at(scene.time)``."""

    def __init__(self, name: str | None = None, **kw):
        super().__init__(name, **kw)
        self._place()

    def matrix_at(self, t: float) -> np.ndarray:  # pragma: no cover - overridden
        raise NotImplementedError

    @property
    def matrix(self) -> np.ndarray:
        """The local matrix now (at the scene's time; time 0 outside a scene), read-only."""
        return self.local_matrix

    def _now(self) -> float:
        s = self._scene
        return s.time if s is not None else 0.0

    def _place(self) -> None:
        self._write(self.matrix_at(self._now()))

    def _place_from_fields(self) -> None:
        self._write(self.matrix_at(0.0))

    def _changed(self, what: str) -> None:
        _EDIT[0] = next(_edits)
        if what not in ("name", "visible"):
            self._place()
        super()._changed(what)


class Spin(_Animated):
    """``glRotatef(theta, axis)`` with ``theta = phase + rate * t``: turns its children."""

    kind = "spin"
    axis = Field((0.0, 1.0, 0.0), _axis, "the axis it turns about (any length but zero)")
    rate = Field(60.0, number(-36000.0, 36000.0),
                 "degrees per second (the course's theta += 1 a frame is 60 at 60 frames a second)")
    phase = Field(0.0, number(-1e6, 1e6), "theta at time 0, degrees")

    def angle_at(self, t: float) -> float:
        """``theta`` at time ``t``, in [0, 360)."""
        return float(np.mod(self.phase + self.rate * float(t), 360.0))

    def matrix_at(self, t: float) -> np.ndarray:
        ax = np.asarray(self.axis, dtype=np.float64)
        m = spin_matrices((ax / np.linalg.norm(ax))[None], np.array([self.angle_at(t)]))
        return m[0]


    def gl_calls(self) -> list[tuple[str, np.ndarray]]:
        """The OpenGL call this node is now, as ``(text, matrix)`` (for the CTM dialog)."""
        t = self._now()
        x, y, z = self.axis
        return [(f"glRotatef({self.angle_at(t):.4g}, {x:g}, {y:g}, {z:g})  (theta = {self.phase:g} + "
                 f"{self.rate:g} t, t = {t:.3g} s)", self.local_matrix)]


class Keyframes(_Animated):
    """``T R S`` interpolated between keyframes (see ``keys``): moves its children."""

    kind = "keyframes"
    keys = Field((), check_keys, "the keys, sorted by time: [time, translation, rotation, scale, "
                                 "interpolation]")
    loop = Field("clamp", choice(*LOOPS),
                 "after the last key: hold it (clamp), start again (loop), or play back (pingpong)")

    def matrix_at(self, t: float) -> np.ndarray:
        return pose_at(self.keys, t, self.loop)

    def pose_at(self, t: float) -> Key:
        """The interpolated pose at ``t`` as a ``Key`` (rotation as Euler XYZ degrees)."""
        from .. import math as fm

        tr, q, sc = key_pose(self.keys, t, self.loop)
        rot = fm.euler_from_matrix(q.matrix(), "XYZ")
        clean = lambda a: tuple(float(round(x, 9)) + 0.0 for x in a)  # noqa: E731 (-0.0 -> 0.0)
        tl = _loop_time(float(t), self.keys[0].time, self.keys[-1].time, self.loop) if self.keys else t
        before = [k for k in self.keys if k.time <= tl]  # (a new key keeps its segment's kind)
        interp = (before[-1] if before else self.keys[0]).interpolation if self.keys else "linear"
        return Key(float(t), clean(tr), clean(rot), clean(sc), interp)

    def gl_calls(self) -> list[tuple[str, np.ndarray]]:
        """The OpenGL calls this node is now (``glTranslatef``, ``glRotatef``, ``glScalef``, the
        identity ones left out), as ``(text, matrix)`` (for the CTM dialog)."""
        from .. import math as fm

        t = self._now()
        tr, q, sc = key_pose(self.keys, t, self.loop)
        angle, axis = q.to_axis_angle()
        calls = []
        if np.any(tr != 0.0):
            calls.append((f"glTranslatef({', '.join(f'{v:.4g}' for v in tr)})", fm.translate(*tr)))
        if angle != 0.0:
            calls.append((f"glRotatef({angle:.4g}, {', '.join(f'{v:.4g}' for v in axis)})  (slerp)",
                          q.matrix()))
        if np.any(sc != 1.0):
            calls.append((f"glScalef({', '.join(f'{v:.4g}' for v in sc)})", fm.scale(*sc)))
        return calls or [("(identity)", np.eye(4))]

    def with_key(self, t: float, key: Key | None = None) -> tuple[Key, ...]:
        """The keys with one added at ``t`` (default: the pose there now); a ValueError names
        the node if a key is at ``t`` already.  Nothing is changed: set ``keys`` to the result."""
        t = check_time(t, f"Keyframes {quote(self.name, 40)} key time")
        if any(k.time == t for k in self.keys):
            raise ValueError(f"Keyframes {quote(self.name, 40)} has a key at {t:g} s already")
        new = self.pose_at(t) if key is None else key._replace(time=t)
        return check_keys((*self.keys, new), f"Keyframes {quote(self.name, 40)} keys")

    def without_key(self, index: int) -> tuple[Key, ...]:
        """The keys without key ``index``."""
        if not 0 <= index < len(self.keys):
            raise ValueError(f"Keyframes {quote(self.name, 40)} has no key {index} "
                             f"(it has {len(self.keys)})")
        return self.keys[:index] + self.keys[index + 1:]


# the scene's clock ----------------------------------------------------------------------------
class _Index:
    """What to pose in one scene: the Spins as arrays, the Keyframes, other nodes with a
    ``place_at(t)`` (Redisplay), the custom updaters."""

    def __init__(self, scene):
        self.key = (scene.topology_version, _EDIT[0])
        spins, self.keyed, self.custom, self.timed = [], [], [], []
        for n in scene.root.walk():
            if isinstance(n, Spin):
                spins.append(n)
            elif isinstance(n, Keyframes):
                self.keyed.append(n)
            elif callable(getattr(n, "place_at", None)):  # posed one by one (Redisplay)
                self.timed.append(n)
            elif type(n).update is not Node.update:
                self.custom.append(n)
        self.spins = spins
        self.slots = np.array([n._slot for n in spins], dtype=np.int64)
        ax = np.array([n.axis for n in spins], dtype=np.float64).reshape(-1, 3)
        self.axes = ax / np.linalg.norm(ax, axis=1, keepdims=True) if len(ax) else ax
        self.rate = np.array([n.rate for n in spins], dtype=np.float64)
        self.phase = np.array([n.phase for n in spins], dtype=np.float64)
        self.out = None
        self.pack = KeyPack([(n.keys, n.loop) for n in self.keyed])
        self.kslots = np.array([n._slot for n in self.keyed], dtype=np.int64)
        self.kout = None
        self.posed_at = None  # (time, pool counter after posing): a second seek there is free

    def pose(self, t: float) -> bool:
        if self.posed_at is not None and self.posed_at == (t, POOL.counter):
            return False
        if len(self.slots):
            self.out = spin_matrices(self.axes, np.mod(self.phase + self.rate * t, 360.0), self.out)
            POOL.write_many(self.slots, self.out)
        if len(self.kslots):
            self.kout = self.pack.matrices(t, self.kout)
            POOL.write_many(self.kslots, self.kout)
        for n in self.timed:
            n.place_at(t)
        self.posed_at = (t, POOL.counter)
        return bool(len(self.slots) or self.keyed or self.timed)


def _index(scene) -> _Index:
    idx = scene.__dict__.get("_animation")
    if idx is None or idx.key != (scene.topology_version, _EDIT[0]):
        idx = scene._animation = _Index(scene)
    return idx


def animated_nodes(scene) -> list[Node]:
    """The nodes of ``scene`` the clock poses (Spin, Keyframes, Redisplay), by kind, each kind
    depth-first."""
    idx = _index(scene)
    return [*idx.spins, *idx.keyed, *idx.timed]


def seek(scene, t) -> None:
    """Set ``scene.time`` to ``t`` seconds and pose every animated node there."""
    t = check_time(t)
    scene.time = t
    if _index(scene).pose(t):
        scene._emit(SceneEvent("matrices", None))


def advance(scene, dt) -> None:
    """``Scene.update(dt)``: seek to ``time + dt``, then ``update(dt)`` on the nodes that
    override it (the course's ``updateScene``), depth-first, once per node."""
    dt = check_time(dt, "update dt")
    seek(scene, scene.time + dt)
    for n in _index(scene).custom:
        n.update(dt)
