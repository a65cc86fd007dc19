"""``KHR_texture_transform`` as the texture matrix, in OpenGL's texture-coordinate frame.

glTF puts the uv origin at the image's top-left corner, OpenGL's (s, t) at the bottom-left:
Frustum's meshes carry ``t = 1 - v``.  The extension's matrix ``M = T(offset) R(rotation)
S(scale)`` (with glTF's ``R = [[cos, sin], [-sin, cos]]``) acts on (u, v), so on (s, t) it is
``F M F`` with ``F: (u, v) -> (u, 1 - v)`` (its own inverse).  It fills the (s, t, q) rows and
columns of the 4x4 ``GL_TEXTURE`` matrix (``Texture.matrix``, matrix mode).  Export reverses
this when the matrix is such a product, and says so when it is not (a shear, a matrix acting
on r or q).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["texture_transform_from_gltf", "texture_transform_to_gltf", "EXTENSION"]

EXTENSION = "KHR_texture_transform"
_F = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 1.0], [0.0, 0.0, 1.0]])


def _gltf_matrix(offset, rotation, scale) -> np.ndarray:
    c, s = math.cos(rotation), math.sin(rotation)
    t = np.array([[1.0, 0.0, offset[0]], [0.0, 1.0, offset[1]], [0.0, 0.0, 1.0]])
    r = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    return t @ r @ np.diag([scale[0], scale[1], 1.0])


def texture_transform_from_gltf(ext: dict, *, where: str = "KHR_texture_transform") -> np.ndarray:
    """The 4x4 texture matrix for the extension's dict (offset, rotation radians, scale)."""
    try:
        offset = [float(v) for v in ext.get("offset", (0.0, 0.0))]
        rotation = float(ext.get("rotation", 0.0))
        scale = [float(v) for v in ext.get("scale", (1.0, 1.0))]
    except (TypeError, ValueError):
        raise ValueError(f"{where}: offset, rotation and scale must be numbers") from None
    if len(offset) != 2 or len(scale) != 2 or not all(map(math.isfinite, offset + scale + [rotation])):
        raise ValueError(f"{where}: offset and scale need 2 finite numbers, rotation 1")
    m3 = _F @ _gltf_matrix(offset, rotation, scale) @ _F
    m = np.eye(4)
    idx = [0, 1, 3]
    m[np.ix_(idx, idx)] = m3
    return m


def texture_transform_to_gltf(matrix) -> tuple[dict | None, str | None]:
    """The extension's dict for a 4x4 texture matrix (None for the identity), or
    ``(None, note)`` when the matrix is not offset-rotation-scale in (s, t)."""
    m = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
    if np.allclose(m, np.eye(4), atol=1e-12):
        return None, None
    idx = [0, 1, 3]
    rest = m.copy()
    rest[np.ix_(idx, idx)] = np.eye(3)
    if not np.allclose(rest, np.eye(4), atol=1e-9) or not np.allclose(m[3, [0, 1]], 0.0, atol=1e-9) \
            or abs(m[3, 3] - 1.0) > 1e-9:
        return None, "its texture matrix acts on r or q or is projective (no KHR_texture_transform form)"
    g = _F @ m[np.ix_(idx, idx)] @ _F
    a = g[:2, :2]
    sx = math.hypot(a[0, 0], a[1, 0])
    if sx < 1e-12:
        return None, "its texture matrix is singular"
    c, s = a[0, 0] / sx, -a[1, 0] / sx
    sy = float(np.linalg.det(a)) / sx
    if not (abs(a[0, 1] - s * sy) < 1e-6 and abs(a[1, 1] - c * sy) < 1e-6):
        return None, "its texture matrix has a shear (no KHR_texture_transform form)"
    out = {"offset": [float(g[0, 2]), float(g[1, 2])], "rotation": math.atan2(s, c),
           "scale": [sx, sy]}
    return out, None
