"""Vertex normals of any triangle mesh: the course's averaged normals (equation 1.80), area- or
angle-weighted normals, face normals, a crease angle, and flipping.

Section 1.6.4 of the course finds the normal at a vertex as the normalised sum of the normals of
the polygons around it (equation 1.80, ``n = (n1 + n2 + n3 + n4) / |n1 + n2 + n3 + n4|``), and
notes that this needs to know, for each vertex, the polygons that share it.  Here that is done
with arrays, no per-vertex Python loop:

* vertices are first *welded* by position (``weld``: equal positions, to a tolerance relative to
  the mesh's size, are one vertex), so that a seam where a mesh repeats a vertex for another
  texture coordinate or normal (the course sphere's theta = +-180 column, its fan rings) does not
  crease;
* each triangle gives its face normal ``(p1 - p0) x (p2 - p0)``, counter-clockwise = front, as
  OpenGL's default ``glFrontFace(GL_CCW)``;
* the sum at each welded vertex is weighted by ``method``: ``"average"`` (every polygon counts
  once: equation 1.80; the triangles of one planar polygon, which share its normal, count as
  that one polygon), ``"area"`` (by the triangle's area: the unnormalised cross product) or
  ``"angle"`` (by the triangle's interior angle at that corner, which does not depend on how a
  face is triangulated); ``"face"`` gives every triangle its own normal (flat facets);
* with ``crease_angle`` below 180 degrees a corner only sums the faces around its vertex whose
  normal is within that angle of its own face's (the usual crease / auto-smooth angle): a cube
  keeps its faces at 30 degrees and becomes a ball at 180.

The result is one normal per triangle corner; ``recompute`` turns it into a ``MeshData`` whose
vertices are split only where corners of one vertex got different normals (the uvs and colours
follow their vertex; outline ``edges`` use the first copy).  ``flip`` reverses each triangle's
winding and negates the normals (the surface turned inside out, as modelling tools' "flip").
``shown`` applies a geometry's settings and caches the result per (mesh, settings), so that equal
geometries still share one mesh and are drawn instanced.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from .mesh import MeshData

__all__ = ["METHODS", "face_normals", "weld", "corner_normals", "vertex_normals", "recompute",
           "flip", "shown", "COURSE_PRIMITIVES"]

METHODS = ("average", "area", "angle", "face")
# the course's own curved shapes (its sphere, closed or with open ends), whose listings give no
# normals: their default is equation 1.80
# (the colour cube is drawn unlit, its corners coloured; the Red Book icosahedron keeps the
# face normals its listing computes)
COURSE_PRIMITIVES = ("course_sphere", "course_sphere_open")
_PAIR_CHUNK = 4_000_000  # corner pairs compared at once for a crease angle


def face_normals(positions, triangles, unit: bool = True) -> np.ndarray:
    """``(M, 3)`` normals ``(p1 - p0) x (p2 - p0)`` of the triangles, unit length if ``unit``
    (a degenerate triangle's is zero), else twice the triangle's area long."""
    p = np.asarray(positions, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    n = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    if unit:
        ln = np.linalg.norm(n, axis=1, keepdims=True)
        n = np.divide(n, ln, out=np.zeros_like(n), where=ln > 0)
    return n


def _group_rows(a) -> tuple[np.ndarray, np.ndarray]:
    """For integer rows ``a`` (n, k): the group id of each row (ids in lexicographic order of
    the rows) and the index of the first row of each group.  (``np.unique(axis=0)`` sorts a
    void view, ten times slower than ``lexsort`` on the integer columns.)"""
    a = np.asarray(a, dtype=np.int64).reshape(len(a), -1)
    n = len(a)
    if not n:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    order = np.lexsort(a.T[::-1])
    s = a[order]
    new = np.ones(n, dtype=bool)
    new[1:] = (s[1:] != s[:-1]).any(axis=1)
    ids = np.empty(n, dtype=np.int64)
    ids[order] = np.cumsum(new) - 1
    return ids, order[new]


def weld(positions, tolerance: float = 1e-6) -> np.ndarray:
    """``(N,)`` welded vertex id of each vertex: vertices whose positions agree to
    ``tolerance`` times the mesh's bounding-box diagonal share an id."""
    p = np.asarray(positions, dtype=np.float64)
    if not len(p):
        return np.zeros(0, dtype=np.int64)
    size = float(np.linalg.norm(p.max(axis=0) - p.min(axis=0))) or 1.0
    return _group_rows(np.round(p / (size * tolerance)))[0]


def _corner_angles(p, t) -> np.ndarray:
    """``(M, 3)`` interior angle (radians) of each triangle at each of its corners."""
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    out = np.zeros((len(t), 3))
    for k, (o, u, v) in enumerate(((a, b, c), (b, c, a), (c, a, b))):
        e1, e2 = u - o, v - o
        l1, l2 = np.linalg.norm(e1, axis=1), np.linalg.norm(e2, axis=1)
        den = l1 * l2
        cos = np.divide(np.einsum("ij,ij->i", e1, e2), den, out=np.ones(len(t)), where=den > 0)
        out[:, k] = np.where(den > 0, np.arccos(np.clip(cos, -1.0, 1.0)), 0.0)
    return out


def _once_per_plane(g, fn) -> np.ndarray:
    """``(M, 3)`` weight 1 for the first corner of each (welded vertex, face plane) pair, 0 for
    the others: equation 1.80 sums the normals of the *polygons* around a vertex, and the
    triangles of one planar polygon (a quad of a strip, a cube's face) share its normal."""
    q = np.round(np.repeat(fn, 3, axis=0) * 1e5).astype(np.int64)
    _, first = _group_rows(np.column_stack([g.reshape(-1), q]))
    w = np.zeros(g.size)
    w[first] = 1.0
    return w.reshape(-1, 3)


def _sum_at(index, rows, n) -> np.ndarray:
    """``(n, 3)``: the sum of ``rows`` at each ``index`` (``np.add.at``, by ``bincount``)."""
    return np.stack([np.bincount(index, rows[:, k], minlength=n) for k in range(3)], axis=1)


def _normalise(v) -> np.ndarray:
    ln = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, ln, out=np.zeros_like(v), where=ln > 1e-300)


def _check(method: str, crease_angle: float) -> float:
    if method not in METHODS:
        raise ValueError(f"normals: method {method!r} must be one of {', '.join(METHODS)}")
    c = float(crease_angle)
    if not (0.0 <= c <= 180.0):
        raise ValueError(f"normals: crease angle {crease_angle!r} must be from 0 to 180 degrees")
    return c


def corner_normals(positions, triangles, method: str = "average", crease_angle: float = 180.0,
                   welded=None) -> np.ndarray:
    """``(M, 3, 3)`` unit normal at each corner of each triangle (see the module docstring).

    ``welded`` is the welded id per vertex (``weld(positions)`` if None).  A corner whose sum
    is zero (only degenerate faces around it) gets its face's normal, else ``(0, 0, 1)``."""
    crease = _check(method, crease_angle)
    p = np.asarray(positions, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    raw = face_normals(p, t, unit=False)
    fn = _normalise(raw)
    if method == "face":
        out = np.repeat(fn[:, None, :], 3, axis=1)
    else:
        g = (weld(p) if welded is None else np.asarray(welded, dtype=np.int64))[t]  # (M, 3)
        if method == "average":
            w = np.repeat(fn[:, None, :], 3, axis=1) * _once_per_plane(g, fn)[:, :, None]
        elif method == "area":
            w = np.repeat(raw[:, None, :] / 2.0, 3, axis=1)
        else:
            w = fn[:, None, :] * _corner_angles(p, t)[:, :, None]
        if crease >= 180.0:
            acc = _sum_at(g.reshape(-1), w.reshape(-1, 3), int(g.max()) + 1 if g.size else 0)
            out = _normalise(acc[g])
        else:
            out = _creased(g.reshape(-1), w.reshape(-1, 3), np.repeat(fn, 3, axis=0),
                           math.cos(math.radians(crease))).reshape(-1, 3, 3)
    bad = ~(np.linalg.norm(out, axis=2) > 0.5)
    if bad.any():
        fallback = np.where(np.linalg.norm(fn, axis=1, keepdims=True) > 0.5, fn, (0.0, 0.0, 1.0))
        out[bad] = np.repeat(fallback[:, None, :], 3, axis=1)[bad]
    return out


def _creased(group, weights, face_n, cos_limit) -> np.ndarray:
    """Per corner: the normalised sum of the ``weights`` of the corners of its welded vertex
    whose face normal is within the crease of its own (``dot >= cos_limit``)."""
    c = len(group)
    order = np.argsort(group, kind="stable")
    gs = group[order]
    counts = np.bincount(gs)
    start = np.concatenate([[0], np.cumsum(counts)])[:-1]
    rep = counts[gs]  # pairs each sorted corner makes
    out = np.zeros((c, 3))
    i0 = 0
    while i0 < c:  # chunks of sorted corners, at most _PAIR_CHUNK pairs each (one at least)
        csum = np.cumsum(rep[i0:])
        i1 = i0 + max(1, int(np.searchsorted(csum, _PAIR_CHUNK, side="right")))
        r = rep[i0:i1]
        a = np.repeat(np.arange(i0, i1), r)  # sorted position of the corner
        off = np.arange(len(a)) - np.repeat(np.cumsum(r) - r, r)
        b = start[gs[a]] + off  # sorted position of a corner of the same vertex
        ca, cb = order[a], order[b]
        keep = np.einsum("ij,ij->i", face_n[ca], face_n[cb]) >= cos_limit - 1e-12
        keep |= ca == cb
        out += _sum_at(ca[keep], weights[cb[keep]], c)
        i0 = i1
    return _normalise(out)


def vertex_normals(positions, triangles, method: str = "average") -> np.ndarray:
    """``(N, 3)`` one smooth unit normal per vertex (welded by position; no crease): the
    normalised sum over the faces around it, weighted by ``method`` (not ``"face"``).  A vertex
    no triangle uses gets ``(0, 0, 1)``."""
    if method == "face":
        raise ValueError("normals: 'face' normals are per triangle, not per vertex")
    p = np.asarray(positions, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    cn = corner_normals(p, t, method)
    out = np.tile((0.0, 0.0, 1.0), (len(p), 1))
    out[t.reshape(-1)] = cn.reshape(-1, 3)
    return out


def recompute(mesh: MeshData, method: str = "average", crease_angle: float = 180.0) -> MeshData:
    """``mesh`` with normals made by ``method`` (``METHODS``) and ``crease_angle`` (degrees):
    vertices split only where one vertex's corners got different normals.  Line and point
    meshes are returned as they are."""
    _check(method, crease_angle)
    if mesh.mode != "triangles" or not len(mesh.indices):
        return mesh
    t = mesh.indices.astype(np.int64)
    n_vert = mesh.vertex_count
    cn = corner_normals(mesh.positions, t, method, crease_angle).astype(np.float32).reshape(-1, 3)
    v = t.reshape(-1)
    used = np.zeros(n_vert, dtype=bool)
    used[v] = True
    unused = np.flatnonzero(~used)  # kept (edges or points may use them)
    if len(unused):
        keep_n = mesh.normals[unused] if mesh.normals is not None else \
            np.tile(np.float32((0, 0, 1)), (len(unused), 1))
        v = np.concatenate([v, unused])
        cn = np.vstack([cn, keep_n])
    cn = cn + np.float32(0.0)  # (-0.0 is 0.0: the same normal, the same bits)
    inverse, first = _group_rows(np.column_stack([v, cn.view(np.int32)]))
    src = v[first]  # the original vertex of each new one (sorted: first copies in order)
    normals = cn[first]
    idx = inverse[: t.size].reshape(-1, 3)
    edges = None
    if mesh.edges is not None:
        edges = np.searchsorted(src, mesh.edges.astype(np.int64))
    uvs = None if mesh.uvs is None else mesh.uvs[src]
    colors = None if mesh.colors is None else mesh.colors[src]
    return MeshData(mesh.positions[src], idx, normals, uvs, colors,
                    mode=mesh.mode, edges=edges, name=mesh.name)


def flip(mesh: MeshData) -> MeshData:
    """``mesh`` turned inside out: every triangle's winding reversed (front becomes back) and
    the normals negated.  Line and point meshes are returned as they are."""
    if mesh.mode != "triangles":
        return mesh
    normals = None if mesh.normals is None else -mesh.normals
    return MeshData(mesh.positions, mesh.indices[:, ::-1], normals, mesh.uvs, mesh.colors,
                    mode=mesh.mode, edges=mesh.edges, name=mesh.name)


_shown: weakref.WeakValueDictionary = weakref.WeakValueDictionary()


def shown(mesh: MeshData, method: str | None, crease_angle: float = 180.0,
          flipped: bool = False) -> MeshData:
    """The mesh a geometry draws: ``mesh`` with its normals recomputed by ``method`` (None:
    as built) and ``crease_angle``, then flipped if ``flipped``.  Cached per (mesh, settings)
    while anything holds the result (the geometry drawing it), so geometries with equal meshes
    and settings share one result."""
    if method is None and not flipped:
        return mesh
    key = (mesh.id, method, float(crease_angle), bool(flipped))
    out = _shown.get(key)
    if out is None:
        out = mesh if method is None else recompute(mesh, method, crease_angle)
        if flipped:
            out = flip(out)
        if out is not mesh:
            _shown[key] = out
    return out
