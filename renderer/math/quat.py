"""Unit quaternions for rotations (the course's ``Quat``), with slerp.

Stored as ``(x, y, z, w)`` like the course and OpenSceneGraph.  Multiplication is Hamilton's
product, chosen so that it agrees with matrix composition: ``(a * b).matrix() ==
a.matrix() @ b.matrix()``, i.e. ``a * b`` rotates by ``b`` first.
"""

from __future__ import annotations

import math

import numpy as np

from .matrix import normalize

__all__ = ["Quat", "slerp"]


class Quat:
    """A rotation quaternion ``x i + y j + z k + w``."""

    __slots__ = ("_v",)

    def __init__(self, x: float = 0.0, y: float = 0.0, z: float = 0.0, w: float = 1.0):
        v = np.array([x, y, z, w], dtype=np.float64)
        if not np.all(np.isfinite(v)):
            raise ValueError(f"Quat: {v.tolist()} contains NaN or infinity")
        self._v = v

    # construction ---------------------------------------------------------------------------
    @classmethod
    def from_axis_angle(cls, angle_deg: float, axis) -> Quat:
        """Rotation of ``angle_deg`` about ``axis`` (normalised; zero axis is a ValueError)."""
        a = normalize(axis, "Quat axis")
        h = math.radians(angle_deg) / 2.0
        s = math.sin(h)
        return cls(a[0] * s, a[1] * s, a[2] * s, math.cos(h))

    @classmethod
    def from_matrix(cls, m) -> Quat:
        """The rotation part of a matrix whose upper 3x3 is orthonormal (Shepperd's method)."""
        r = np.asarray(m, dtype=np.float64)[:3, :3]
        tr = r[0, 0] + r[1, 1] + r[2, 2]
        if tr > 0:
            s = math.sqrt(tr + 1.0) * 2
            q = ((r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4)
        elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
            s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2
            q = (s / 4, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s)
        elif r[1, 1] > r[2, 2]:
            s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2
            q = ((r[0, 1] + r[1, 0]) / s, s / 4, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s)
        else:
            s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2
            q = ((r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4, (r[1, 0] - r[0, 1]) / s)
        return cls(*q).normalized()

    # access ---------------------------------------------------------------------------------
    @property
    def xyzw(self) -> np.ndarray:
        v = self._v.copy()
        v.flags.writeable = False
        return v

    x = property(lambda self: float(self._v[0]))
    y = property(lambda self: float(self._v[1]))
    z = property(lambda self: float(self._v[2]))
    w = property(lambda self: float(self._v[3]))

    def __iter__(self):
        return iter(self._v.tolist())

    def __repr__(self) -> str:
        x, y, z, w = self._v
        return f"Quat({x:.6g}, {y:.6g}, {z:.6g}, {w:.6g})"

    def __eq__(self, other) -> bool:
        return isinstance(other, Quat) and bool(np.array_equal(self._v, other._v))

    def __hash__(self) -> int:
        return hash(tuple(self._v.tolist()))

    # algebra --------------------------------------------------------------------------------
    def __mul__(self, other: Quat) -> Quat:
        x1, y1, z1, w1 = self._v
        x2, y2, z2, w2 = other._v
        return Quat(
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        )

    def norm(self) -> float:
        return float(np.linalg.norm(self._v))

    def normalized(self) -> Quat:
        n = self.norm()
        if n < 1e-300:
            raise ValueError("Quat: cannot normalise a zero quaternion")
        return Quat(*(self._v / n))

    def conjugate(self) -> Quat:
        x, y, z, w = self._v
        return Quat(-x, -y, -z, w)

    def inverse(self) -> Quat:
        n2 = float(self._v @ self._v)
        if n2 < 1e-300:
            raise ValueError("Quat: a zero quaternion has no inverse")
        c = self.conjugate()._v / n2
        return Quat(*c)

    def rotate(self, v) -> np.ndarray:
        """Rotate a 3-vector."""
        return self.matrix3() @ np.asarray(v, dtype=np.float64)

    def to_axis_angle(self) -> tuple[float, np.ndarray]:
        """``(angle_deg, unit axis)``; the identity gives angle 0 about +z."""
        q = self.normalized()._v
        if q[3] < 0:
            q = -q
        s = math.sqrt(max(0.0, 1.0 - q[3] * q[3]))
        angle = math.degrees(2.0 * math.atan2(s, q[3]))
        if s < 1e-12:
            return 0.0, np.array([0.0, 0.0, 1.0])
        return angle, q[:3] / s

    def matrix3(self) -> np.ndarray:
        x, y, z, w = self.normalized()._v
        return np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )

    def matrix(self) -> np.ndarray:
        """The 4x4 rotation matrix (the course's ``makeRotate(const Quat&)``)."""
        m = np.eye(4)
        m[:3, :3] = self.matrix3()
        return m

    def dot(self, other: Quat) -> float:
        return float(self._v @ other._v)


def slerp(a: Quat, b: Quat, t: float) -> Quat:
    """Spherical linear interpolation from ``a`` (t=0) to ``b`` (t=1) along the shorter arc."""
    if not math.isfinite(t):
        raise ValueError(f"slerp: t={t!r} is not finite")
    qa, qb = a.normalized()._v, b.normalized()._v
    d = float(qa @ qb)
    if d < 0.0:
        qb, d = -qb, -d
    if d > 0.9995:
        q = qa + t * (qb - qa)
        return Quat(*(q / np.linalg.norm(q)))
    theta = math.acos(min(1.0, d))
    s = math.sin(theta)
    q = (math.sin((1 - t) * theta) / s) * qa + (math.sin(t * theta) / s) * qb
    return Quat(*q)
