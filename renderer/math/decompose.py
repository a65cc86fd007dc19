"""Decomposition of an affine matrix into translation, rotation, shear and scale, and Euler angles.

An affine matrix is factored as ``M = T @ R @ H @ S``: scale first, then shear, then rotate,
then translate.  ``H`` is unit upper-triangular (shear factors ``xy``, ``xz``, ``yz`` as in
``matrix.shear``) and ``R`` a proper rotation; a mirror shows up as a negative x scale.  The
factorisation is a QR decomposition of the upper 3x3, which is what the classic "unmatrix"
(Graphics Gems II) does with Gram-Schmidt.

Euler angles use Blender's convention: the order string names the axes in the order the
rotations are *applied*, about the fixed parent axes.  ``"XYZ"`` means
``R = Rz(z) @ Ry(y) @ Rx(x)``: as GL calls, ``glRotate(z, 0,0,1); glRotate(y, 0,1,0);
glRotate(x, 1,0,0)``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .matrix import as_matrix, rotate, scale, shear, translate
from .quat import Quat

__all__ = ["Decomposition", "decompose", "compose", "euler_matrix", "euler_from_matrix", "ORDERS"]

ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
_AXIS = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class Decomposition:
    """The factors of ``M = T @ R @ H @ S``."""

    translation: np.ndarray  # (3,)
    rotation: Quat
    scale: np.ndarray  # (3,)
    shear: np.ndarray  # (xy, xz, yz)
    perspective: np.ndarray  # bottom row of M; (0, 0, 0, 1) for an affine matrix

    def euler(self, order: str = "XYZ") -> np.ndarray:
        return euler_from_matrix(self.rotation.matrix(), order)

    def axis_angle(self) -> tuple[float, np.ndarray]:
        return self.rotation.to_axis_angle()


def decompose(m) -> Decomposition:
    """Factor an affine matrix; a singular upper 3x3 or a projective matrix is a ValueError."""
    a = as_matrix(m)
    if not np.allclose(a[3], (0.0, 0.0, 0.0, 1.0), atol=1e-12):
        raise ValueError(f"decompose: not an affine matrix (bottom row {a[3].tolist()})")
    lin = a[:3, :3]
    det = float(np.linalg.det(lin))
    if abs(det) < 1e-300:
        raise ValueError("decompose: the matrix is singular (determinant 0)")
    q, r = np.linalg.qr(lin)
    # Make the diagonal of r positive: fold the signs into q.
    signs = np.sign(np.diag(r))
    signs[signs == 0] = 1.0
    q = q * signs
    r = signs[:, None] * r
    sc = np.diag(r).copy()
    if np.linalg.det(q) < 0:  # a mirror: put it in the x scale
        q[:, 0] = -q[:, 0]
        r[0, :] = -r[0, :]
        sc[0] = -sc[0]
    h = r @ np.diag(1.0 / np.diag(r))
    r4 = np.eye(4)
    r4[:3, :3] = q
    return Decomposition(
        translation=a[:3, 3].copy(),
        rotation=Quat.from_matrix(r4),
        scale=sc,
        shear=np.array([h[0, 1], h[0, 2], h[1, 2]]),
        perspective=a[3].copy(),
    )


def compose(translation=(0, 0, 0), rotation: Quat | None = None, scale_=(1, 1, 1), shear_=(0, 0, 0)):
    """Inverse of ``decompose``: ``T @ R @ H @ S``."""
    r = rotation.matrix() if rotation is not None else np.eye(4)
    xy, xz, yz = shear_
    return translate(translation) @ r @ shear(xy=xy, xz=xz, yz=yz) @ scale(scale_)


def euler_matrix(angles_deg, order: str = "XYZ") -> np.ndarray:
    """Rotation from Euler angles ``(x, y, z)`` in degrees, applied in ``order`` (see module doc)."""
    order = _check_order(order)
    ang = dict(zip("XYZ", np.asarray(angles_deg, dtype=np.float64).reshape(3), strict=True))
    m = np.eye(4)
    for axis in order:
        m = rotate(ang[axis], _AXIS[axis]) @ m
    return m


def euler_from_matrix(m, order: str = "XYZ") -> np.ndarray:
    """Euler angles ``(x, y, z)`` in degrees such that ``euler_matrix(angles, order)`` gives back
    the rotation of ``m``.  At gimbal lock the last angle is chosen as 0."""
    from scipy.spatial.transform import Rotation

    order = _check_order(order)
    r = np.asarray(m, dtype=np.float64)[:3, :3]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scipy warns at gimbal lock; the result is still valid
        seq = Rotation.from_matrix(r).as_euler(order.lower(), degrees=True)
    out = dict(zip(order, seq, strict=True))
    return np.array([out["X"], out["Y"], out["Z"]])


def _check_order(order: str) -> str:
    o = str(order).upper()
    if o not in ORDERS:
        raise ValueError(f"Euler order {order!r} is not one of {', '.join(ORDERS)}")
    return o
