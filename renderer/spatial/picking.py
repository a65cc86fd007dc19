"""Ray picking: which geometry instance is under a pixel, and where.

The ray is built from the inverse of ``projection @ view`` (the pixel's near and far points in
NDC, un-projected).  ``pick`` walks the scene BVH (``scenebvh``): a level at a time it keeps
only the instances whose subtree box the ray enters (a missed group skips its whole
subtree), then visits the drawn triangle-mesh instances nearest entry first, each through its
mesh BVH in the instance's own coordinates, and stops once the next box starts beyond the
nearest hit.  ``pick_brute`` is the reference it must agree with: every instance's box, then
Moller-Trumbore over all its triangles.  Lines and points are not pickable; a singular
(flattened) instance cannot be hit; hidden and Switch-excluded instances are skipped.

An affine map keeps the ray parameter: the local ray ``inv(W) (origin + t direction)`` reaches
the same point at the same ``t``, so local ``t`` is the world distance along the unit ray.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import math as fm
from .bvh import check_ray, mesh_bvh, moller_trumbore, slab
from .visibility import visibility

__all__ = ["Hit", "ray_from_pixel", "pick", "pick_brute", "ray_triangles"]


@dataclass(frozen=True)
class Hit:
    """A picked triangle.

    ``normal`` is the triangle's unit geometric normal in world coordinates, turned to face
    the ray's origin (so ``dot(normal, direction) <= 0``).
    """

    node: object  # the Geometry node
    path: tuple  # the nodes from the root to it
    instance: int  # instance index in the scene's WorldCache
    distance: float  # along the (unit) world ray
    point: np.ndarray  # world coordinates
    triangle: int  # index into the mesh's triangles (indices rows)
    normal: np.ndarray = field(default=None, compare=False)


def ray_from_pixel(view, projection, x: float, y: float, width: int, height: int):
    """World-space ``(origin, unit direction)`` through pixel (x, y), y measured from the top."""
    inv = fm.invert(np.asarray(projection) @ np.asarray(view))
    nx, ny = 2.0 * (x + 0.5) / width - 1.0, 1.0 - 2.0 * (y + 0.5) / height
    p0 = fm.transform_point(inv, (nx, ny, -1.0))
    p1 = fm.transform_point(inv, (nx, ny, 1.0))
    d = p1 - p0
    return p0, d / np.linalg.norm(d)


def ray_triangles(origin, direction, tris: np.ndarray) -> np.ndarray:
    """Distances along the ray to each triangle ``(n, 3, 3)``; ``inf`` where it misses."""
    tris = np.asarray(tris, dtype=np.float64)
    o = np.asarray(origin, dtype=np.float64)
    d = np.asarray(direction, dtype=np.float64)
    return moller_trumbore(o, d, tris[:, 0], tris[:, 1], tris[:, 2])


def _unit_ray(origin, direction):
    o, d = check_ray(origin, direction)
    return o, d / np.linalg.norm(d)


def _local_ray(w, origin, direction):
    """``(inverse world matrix, local origin, local direction)``, or None if ``w`` is singular."""
    try:
        inv = fm.invert(w)
    except ValueError:
        return None  # a singular (flattened) instance cannot be hit
    return inv, fm.transform_point(inv, origin), fm.transform_vector(inv, direction)


def _hit(w, o, d, t, origin, direction) -> tuple[float, np.ndarray]:
    """World distance and point of local ray parameter ``t`` (the same formula for both picks)."""
    pw = fm.transform_point(w, o + t * d)
    return float(np.dot(pw - origin, direction)), pw


def _make_hit(cache, i, k, dist, pw, inv, direction) -> Hit:
    mesh = cache.nodes[i].mesh
    v = mesh.positions[mesh.indices[k]].astype(np.float64)
    nl = np.cross(v[1] - v[0], v[2] - v[0])
    nw = inv[:3, :3].T @ nl  # normals transform by the inverse transpose
    nw = nw / np.linalg.norm(nw)
    if np.dot(nw, direction) > 0:
        nw = -nw
    nw.flags.writeable = False
    return Hit(cache.nodes[i], cache.path(i), i, dist, pw, k, nw)


def pick(scene, origin, direction, visible_only: bool = True) -> Hit | None:
    """The nearest drawn triangle-mesh instance hit by the world ray, or None.

    Parameters
    ----------
    scene : Scene
    origin, direction : array_like (3,)
        The world ray; ``direction`` need not be unit length (it is normalised, and
        ``Hit.distance`` is measured along the unit ray).
    visible_only : bool
        Skip hidden and Switch-excluded instances (the default).

    Raises ValueError for a NaN, infinite or zero direction (or a non-finite origin).
    """
    from .scenebvh import scene_bvh

    origin, direction = _unit_ray(origin, direction)
    bvh = scene_bvh(scene)
    bvh.refit()
    cache = bvh.cache
    cand, entry = bvh.ray_candidates(origin, direction)
    ok = bvh.pickable(visible_only)[cand]
    cand, entry = cand[ok], entry[ok]
    order = np.lexsort((cand, entry))
    best = None  # (distance, instance, triangle, point, inverse)
    for j in order:
        i, t0 = int(cand[j]), float(entry[j])
        if best is not None and t0 > best[0] * (1 + 1e-9) + 1e-12:
            break  # every remaining box starts beyond the nearest hit
        w = cache.world[i]
        loc = _local_ray(w, origin, direction)
        if loc is None:
            continue
        inv, o, d = loc
        r = mesh_bvh(cache.nodes[i].mesh).ray(
            o, d, np.inf if best is None else best[0] * (1 + 1e-9) + 1e-12)
        if r is None:
            continue
        dist, pw = _hit(w, o, d, r[0], origin, direction)
        if best is None or (dist, i) < (best[0], best[1]):
            best = (dist, i, r[1], pw, inv)
    if best is None:
        return None
    return _make_hit(cache, best[1], best[2], best[0], best[3], best[4], direction)


def pick_brute(scene, origin, direction, visible_only: bool = True) -> Hit | None:
    """``pick`` by brute force (the reference for tests): every instance whose world box the
    ray enters, every one of its triangles."""
    origin, direction = _unit_ray(origin, direction)
    cache = scene.cache
    bounds = cache.bounds()
    vis = visibility(cache)
    best = None
    for i, node in enumerate(cache.nodes):
        if node.kind != "geometry" or node.mesh.mode != "triangles" or (visible_only and not vis[i]):
            continue
        tmin, tmax = slab(origin, direction, bounds[i, :1] - 1e-9 * (1 + np.abs(bounds[i, :1])),
                          bounds[i, 1:] + 1e-9 * (1 + np.abs(bounds[i, 1:])))
        if not tmax[0] >= max(tmin[0], 0.0):
            continue
        w = cache.world[i]
        loc = _local_ray(w, origin, direction)
        if loc is None:
            continue
        inv, o, d = loc
        mesh = node.mesh
        t = ray_triangles(o, d, mesh.positions[mesh.indices].astype(np.float64))
        if not t.size:
            continue
        k = int(np.argmin(t))
        if not np.isfinite(t[k]):
            continue
        dist, pw = _hit(w, o, d, t[k], origin, direction)
        if best is None or dist < best[0]:
            best = (dist, i, k, pw, inv)
    if best is None:
        return None
    return _make_hit(cache, best[1], best[2], best[0], best[3], best[4], direction)
