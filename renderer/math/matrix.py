"""4x4 matrix constructors that mirror the course's ``Matrix`` class and the GL/GLU calls.

Convention (the one used everywhere in Frustum)
-----------------------------------------------
* Column vectors: a point transforms as ``p' = M @ p``, exactly as in the course's equations
  (``P' = T P``).  Composing ``A @ B`` applies ``B`` first.
* Storage: a numpy ``(4, 4)`` ``float64`` array in row-major order, so ``M[row, col]`` is the
  entry the course writes in row ``row``, column ``col``; the translation is ``M[:3, 3]``.
* OpenGL stores matrices column-major.  ``renderer.gl`` transposes exactly once, when a matrix
  is uploaded (``glUniformMatrix4fv(..., GL_TRUE, ...)`` or ``M.T`` into a buffer); a matrix read
  back with ``glGetFloatv(GL_MODELVIEW_MATRIX)`` is ``np.array(values).reshape(4, 4).T``.
* Angles are in degrees wherever OpenGL uses degrees (``rotate``, ``perspective``'s fovy).

Every constructor validates its input and raises ``ValueError`` naming the bad value (a zero
rotation axis, ``near <= 0`` for a perspective, ``far == near``, a non-finite number, ...).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

__all__ = [
    "identity",
    "translate",
    "scale",
    "rotate",
    "rotate_x",
    "rotate_y",
    "rotate_z",
    "rotate_from_to",
    "rotate_axes",
    "shear",
    "frustum",
    "ortho",
    "ortho2d",
    "perspective",
    "look_at",
    "invert",
    "is_invertible",
    "transform_point",
    "transform_points",
    "transform_vector",
    "transform_vectors",
    "normal_matrix",
    "cofactor_normal_matrix",
    "as_matrix",
    "vec3",
    "normalize",
]

_EPS = 1e-12


def _finite(name: str, *values: float) -> None:
    for v in values:
        if not math.isfinite(v):
            raise ValueError(f"{name}: value {v!r} is not a finite number")


def vec3(v: Iterable[float], name: str = "vector") -> np.ndarray:
    """Return ``v`` as a finite float64 array of shape (3,), or raise ``ValueError``."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape != (3,):
        raise ValueError(f"{name}: expected 3 components, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: {a.tolist()} contains NaN or infinity")
    return a


def normalize(v: Iterable[float], name: str = "vector") -> np.ndarray:
    """Unit vector along ``v``; a zero-length vector is a ``ValueError``."""
    a = vec3(v, name)
    n = float(np.linalg.norm(a))
    if n < _EPS:
        raise ValueError(f"{name}: {a.tolist()} has zero length")
    return a / n


def as_matrix(m, name: str = "matrix") -> np.ndarray:
    """Validate and copy ``m`` into a finite (4, 4) float64 array."""
    a = np.array(m, dtype=np.float64)
    if a.shape == (16,):
        a = a.reshape(4, 4)
    if a.shape != (4, 4):
        raise ValueError(f"{name}: expected a 4x4 matrix, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: contains NaN or infinity")
    return a


def identity() -> np.ndarray:
    """The identity matrix (``glLoadIdentity``)."""
    return np.eye(4)


def translate(x: float, y: float = None, z: float = None) -> np.ndarray:
    """``glTranslate(x, y, z)``: also accepts one 3-vector."""
    v = vec3((x, y, z) if y is not None else x, "translate")
    m = np.eye(4)
    m[:3, 3] = v
    return m


def scale(x: float, y: float = None, z: float = None) -> np.ndarray:
    """``glScale(x, y, z)``; a single number scales uniformly."""
    if y is None and np.ndim(x) == 0:
        x = y = z = x
    v = vec3((x, y, z) if y is not None else x, "scale")
    return np.diag([v[0], v[1], v[2], 1.0])


def _rotation3(angle_deg: float, axis) -> np.ndarray:
    _finite("rotate angle", float(angle_deg))
    x, y, z = normalize(axis, "rotate axis")
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    t = 1.0 - c
    # The matrix the glRotate man page gives.
    return np.array(
        [
            [x * x * t + c, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, y * y * t + c, y * z * t - x * s],
            [x * z * t - y * s, y * z * t + x * s, z * z * t + c],
        ]
    )


def rotate(angle_deg: float, x, y: float = None, z: float = None) -> np.ndarray:
    """``glRotate(angle, x, y, z)``: rotate ``angle_deg`` counter-clockwise about the axis.

    The axis may be given as three numbers or one 3-vector; it is normalised, and a zero axis
    is a ``ValueError``.
    """
    axis = (x, y, z) if y is not None else x
    m = np.eye(4)
    m[:3, :3] = _rotation3(angle_deg, axis)
    return m


def rotate_x(angle_deg: float) -> np.ndarray:
    """The course's R_x(theta) (equation 1.60)."""
    return rotate(angle_deg, 1.0, 0.0, 0.0)


def rotate_y(angle_deg: float) -> np.ndarray:
    """The course's R_y(theta) (equation 1.61)."""
    return rotate(angle_deg, 0.0, 1.0, 0.0)


def rotate_z(angle_deg: float) -> np.ndarray:
    """The course's R_z(theta) (equation 1.59)."""
    return rotate(angle_deg, 0.0, 0.0, 1.0)


def rotate_from_to(v_from, v_to) -> np.ndarray:
    """The shortest rotation taking direction ``v_from`` onto ``v_to`` (``makeRotate(from, to)``)."""
    a = normalize(v_from, "rotate from")
    b = normalize(v_to, "rotate to")
    c = float(np.dot(a, b))
    axis = np.cross(a, b)
    if np.linalg.norm(axis) < 1e-9:
        if c > 0:
            return np.eye(4)
        # Opposite directions: turn 180 degrees about any axis perpendicular to a.
        helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        axis = np.cross(a, helper)
        return rotate(180.0, axis)
    angle = math.degrees(math.atan2(float(np.linalg.norm(axis)), c))
    return rotate(angle, axis)


def rotate_axes(angle1, axis1, angle2, axis2, angle3, axis3) -> np.ndarray:
    """Three rotations, the first pair applied first: ``R3 @ R2 @ R1``.

    This is the course's (and OpenSceneGraph's) ``makeRotate(a1, ax1, a2, ax2, a3, ax3)``; as
    GL calls it is ``glRotate(a3, ax3); glRotate(a2, ax2); glRotate(a1, ax1)``.
    """
    return rotate(angle3, axis3) @ rotate(angle2, axis2) @ rotate(angle1, axis1)


def shear(xy=0.0, xz=0.0, yx=0.0, yz=0.0, zx=0.0, zy=0.0) -> np.ndarray:
    """Shear: ``x' = x + xy*y + xz*z``, ``y' = y + yx*x + yz*z``, ``z' = z + zx*x + zy*y``.

    The course's H(theta) (equation 1.66) is ``shear(xy=1/tan(theta))``.
    """
    _finite("shear", xy, xz, yx, yz, zx, zy)
    m = np.eye(4)
    m[0, 1], m[0, 2] = xy, xz
    m[1, 0], m[1, 2] = yx, yz
    m[2, 0], m[2, 1] = zx, zy
    return m


def _check_volume(kind: str, l, r, b, t, n, f) -> None:
    _finite(kind, l, r, b, t, n, f)
    if l == r:
        raise ValueError(f"{kind}: left == right ({l})")
    if b == t:
        raise ValueError(f"{kind}: bottom == top ({b})")
    if n == f:
        raise ValueError(f"{kind}: far == near ({n})")


def frustum(left, right, bottom, top, near, far) -> np.ndarray:
    """``glFrustum``: the perspective matrix the course derives (equations 1.13-1.15)."""
    _check_volume("frustum", left, right, bottom, top, near, far)
    if near <= 0 or far <= 0:
        raise ValueError(f"frustum: near and far must be > 0 (near={near}, far={far})")
    rl, tb, fn = right - left, top - bottom, far - near
    return np.array(
        [
            [2 * near / rl, 0, (right + left) / rl, 0],
            [0, 2 * near / tb, (top + bottom) / tb, 0],
            [0, 0, -(far + near) / fn, -2 * far * near / fn],
            [0, 0, -1, 0],
        ],
        dtype=np.float64,
    )


def ortho(left, right, bottom, top, near, far) -> np.ndarray:
    """``glOrtho``: the orthographic matrix (equations 1.16-1.19)."""
    _check_volume("ortho", left, right, bottom, top, near, far)
    rl, tb, fn = right - left, top - bottom, far - near
    return np.array(
        [
            [2 / rl, 0, 0, -(right + left) / rl],
            [0, 2 / tb, 0, -(top + bottom) / tb],
            [0, 0, -2 / fn, -(far + near) / fn],
            [0, 0, 0, 1],
        ],
        dtype=np.float64,
    )


def ortho2d(left, right, bottom, top) -> np.ndarray:
    """``gluOrtho2D``: ``glOrtho`` with near -1 and far 1."""
    return ortho(left, right, bottom, top, -1.0, 1.0)


def perspective(fovy_deg, aspect, near, far) -> np.ndarray:
    """``gluPerspective``: symmetric frustum, ``fovy`` in degrees, ``aspect`` = width / height."""
    _finite("perspective", fovy_deg, aspect, near, far)
    if not 0.0 < fovy_deg < 180.0:
        raise ValueError(f"perspective: fovy must be in (0, 180) degrees, got {fovy_deg}")
    if aspect <= 0:
        raise ValueError(f"perspective: aspect must be > 0, got {aspect}")
    if near <= 0:
        raise ValueError(f"perspective: near must be > 0, got {near}")
    if far == near:
        raise ValueError(f"perspective: far == near ({near})")
    if far < 0:
        raise ValueError(f"perspective: far must be > 0, got {far}")
    f = 1.0 / math.tan(math.radians(fovy_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def look_at(eye, center, up) -> np.ndarray:
    """``gluLookAt``: the view matrix of a camera at ``eye`` looking at ``center``."""
    e = vec3(eye, "look_at eye")
    c = vec3(center, "look_at center")
    fwd = c - e
    if np.linalg.norm(fwd) < _EPS:
        raise ValueError(f"look_at: eye and center are the same point {e.tolist()}")
    fwd = fwd / np.linalg.norm(fwd)
    u = normalize(up, "look_at up")
    side = np.cross(fwd, u)
    if np.linalg.norm(side) < 1e-9:
        raise ValueError(f"look_at: up {u.tolist()} is parallel to the view direction")
    side /= np.linalg.norm(side)
    u = np.cross(side, fwd)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = side, u, -fwd
    return m @ translate(-e)


def is_invertible(m) -> bool:
    """True when ``m`` is finite and numerically non-singular."""
    a = np.asarray(m, dtype=np.float64)
    if a.shape != (4, 4) or not np.all(np.isfinite(a)):
        return False
    if np.array_equal(a[3], (0.0, 0.0, 0.0, 1.0)):  # affine: only the linear part can flatten
        a = a[:3, :3]  # (a translation by 1e7 alone has a 4x4 condition number near 1e14)
    with np.errstate(all="ignore"):
        return bool(np.linalg.cond(a) < 1e13)


def invert(m) -> np.ndarray:
    """The inverse of ``m``; a singular (or non-finite) matrix is a ``ValueError``."""
    a = as_matrix(m)
    if not is_invertible(a):
        det = float(np.linalg.det(a))
        raise ValueError(f"invert: the matrix is singular (determinant {det:.3g})")
    return np.linalg.inv(a)


def transform_point(m, p) -> np.ndarray:
    """Transform a point (``w = 1``) and divide by the resulting ``w``."""
    q = np.asarray(m, dtype=np.float64) @ np.append(vec3(p, "point"), 1.0)
    if abs(q[3]) < 1e-300:
        raise ValueError(f"transform_point: the point maps to w = 0 (at infinity): {q.tolist()}")
    return q[:3] / q[3]


def transform_points(m, pts) -> np.ndarray:
    """Vectorised ``transform_point`` for an ``(N, 3)`` array (rows with ``w = 0`` give inf)."""
    p = np.asarray(pts, dtype=np.float64).reshape(-1, 3)
    m = np.asarray(m, dtype=np.float64)
    q = p @ m[:3, :3].T + m[:3, 3]
    w = p @ m[3, :3] + m[3, 3]
    if np.all(w == 1.0):
        return q
    with np.errstate(divide="ignore", invalid="ignore"):
        return q / w[:, None]


def transform_vector(m, v) -> np.ndarray:
    """Transform a direction (``w = 0``): only the upper 3x3 acts."""
    return np.asarray(m, dtype=np.float64)[:3, :3] @ vec3(v, "vector")


def transform_vectors(m, vs) -> np.ndarray:
    """Vectorised ``transform_vector`` for an ``(N, 3)`` array."""
    return np.asarray(vs, dtype=np.float64).reshape(-1, 3) @ np.asarray(m)[:3, :3].T


def normal_matrix(m) -> np.ndarray:
    """The 3x3 inverse transpose of ``m``'s upper 3x3: how normals transform."""
    a = np.asarray(m, dtype=np.float64)[:3, :3]
    det = float(np.linalg.det(a))
    if not math.isfinite(det) or abs(det) < 1e-300:
        raise ValueError("normal_matrix: the upper 3x3 is singular")
    return np.linalg.inv(a).T


def cofactor_normal_matrix(m) -> np.ndarray:
    """The cofactor of the upper 3x3 of ``m`` (one matrix or a stack ``(..., 4, 4)``), signed so
    that it keeps a mirror's normals pointing outwards.

    It is ``det * inverse-transpose``: the same directions as ``normal_matrix`` (normals are
    renormalised after it), but defined for singular matrices and cheaper: its columns are the
    cross products of the matrix's columns."""
    a = np.asarray(m, dtype=np.float64)[..., :3, :3]
    c0, c1, c2 = a[..., :, 0], a[..., :, 1], a[..., :, 2]
    cof = np.stack([np.cross(c1, c2), np.cross(c2, c0), np.cross(c0, c1)], axis=-1)
    det = np.einsum("...i,...i->...", c0, cof[..., :, 0])
    return cof * np.where(det < 0, -1.0, 1.0)[..., None, None]
