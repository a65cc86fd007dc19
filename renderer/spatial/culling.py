"""View-frustum culling through the scene BVH.

``frustum_planes(viewproj)`` extracts the six clip planes from ``projection @ view`` the way
Gribb and Hartmann do (with column vectors ``clip = M p``: left = row3 + row0, right = row3 -
row0, bottom/top with row1, near/far with row2), normalised so ``n . p + d`` is a signed
distance, positive inside.  It works for perspective and orthographic projections alike, in
world coordinates when ``M = projection @ view``.

``cull`` walks the scene BVH a level at a time.  Each tested volume is *outside* (wholly
behind one plane: its subtree is skipped), *inside* (in front of all six: its subtree is drawn
with no more tests) or *intersecting* (its children are tested next); a child whose volume
equals its parent's (a Transform's lone Geometry) takes the parent's verdict untested.  Volumes that merely
straddle planes near a corner are kept, so culling is conservative: it never drops anything
whose volume meets the frustum (a small tolerance keeps what touches a plane).  Empty
subtrees (infinite bounds) count as outside without arithmetic on their infinities.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .scenebvh import SceneBVH, scene_bvh

__all__ = ["frustum_planes", "cull", "CullResult"]

_EPS = 1e-9
OUTSIDE, INSIDE, STRADDLE = 0, 1, 2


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
    r = m
    planes = np.array([r[3] + r[0], r[3] - r[0], r[3] + r[1], r[3] - r[1], r[3] + r[2], r[3] - r[2]])
    norm = np.linalg.norm(planes[:, :3], axis=1)
    if (norm < 1e-300).any() or not np.isfinite(norm).all():
        names = np.array(["left", "right", "bottom", "top", "near", "far"])
        raise ValueError(f"frustum_planes: degenerate {', '.join(names[norm < 1e-300])} plane")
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
    culled_nodes: int  # instances dropped by the frustum (subtree roots and everything below)
    culled_subtrees: int  # tests that found a volume outside (each skipped a whole subtree)
    inside_subtrees: int  # tests that found a volume wholly inside (no tests below it)
    culled_geometry: int  # geometry instances dropped by the frustum
    culled_triangles: int  # their triangles
    drawn_geometry: int
    drawn_triangles: int
    flattening: int = 0  # ``cache.rebuilds`` when culled: a kept (frozen) result is stale once
    # the scene's topology changes (the instance numbering changes with it)


def _classify(planes, cols, empty, kind):
    """OUTSIDE / INSIDE / STRADDLE per volume; ``cols`` are columns of ``SceneBVH.derived()``
    (centre x y z, then half extents or radius, then a size for the rounding tolerance)."""
    x, y, z = cols[0], cols[1], cols[2]
    tol = _EPS * (1.0 + cols[-1] + np.abs(planes[:, 3]).max())
    out = empty.copy()
    inside = np.ones(len(x), bool)
    for nx, ny, nz, d in planes:  # one plane at a time over (k,) columns: no short-axis reductions
        s = x * nx + y * ny + z * nz + d  # signed distance of the centre
        if kind == "box":  # a box reaches sum |n_i| e_i along the normal
            r = cols[3] * abs(nx) + cols[4] * abs(ny) + cols[5] * abs(nz)
        else:  # a sphere reaches its radius
            r = cols[3]
        out |= s + r < -tol
        inside &= s - r >= 0
    res = np.full(len(x), STRADDLE, np.int8)
    res[inside] = INSIDE
    res[out] = OUTSIDE
    return res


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
    planes = frustum_planes(viewproj)
    bvh.refit()
    cache = bvh.cache
    n = len(cache.nodes)
    if visible is not None:
        visible = np.asarray(visible, bool)
        if visible.shape != (n,):
            raise ValueError(f"cull: visible has shape {visible.shape}, expected ({n},)")
    dv = bvh.derived()
    lrows, lempty = dv[kind + "_levels"], dv[kind + "_empty_levels"]
    state = np.zeros(n, np.int8)
    tested = outside = inside = 0
    for d, idx in enumerate(cache.levels):
        if d == 0:
            test = np.ones(len(idx), bool)
        else:
            ps = state[dv["parent"][d]]
            test = (ps == STRADDLE) & ~dv["same"][d]
            state[idx] = np.where(test, OUTSIDE, ps)  # inherited verdicts; the tested: below
        if visible is not None:
            shown = visible[idx]
            state[idx[~shown]] = OUTSIDE
            test &= shown
        if test.all():
            cand, cols, empty = idx, lrows[d], lempty[d]
        else:
            sel = np.flatnonzero(test)
            if not sel.size:
                continue
            cand, cols, empty = idx[sel], lrows[d][:, sel], lempty[d][sel]
        res = _classify(planes, cols, empty, kind)
        state[cand] = res
        tested += len(cand)
        outside += int(np.count_nonzero(res == OUTSIDE))
        inside += int(np.count_nonzero(res == INSIDE))
    drawn = state > 0
    drawn.flags.writeable = False
    live = visible if visible is not None else np.ones(n, bool)
    culled = live & ~drawn
    geo, tris = bvh._isgeo, bvh._tris
    return CullResult(drawn, kind, tested, int(culled.sum()), outside, inside,
                      int((culled & geo).sum()), int(tris[culled].sum()),
                      int((drawn & geo).sum()), int(tris[drawn].sum()), cache.rebuilds)
