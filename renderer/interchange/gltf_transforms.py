"""glTF node transforms to ``Transform`` nodes, and the matrices of nodes.

A node with ``matrix`` becomes a Transform in mode "matrix" (exactly that matrix; glTF stores
it column-major, Frustum row-major); a node with TRS becomes one in mode "components":
``translation``, ``scale`` and the rotation quaternion as Euler angles in degrees.  Euler angles
in order XYZ represent every rotation, but not always to the last bit near gimbal lock, so the
angles are checked by composing them back, and another ``rotation_order`` is taken where it
reproduces the quaternion's matrix more closely.  The composition order is Frustum's default
``TRHS`` with no shear, which is glTF's ``T * R * S``.  A node scaled to zero (glTF's way of
hiding one) would be a singular Transform, which Frustum refuses: it becomes an identity
Transform that is not ``visible``, which draws the same.
"""

from __future__ import annotations

import numpy as np

from .. import math as fm
from ..math.quat import Quat
from ..scene.transform import Transform
from .gltf_source import GltfSource

__all__ = ["local_matrix", "transform_values", "make_transform"]


def _vec(src: GltfSource, v, n: int, where: str, default):
    if v is None:
        return default
    try:
        a = np.asarray(v, dtype=np.float64).reshape(-1)
    except (ValueError, TypeError):
        src.fail(where, f"{v!r:.60} is not {n} numbers")
    if a.size != n or not np.isfinite(a).all():
        src.fail(where, f"{v!r:.60} is not {n} finite numbers")
    return a


def _trs(src: GltfSource, i: int):
    node = src.gltf.nodes[i]
    where = f"nodes[{i}]"
    t = _vec(src, node.translation, 3, f"{where}.translation", np.zeros(3))
    q = _vec(src, node.rotation, 4, f"{where}.rotation", np.array([0.0, 0.0, 0.0, 1.0]))
    s = _vec(src, node.scale, 3, f"{where}.scale", np.ones(3))
    if np.linalg.norm(q) < 1e-12:
        src.fail(f"{where}.rotation", "is a zero quaternion")
    return t, q / np.linalg.norm(q), s


def local_matrix(src: GltfSource, i: int) -> np.ndarray:
    """The local 4x4 (row-major, column vectors) of ``nodes[i]``."""
    node = src.gltf.nodes[i]
    if node.matrix is not None:
        m = _vec(src, node.matrix, 16, f"nodes[{i}].matrix", None)
        return m.reshape(4, 4).T.copy()
    t, q, s = _trs(src, i)
    m = Quat(*q).matrix()
    m[:3, :3] = m[:3, :3] * s
    m[:3, 3] = t
    return m


def transform_values(src: GltfSource, i: int, rotation_order: str | None = None
                     ) -> tuple[dict, np.ndarray | None]:
    """``(field values, raw matrix or None)`` of the Transform for ``nodes[i]``; the Euler
    angles in ``rotation_order`` when given (else the order that reproduces it best)."""
    node = src.gltf.nodes[i]
    if node.matrix is not None:
        return {"mode": "matrix"}, local_matrix(src, i)
    t, q, s = _trs(src, i)
    values = {"translation": tuple(t.tolist()), "scale": tuple(s.tolist())}
    if not np.allclose(q, (0.0, 0.0, 0.0, 1.0), rtol=0, atol=0):
        r = Quat(*q).matrix()
        best = None
        for order in (rotation_order,) if rotation_order in fm.ORDERS else fm.ORDERS:
            angles = fm.euler_from_matrix(r, order)
            err = float(np.abs(fm.euler_matrix(angles, order) - r).max())
            if best is None or err < best[0] - 1e-15:
                best = (err, order, angles)
            if err < 1e-12:
                break
        values.update(rotation=tuple(float(a) for a in best[2]), rotation_order=best[1])
    return values, None


def make_transform(src: GltfSource, i: int, name: str, node_id: str | None = None,
                   extra: dict | None = None) -> Transform:
    """The Transform of ``nodes[i]`` named ``name`` (``extra``: field values on top, a Frustum
    file's own fields)."""
    values, raw = transform_values(src, i)
    if not fm.is_invertible(local_matrix(src, i)):
        # glTF hides a node by scaling it to zero; a Frustum Transform must be invertible
        values = {"visible": False}
        raw = None
    if extra:
        values.update(extra)
        if "mode" in extra and extra["mode"] == "components":
            raw = None
    try:
        if raw is not None:
            t = Transform(raw, name, **({"id": node_id} if node_id else {}))
            rest = {k: v for k, v in values.items() if k != "mode"}
            if rest:
                t.set_fields(**rest)
                t.matrix = raw
            return t
        return Transform(None, name, **({"id": node_id} if node_id else {}), **values)
    except ValueError as exc:
        src.fail(f"nodes[{i}]", " ".join(str(exc).split()))
