"""Brute-force references and test scenes for the BSP tests (no GL, no Qt)."""

from __future__ import annotations

import numpy as np

from renderer.spatial.picking import ray_triangles
from renderer.spatial.polygons import PolygonSoup


def hits(soup: PolygonSoup, origin, direction) -> np.ndarray:
    """Distance along the ray to every polygon of ``soup`` (inf where it misses), by
    Moller-Trumbore on the fans of every polygon: the brute-force reference."""
    tris, tp = soup.triangulate()
    t = ray_triangles(np.asarray(origin, float), np.asarray(direction, float),
                      soup.positions[tris])
    out = np.full(soup.polygon_count, np.inf)
    np.minimum.at(out, tp, t)
    return out


def rays_at(soup: PolygonSoup, eye, count, rng):
    """Directions from ``eye`` towards random points inside random polygons of ``soup``."""
    tris, _ = soup.triangulate()
    pick = rng.integers(0, len(tris), count)
    w = rng.dirichlet((1, 1, 1), count)
    pts = np.einsum("ki,kij->kj", w, soup.positions[tris[pick]])
    d = pts - eye
    return d / np.linalg.norm(d, axis=1)[:, None]


def order_violations(soup, order, eye, dirs, far_to_near=True, tie=1e-9):
    """Rays along which two polygons that the ray hits are drawn in the wrong order (a nearer
    one before a farther one, for a painter's order)."""
    rank = np.full(soup.polygon_count, -1)
    rank[order] = np.arange(len(order))
    bad = []
    for d in dirs:
        t = hits(soup, eye, d)
        hit = np.flatnonzero(np.isfinite(t))
        hit = hit[np.argsort(-t[hit] if far_to_near else t[hit], kind="stable")]
        for a, b in zip(hit[:-1], hit[1:], strict=True):
            if abs(t[a] - t[b]) <= tie * max(1.0, t[a]):
                continue
            if rank[a] < 0 or rank[b] < 0 or rank[a] > rank[b]:
                bad.append((d, int(a), int(b)))
                break
    return bad


def random_triangles(rng, n, size=0.15, box=1.0):
    """``n`` random triangles in a box (they intersect one another)."""
    c = rng.uniform(-box, box, (n, 1, 3))
    return list(c + rng.normal(0, size, (n, 3, 3)))


def separate_triangles(rng, cells=6, spread=0.45):
    """One random triangle inside each cell of a ``cells**3`` grid (corners within ``spread``
    of the cell's centre): none intersect."""
    g = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 3)
    out = []
    for c in g:
        out.append(c + 0.5 + rng.uniform(-spread, spread, (3, 3)))
    return out


def cyclic_bars():
    """The course's figure 2.12 (right): three long quads, each over one and under the next (the
    bars of the cyclic-overlap example)."""
    from renderer.examples_hsr import cyclic_bars as bars

    return bars()


def ancestor_violation(tree) -> float:
    """How far a fragment corner lies on the wrong side of an ancestor's plane (a corner of the
    front subtree behind it, or of the back subtree in front of it): 0 in a correct tree."""
    frag = tree.polygons
    corners_of = np.repeat(np.arange(frag.polygon_count), np.diff(frag.offsets))
    p = frag.positions[frag.indices]
    cur = tree.fragment_node[corners_of].copy()
    worst = 0.0
    while True:
        par = tree.parent[cur]
        up = par >= 0
        if not up.any():
            return worst
        pl = tree.plane[par[up]]
        s = np.einsum("ij,ij->i", p[up], pl[:, :3]) + pl[:, 3]
        in_front = tree.front[par[up]] == cur[up]
        worst = max(worst, float(np.max(np.where(in_front, -s, s), initial=0.0)))
        cur = np.where(up, par, cur)
