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

import math

import numpy as np

from .. import math as fm
from ..math.quat import Quat
from ..scene.node import new_id
from ..scene.transform import Transform
from .gltf_source import GltfSource

__all__ = ["local_matrix", "transform_values", "make_transform"]


def _vec(src: GltfSource, v, n: int, where: str, default) -> tuple:
    """``v`` as ``n`` finite floats (a tuple), or ``default`` when absent."""
    if v is None:
        return default
    if type(v) is list and len(v) == n and all(type(x) in (float, int) for x in v):
        out = tuple(float(x) for x in v)  # (the common case, without numpy)
        if all(math.isfinite(x) for x in out):
            return out
    try:
        a = np.asarray(v, dtype=np.float64).reshape(-1)
    except (ValueError, TypeError):
        src.fail(where, f"{v!r:.60} is not {n} numbers")
    if a.size != n or not np.isfinite(a).all() or isinstance(v, (str, bytes)):
        src.fail(where, f"{v!r:.60} is not {n} finite numbers")
    return tuple(a.tolist())


_T0, _Q0, _S1 = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), (1.0, 1.0, 1.0)


def _trs(src: GltfSource, i: int):
    got = src.placements.get(i)
    if got is not None:
        return got
    node = src.gltf.nodes[i]
    where = f"nodes[{i}]"
    t = _vec(src, node.translation, 3, f"{where}.translation", _T0)
    q = _vec(src, node.rotation, 4, f"{where}.rotation", _Q0)
    s = _vec(src, node.scale, 3, f"{where}.scale", _S1)
    if q != _Q0:
        norm = math.sqrt(sum(x * x for x in q))
        if norm < 1e-12:
            src.fail(f"{where}.rotation", "is a zero quaternion")
        q = tuple(x / norm for x in q)
    got = src.placements[i] = (t, q, s)
    return got


def local_matrix(src: GltfSource, i: int) -> np.ndarray:
    """The local 4x4 (row-major, column vectors) of ``nodes[i]`` (do not modify: cached)."""
    got = src.matrices.get(i)
    if got is not None:
        return got
    node = src.gltf.nodes[i]
    if node.matrix is not None:
        m = np.array(_vec(src, node.matrix, 16, f"nodes[{i}].matrix", None)).reshape(4, 4).T.copy()
    else:
        t, q, s = _trs(src, i)
        m = np.eye(4) if q == _Q0 else Quat(*q).matrix()
        if s != _S1:
            m[:3, :3] = m[:3, :3] * s
        m[:3, 3] = t
    src.matrices[i] = m
    return m


def _invertible(src: GltfSource, i: int) -> bool:
    if src.gltf.nodes[i].matrix is not None:
        return fm.is_invertible(local_matrix(src, i))
    s = _trs(src, i)[2]
    return all(abs(x) > 1e-12 for x in s) and \
        (s == _S1 or fm.is_invertible(local_matrix(src, i)))


def transform_values(src: GltfSource, i: int, rotation_order: str | None = None
                     ) -> tuple[dict, np.ndarray | None]:
    """``(field values, raw matrix or None)`` of the Transform for ``nodes[i]``; the Euler
    angles in ``rotation_order`` when given (else the order that reproduces it best)."""
    node = src.gltf.nodes[i]
    if node.matrix is not None:
        return {"mode": "matrix"}, local_matrix(src, i)
    t, q, s = _trs(src, i)
    values = {}
    if t != _T0:
        values["translation"] = t
    if s != _S1:
        values["scale"] = s
    if q != _Q0:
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
    """The Transform of ``nodes[i]`` named ``name`` (``extra``: field values on top)."""
    values, raw = transform_values(src, i)
    if not _invertible(src, i):
        # glTF hides a node by scaling it to zero; a Frustum Transform must be invertible
        values, raw = {"visible": False}, None
    if extra:
        values.update(extra)
        if extra.get("mode") == "components":
            raw = None
    values["name"] = name
    try:
        if raw is not None:
            values["mode"] = "matrix"
            t = Transform.from_values(node_id or new_id(), values)
            t.matrix = raw
            return t
        return Transform.from_values(node_id or new_id(), values)
    except ValueError as exc:
        src.fail(f"nodes[{i}]", " ".join(str(exc).split()))
