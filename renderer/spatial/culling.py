"""View-frustum culling through the scene BVH.

``frustum_planes(viewproj)`` extracts the six clip planes from ``projection @ view`` the way
Gribb and Hartmann do (with column vectors ``clip = M p``: left = row3 + row0, right = row3 -
row0, bottom/top with row1, near/far with row2), normalised so ``n . p + d`` is a signed
distance, positive inside.  It works for perspective and orthographic projections alike, in
world coordinates when ``M = projection @ view``.

``cull`` walks the scene BVH a level at a time.  Each tested volume is *outside* (wholly
behind one plane: its subtree is skipped), *inside* (in front of all six: its subtree is drawn
with no more tests) or *intersecting* (its children are tested next); a child whose volume
equals its parent's (a Transform's lone Geometry, say) takes the parent's verdict
untested.  Volumes that merely straddle planes near a corner are kept, so culling is
conservative: it never drops anything whose volume meets the frustum (a small tolerance keeps
what touches a plane).  Empty subtrees (infinite bounds) count as outside without arithmetic
on their infinities.

One level's tests are one matrix product: a box ``[lo, hi]`` times the planes' rows gives,
per plane, the distance of the corner furthest along the normal (``hi`` where the normal is
positive, ``lo`` where it is not) and of the nearest one.  The rows of a level that is tested
mostly whole are kept until a volume of that level changes (while the camera orbits a still
scene nothing is gathered again); the refit only fits boxes, so box culling of a moving scene
never pays for spheres.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from .scenebvh import _BLOCK, SceneBVH, matmul_blocked, scene_bvh

__all__ = ["frustum_planes", "cull", "CullResult"]

_EPS = 1e-9
OUTSIDE, INSIDE, STRADDLE = 0, 1, 2
_ROWS, _SIGNS = np.array([0, 0, 1, 1, 2, 2]), np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])[:, None]


def frustum_planes(viewproj) -> np.ndarray:
    """``(6, 4)`` planes ``(nx, ny, nz, d)``, unit normals pointing inwards, in the order left,
    right, bottom, top, near, far; ``p`` is inside when ``planes[:, :3] @ p + planes[:, 3] >= 0``
    for all six.  ValueError if ``viewproj`` is not a finite 4x4 or yields a degenerate plane."""
    try:
        m = np.asarray(viewproj, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"frustum_planes: {viewproj!r} is not a 4x4 matrix") from None
    if m.shape != (4, 4):
        raise ValueError(f"frustum_planes: expected a 4x4 matrix, got shape {m.shape}")
    if not np.isfinite(m).all():
        raise ValueError("frustum_planes: the matrix contains NaN or infinity")
    planes = _SIGNS * m.take(_ROWS, 0)  # row3 + row0, row3 - row0, ... row3 - row2
    planes += m[3]
    n3 = planes[:, :3]
    norm = np.sqrt((n3 * n3) @ _ONES3)
    if not (norm >= 1e-300).all() or not np.isfinite(norm).all():
        names = np.array(["left", "right", "bottom", "top", "near", "far"])
        raise ValueError(f"frustum_planes: degenerate {', '.join(names[~(norm >= 1e-300)])} plane")
    return planes / norm[:, None]


@dataclass(frozen=True)
class CullResult:
    """One frame's culling.

    ``drawn[i]`` (read-only bool, one per instance of the scene's ``WorldCache``): instance
    ``i``'s volume meets the frustum (and it is visible, when ``visible`` was given).  A
    renderer masks its draw instances with ``drawn[instances]``.
    """

    drawn: np.ndarray
    kind: str  # "box" or "sphere"
    tested: int  # volume-vs-frustum tests done
    culled_nodes: int  # instances with something to bound dropped by the frustum (subtree roots
    #                    and everything below); cameras, lights, empty groups do not count
    culled_subtrees: int  # tests that found a volume outside (each skipped a whole subtree)
    inside_subtrees: int  # tests that found a volume wholly inside (no tests below it)
    culled_geometry: int  # geometry instances dropped by the frustum
    culled_triangles: int  # their triangles
    drawn_geometry: int
    drawn_triangles: int
    flattening: int = 0  # ``cache.rebuilds`` when culled: a kept (frozen) result is stale once
    # the scene's topology changes (the instance numbering changes with it)


def _plane_rows(planes: np.ndarray, kind: str):
    """``(mat, offset, terms)``: ``mat @ row + offset`` (12,) gives each plane's largest
    signed distance over a volume plus the rounding tolerance (rows 0-5: the volume is wholly
    behind a plane where one is negative), then its smallest (rows 6-11: inside where all are
    >= 0); ``terms`` are the same as lists for ``_verdict``.  A box's row is ``[lo, hi,
    size]`` (the corner furthest along the normal takes ``hi`` where the normal is positive,
    ``lo`` where it is not), a sphere's ``[centre, radius, size]``."""
    nrm, d = planes[:, :3], planes[:, 3]
    m = 6 if kind == "box" else 4
    mat = np.zeros((12, m + 1))
    if kind == "box":
        np.minimum(nrm, 0.0, out=mat[:6, :3])
        np.maximum(nrm, 0.0, out=mat[:6, 3:6])
        mat[6:, :3], mat[6:, 3:6] = mat[:6, 3:6], mat[:6, :3]
    else:
        mat[:6, :3] = mat[6:, :3] = nrm
        mat[:6, 3], mat[6:, 3] = 1.0, -1.0
    mat[:6, m] = _EPS  # the tolerance grows with the volume's size ...
    offset = np.concatenate([d + _EPS * (1.0 + float(np.abs(d).max())), d])  # ... and the planes'
    terms = [([j for j, c in enumerate(mr) if c], [c for c in mr if c], o)
             for mr, o in zip(mat.tolist(), offset.tolist(), strict=True)]
    return mat, offset[:, None], terms


def _rows(bvh, kind: str, inst: np.ndarray):
    """``(rows, empty)`` for instances ``inst``: one row per volume, ``[lo, hi, size]`` or
    ``[centre, radius, size]`` with ``size`` the sum over the axes of ``|centre| + half
    extent`` (for the rounding tolerance); empty volumes are rows of zeros, flagged in
    ``empty`` (None when there are none)."""
    if kind == "box":
        rows = np.empty((len(inst), 7))
        vol = rows[:, :6]
        bvh._box.take(inst, 0, out=vol)
        empty = ~(vol[:, 0] <= vol[:, 3])
        a = np.abs(vol)
        rows[:, 6] = matmul_blocked(np.maximum(a[:, :3], a[:, 3:]), _ONES3)
    else:
        r = bvh.radius.take(inst)
        empty = ~(r >= 0)
        rows = np.concatenate([bvh.center.take(inst, 0), r[:, None], np.zeros((len(inst), 1))], axis=1)
        if empty.any():
            rows[empty] = 0.0
        rows[:, 4] = matmul_blocked(np.abs(rows[:, :4]), _ONES4)
    if not empty.any():
        return rows, None
    rows[empty] = 0.0
    return rows, empty


def _same(bvh, kind: str, inst: np.ndarray, par: np.ndarray) -> np.ndarray:
    """Is each instance's volume its parent's (so the parent's verdict holds for it)?"""
    b = np.ones((len(inst), 8), bool)  # the comparisons, padded to 8 bytes a row
    if kind == "box":
        np.equal(bvh._box.take(inst, 0), bvh._box.take(par, 0), out=b[:, :6])
    else:
        c, r = bvh.center, bvh.radius
        np.equal(c.take(inst, 0), c.take(par, 0), out=b[:, :3])
        np.equal(r.take(inst), r.take(par), out=b[:, 3])
    return b.view(np.uint64)[:, 0] == _ALL_TRUE


_ALL_TRUE = np.ones(8, bool).view(np.uint64)[0]
_ONES3, _ONES4 = np.ones(3), np.ones(4)


def _classify(plane_rows, rows, empty) -> np.ndarray:
    """OUTSIDE / INSIDE / STRADDLE per volume (the rows of ``_rows``)."""
    mat, offset, terms = plane_rows
    if len(rows) <= _FEW:  # the same sums in floats: numpy's cost per call would dominate
        return np.array([OUTSIDE if empty is not None and empty[j] else _verdict(terms, r)
                         for j, r in enumerate(rows.tolist())], np.int8)
    k = len(rows)
    if k <= _BLOCK:
        p = mat @ rows.T  # (12, k)
    else:  # (in blocks OpenBLAS keeps on this thread; see ``matmul_blocked``)
        p = np.empty((12, k))
        for s in range(0, k, _BLOCK):
            np.matmul(mat, rows[s:s + _BLOCK].T, out=p[:, s:s + _BLOCK])
    p += offset
    out = (p[:6] < 0).any(axis=0)  # wholly behind one plane
    if empty is not None:
        out |= empty
    res = 2 - (p[6:] >= 0).all(axis=0).view(np.int8)  # in front of all six: INSIDE
    res[out] = OUTSIDE
    return res


_FEW = 4
_camera = {}  # kind -> (viewproj bytes, plane rows): a still camera's rows are made once


def _camera_rows(viewproj, kind: str):
    """``_plane_rows(frustum_planes(viewproj), kind)``, kept while the camera stays."""
    m = np.asarray(viewproj, dtype=np.float64) if isinstance(viewproj, np.ndarray) else None
    key = m.tobytes() if m is not None and m.shape == (4, 4) else None
    got = _camera.get(kind)
    if key is not None and got is not None and got[0] == key:
        return got[1]
    rows = _plane_rows(frustum_planes(viewproj), kind)
    rows[0].flags.writeable = rows[1].flags.writeable = False
    if key is not None:
        _camera[kind] = (key, rows)
    return rows


def _verdict(terms, row) -> int:
    """``_classify`` for one volume: ``terms`` per row of ``mat`` its non-zero columns, their
    coefficients and the offset."""
    for k, (cols, coef, o) in enumerate(terms):
        for j, c in zip(cols, coef, strict=True):
            o += c * row[j]
        if o < 0:  # (rows 0-5 come first: behind a plane; then: not in front of all six)
            return OUTSIDE if k < 6 else STRADDLE
    return INSIDE


class _Levels:
    """Per scene BVH: each level's parents, per flattening; and whole levels' volume rows and
    ``same`` flags, kept until a volume at that level (or, for ``same``, the level above)
    changes."""

    def __init__(self):
        self.flat = None
        self.parents: list = []
        self.rows: dict = {}

    def refresh(self, cache) -> None:
        if self.flat != cache.rebuilds:
            self.flat, self.parents = cache.rebuilds, [cache.parent.take(idx) for idx in cache.levels]
            self.rows = {}

    def whole(self, bvh, kind, d):
        """``(rows, empty, same)`` of the whole level ``d`` (``same`` None when none is; rows
        and empty None when every volume of the level is its parent's: nothing to test)."""
        stamp = (bvh._lvver[d], bvh._lvver[d - 1] if d else -1)
        got = self.rows.get((kind, d))
        if got is None or got[0] != stamp:
            same = self.same(bvh, kind, d)
            if same is not None and same.all():
                got = (stamp, None, None, same)
            else:
                got = (stamp, *_rows(bvh, kind, bvh.cache.levels[d]),
                       same if same is not None and same.any() else None)
            self.rows[(kind, d)] = got
        return got[1:]

    def fresh(self, bvh, kind, d) -> bool:
        got = self.rows.get((kind, d))
        return got is not None and got[0] == (bvh._lvver[d], bvh._lvver[d - 1] if d else -1)

    def same(self, bvh, kind, d, sel=None):
        """``same`` for the level's instances at ``sel`` (all of them if None); None at the
        root."""
        if not d:
            return None
        idx, par = bvh.cache.levels[d], self.parents[d]
        if sel is None:
            return _same(bvh, kind, idx, par)
        if len(sel) > _FEW:
            return _same(bvh, kind, idx.take(sel), par.take(sel))
        if kind == "box":  # (a few: compared as lists)
            def vol(i):
                return bvh._box[i].tolist()
        else:
            c, r = bvh.center, bvh.radius

            def vol(i):
                return (c[i].tolist(), float(r[i]))
        return np.array([vol(idx[j]) == vol(par[j]) for j in sel.tolist()], bool)


_levels: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def cull(bvh, viewproj, kind: str = "box", visible=None) -> CullResult:
    """Cull the scene through its BVH against ``viewproj`` (``projection @ view``).

    Parameters
    ----------
    bvh : SceneBVH or Scene
        A scene is culled through ``scene_bvh(scene)``.  The BVH is refitted first (cheap
        when nothing moved).
    viewproj : (4, 4) array_like
    kind : "box" or "sphere"
        Which volumes to test.
    visible : (n,) bool, optional
        Instances that are drawn at all (``SceneBVH.visible()``); hidden subtrees are then
        neither tested nor counted as culled.

    Returns
    -------
    CullResult
    """
    if kind not in ("box", "sphere"):
        raise ValueError(f"cull: kind must be 'box' or 'sphere', not {kind!r}")
    if not isinstance(bvh, SceneBVH):
        bvh = scene_bvh(bvh)
    mat = _camera_rows(viewproj, kind)
    bvh.refit()
    cache = bvh.cache
    n = len(cache.nodes)
    hidden = None
    if visible is not None:
        visible = np.asarray(visible, bool)
        if visible.shape != (n,):
            raise ValueError(f"cull: visible has shape {visible.shape}, expected ({n},)")
        if not visible.all():
            hidden = ~visible
    if kind == "sphere":
        bvh._fit_spheres()  # (bumps the version when they were stale)
    lv = _levels.get(bvh)
    if lv is None:
        lv = _levels[bvh] = _Levels()
    lv.refresh(cache)
    state = np.zeros(n, np.int8)
    tested = outside = inside = 0
    for d, idx in enumerate(cache.levels):
        if d:
            ps = state.take(lv.parents[d])
            state[idx] = ps  # inherited verdicts; the tested: below
            test = ps == STRADDLE
        else:
            test = np.ones(len(idx), bool)
        if hidden is not None:
            h = hidden.take(idx)
            state[idx[h]] = OUTSIDE
            test &= ~h
        count = int(np.count_nonzero(test))
        if not count:
            continue
        if 2 * count >= len(idx) or lv.fresh(bvh, kind, d):  # most of the level: its rows, kept
            vol, empty, same = lv.whole(bvh, kind, d)
            if same is not None:
                if vol is None:  # (every volume of the level is its parent's)
                    continue
                test &= ~same
                count = int(np.count_nonzero(test))
            if count == len(idx):
                cand = idx
            else:
                if not count:
                    continue
                sel = np.flatnonzero(test)
                cand, vol = idx.take(sel), vol.take(sel, 0)
                empty = None if empty is None else empty.take(sel)
        else:
            sel = np.flatnonzero(test)
            same = lv.same(bvh, kind, d, sel)
            if same is not None:
                sel = sel[~same]
                if not sel.size:
                    continue
            cand = idx.take(sel)
            vol, empty = _rows(bvh, kind, cand)
        res = _classify(mat, vol, empty)
        state[cand] = res
        tested += len(cand)
        outside += int(np.count_nonzero(res == OUTSIDE))
        inside += int(np.count_nonzero(res == INSIDE))
    drawn = state > 0
    drawn.flags.writeable = False
    culled = ~drawn if visible is None else visible & ~drawn
    geo, tris = bvh._isgeo, bvh._tris
    # (a camera, a light, an empty group bound nothing: left out, but not "culled")
    culled &= bvh.lo[:, 0] <= bvh.hi[:, 0]
    cg = culled & geo
    dg = drawn & geo
    return CullResult(drawn, kind, tested, int(np.count_nonzero(culled)), outside, inside,
                      int(np.count_nonzero(cg)), int(tris[cg].sum()),
                      int(np.count_nonzero(dg)), int(tris[dg].sum()), cache.rebuilds)
