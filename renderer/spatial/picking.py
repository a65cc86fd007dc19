"""Ray picking: which geometry instance is under a pixel, and where.

The ray is built from the inverse of ``projection @ view`` (the pixel's near and far points in
NDC, un-projected), then tested against every drawn geometry instance: first its world AABB,
then, in the instance's own coordinates, every triangle with the vectorised Moller-Trumbore
test.  The nearest hit wins.  Lines and points are not pickable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import math as fm
from .visibility import visibility

__all__ = ["Hit", "ray_from_pixel", "pick", "ray_triangles"]


@dataclass(frozen=True)
class Hit:
    node: object  # the Geometry node
    path: tuple  # the nodes from the root to it
    instance: int  # instance index in the scene's WorldCache
    distance: float  # along the (unit) world ray
    point: np.ndarray  # world coordinates
    triangle: int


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
    v0, e1, e2 = tris[:, 0], tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    p = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origin - v0
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ direction) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-9)
    return np.where(hit, t, np.inf)


def _slab(origin, direction, lo, hi) -> bool:
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / direction
        t0, t1 = (lo - origin) * inv, (hi - origin) * inv
    tmin = np.nanmax(np.minimum(t0, t1))
    tmax = np.nanmin(np.maximum(t0, t1))
    return bool(tmax >= max(tmin, 0.0))


def pick(scene, origin, direction, visible_only: bool = True) -> Hit | None:
    """The nearest geometry instance hit by the world ray, or None."""
    cache = scene.cache
    bounds = cache.bounds()
    visible = visibility(cache) if visible_only else np.ones(len(cache.nodes), bool)
    origin = np.asarray(origin, dtype=np.float64)
    direction = np.asarray(direction, dtype=np.float64)
    best: Hit | None = None
    for i, node in enumerate(cache.nodes):
        if node.kind != "geometry" or not visible[i] or node.mesh.mode != "triangles":
            continue
        lo, hi = bounds[i]
        if not _slab(origin, direction, lo, hi):
            continue
        w = cache.world[i]
        try:
            inv = fm.invert(w)
        except ValueError:
            continue  # a singular (flattened) instance cannot be hit
        o = fm.transform_point(inv, origin)
        d = fm.transform_vector(inv, direction)
        mesh = node.mesh
        t = ray_triangles(o, d, mesh.positions[mesh.indices].astype(np.float64))
        k = int(np.argmin(t))
        if not np.isfinite(t[k]):
            continue
        pw = fm.transform_point(w, o + t[k] * d)
        dist = float(np.dot(pw - origin, direction))
        if best is None or dist < best.distance:
            best = Hit(node, cache.path(i), i, dist, pw, k)
    return best
