"""BSP trees over a polygon soup: the course's Build_BSP_Tree and Draw_BSP_Tree (2.5.1, 2.6.1).

``build_bsp(soup, strategy=...)`` returns a ``BSPTree`` of flat node arrays in preorder (a node,
its whole front subtree, then its whole back subtree, so node ``i``'s subtree is the id range
``[i, end[i])``):

- ``plane`` ``(N, 4)``: the partition plane, ``n.x + d``, front side positive.
- ``front``, ``back``, ``parent`` ``(N,)``: node ids, -1 for none; ``depth`` ``(N,)``, root 0.
- ``node_offsets`` ``(N + 1,)``: node ``i``'s coincident polygons are the fragments
  ``node_offsets[i]:node_offsets[i + 1]`` (fragments are stored grouped by node, in preorder).
- ``polygons``: a ``PolygonSoup`` of the fragments after splitting (same attribute layout as the
  input, attributes interpolated along split edges; ``origin`` = input polygon index,
  ``owner`` / ``source`` copied from it, ``plane`` the input polygon's plane).
- ``fragment_node`` ``(F,)``: the node each fragment belongs to (sorted).
- ``stats``: nodes, depth (levels), polygons_in, polygons_out, splits, strategy, eps, seconds.

Queries from an eye: ``back_to_front`` / ``front_to_back`` (fragment indices), ``object_order``
and ``nearest_object`` (owners), ``eye_path`` (the walk of figure 2.13(d)), ``ray`` (nearest
fragment along a ray), ``draw_batches`` (the painter's triangle list in runs of one owner, for
GL); for the views: ``partition_planes`` (each plane clipped to a box and its cell),
``node_info`` and ``children`` (a tree widget).

Traversal without walking nodes: Draw_BSP_Tree visits a node's far subtree, its polygons, then
its near subtree, so in the output each node's subtree fills one contiguous range.  A node's
range starts where its parent's does, plus (for the child drawn second) the size of the child
drawn first and the parent's own polygons: a per-node ``delta`` that depends only on the eye's
side of the parent.  The start of every node is the sum of ``delta`` over its ancestors, which
for preorder ids is one ``cumsum`` of ``delta`` with ``-delta`` added at ``end[i]`` (each subtree
is an id range).  Every fragment is then scattered to its node's start plus its rank in the
node: a back-to-front order of 10,000 polygons is about ten numpy calls, independent of depth.
"""

from __future__ import annotations

import numpy as np

from .bsp_build import MAX_POLYGONS, STRATEGIES, build_arrays
from .picking import ray_triangles
from .polygons import PolygonSoup, csr_take, split_convex

__all__ = ["BSPTree", "build_bsp", "STRATEGIES"]


def build_bsp(soup: PolygonSoup, strategy: str = "first", weight: float = 0.5,
              candidates: int = 16, eps: float | None = None, leaf_size: int = 2,
              axis_depth: int | None = None, max_polygons: int = MAX_POLYGONS) -> BSPTree:
    """Build a BSP tree of ``soup`` (see ``bsp_build`` for the strategies).

    ``strategy``: first | least_splits | balanced | mixed | axis; ``weight`` (0..1): mixed's
    ``weight * splits + (1 - weight) * imbalance``; ``candidates``: polygons scored per node;
    ``eps`` (default ``1e-7`` of the soup's largest extent): a corner or an eye this close to a
    plane is on it; ``leaf_size`` / ``axis_depth``: where ``axis`` stops using axis planes.
    ``max_polygons``: a build whose fragments pass it stops with a ``ValueError`` naming the
    strategy.  Polygons must be convex (as the course assumes; ``soup_from_scene`` gives convex ones).
    An empty soup gives an empty tree (no nodes; every traversal is empty).  Bad parameters
    raise ``ValueError``.
    """
    if not isinstance(soup, PolygonSoup):
        raise ValueError(f"build_bsp needs a PolygonSoup, not {type(soup).__name__}")
    return BSPTree(build_arrays(soup, strategy, weight, candidates, eps, leaf_size, axis_depth,
                                max_polygons))


def _ro(a):
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


class BSPTree:
    """A built BSP tree (see the module docstring for the arrays)."""

    def __init__(self, arrays: dict):
        for k in ("plane", "front", "back", "parent", "depth", "end", "node_offsets"):
            setattr(self, k, _ro(arrays[k]))
        self.polygons: PolygonSoup = arrays["fragments"]
        self.fragment_node = _ro(arrays["fragment_node"])
        self.stats: dict = arrays["stats"]
        self.eps: float = self.stats["eps"]
        n = len(self.plane)
        own = np.diff(self.node_offsets)
        # subtree polygon counts: own counts summed over each preorder id range
        c = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(own, out=c[1:])
        self._own = own
        self._sub = c[self.end] - c[:-1]
        self._sub_f = np.where(self.front >= 0, self._sub[np.maximum(self.front, 0)], 0)
        self._sub_b = np.where(self.back >= 0, self._sub[np.maximum(self.back, 0)], 0)
        kid = np.arange(1, n)
        p = self.parent[kid]
        self._kid, self._kid_parent = kid, p
        self._kid_is_front = self.front[p] == kid
        self._local = np.arange(self.polygons.polygon_count) - self.node_offsets[self.fragment_node]

    @property
    def node_count(self) -> int:
        return len(self.plane)

    def __len__(self) -> int:
        return self.node_count

    # traversals ----------------------------------------------------------------------------
    def _side(self, eye) -> np.ndarray:
        eye = np.asarray(eye, dtype=np.float64).reshape(-1)
        if eye.shape != (3,) or not np.isfinite(eye).all():
            raise ValueError(f"BSP eye must be a finite 3-vector, got {eye.tolist()}")
        s = self.plane[:, :3] @ eye + self.plane[:, 3]
        return np.where(s > self.eps, 1, np.where(s < -self.eps, -1, 0))

    def back_to_front(self, eye) -> np.ndarray:
        """Fragment indices far to near from ``eye`` (the course's Draw_BSP_Tree): in front of a
        node's plane, its back subtree, its polygons, its front subtree; behind it, the reverse;
        on the plane, the front subtree then the back subtree, the node's polygons (seen edge-on)
        left out."""
        n = self.node_count
        side = self._side(eye)
        if n == 0:
            return np.zeros(0, dtype=np.int64)
        kid, p = self._kid, self._kid_parent
        sp = side[p]
        delta = np.zeros(n, dtype=np.int64)
        delta[kid] = np.where(self._kid_is_front,
                              np.where(sp > 0, self._sub_b[p] + self._own[p], 0),
                              np.where(sp < 0, self._sub_f[p] + self._own[p],
                                       np.where(sp == 0, self._sub_f[p], 0)))
        diff = delta - np.bincount(self.end, delta, minlength=n + 1)[:n].astype(np.int64)
        start = np.cumsum(diff)
        own_start = start + np.where(side > 0, self._sub_b,
                                     np.where(side < 0, self._sub_f, self._sub_f + self._sub_b))
        fn = self.fragment_node
        out = np.empty(len(fn), dtype=np.int64)
        out[own_start[fn] + self._local] = np.arange(len(fn))
        skipped = side[fn[out]] == 0
        return out[~skipped] if skipped.any() else out

    def front_to_back(self, eye) -> np.ndarray:
        """Fragment indices near to far: ``back_to_front`` reversed."""
        return self.back_to_front(eye)[::-1].copy()

    def object_order(self, eye, unique: bool = False) -> np.ndarray:
        """Owners (``WorldCache`` instance indices) in visibility order, near to far.

        ``unique=False``: the owners of the runs of the front-to-back fragment order; a run
        ends where the owner changes or where two pieces of one split polygon follow each other,
        so an object split by a plane is listed once per piece, as the course's D, E*, E*, C,
        B, A.  ``unique=True``: each owner once, at its nearest place."""
        order = self.front_to_back(eye)
        owner = self.polygons.owner[order]
        if unique:
            _, first = np.unique(owner, return_index=True)
            return owner[np.sort(first)]
        if not len(order):
            return owner
        origin = self.polygons.origin[order]
        brk = np.r_[True, (owner[1:] != owner[:-1]) | (origin[1:] == origin[:-1])]
        return owner[brk]

    def eye_path(self, eye) -> list[tuple[int, int]]:
        """The course's walk of figure 2.13(d): from the root down the eye's side of every plane,
        ``[(node, side), ...]`` with side +1 (in front: go to ``front``), -1 (behind: ``back``)
        or 0 (on the plane: ``front``, as Draw_BSP_Tree draws it first), ending at the node
        that has no child on that side."""
        if self.node_count == 0:
            return []
        side = self._side(eye)
        out, node = [], 0
        while node >= 0:
            sd = int(side[node])
            out.append((node, sd))
            node = int(self.back[node] if sd < 0 else self.front[node])
        return out

    def nearest_object(self, eye):
        """The owner of the first fragment front to back (the course's walk down the near side
        of every plane), or None for an empty tree."""
        order = self.front_to_back(eye)
        return int(self.polygons.owner[order[0]]) if len(order) else None

    # ray -----------------------------------------------------------------------------------
    def triangulate(self):
        """Fans of the fragments: ``(triangles (T, 3) into polygons.positions, tri_polygon (T,))``,
        grouped by fragment in fragment order (cached, read-only)."""
        return self.polygons.triangulate()

    def triangle_order(self, polygon_order) -> np.ndarray:
        """Triangle rows (of ``triangulate()``) drawing the fragments in ``polygon_order``,
        e.g. ``tris[tree.triangle_order(tree.back_to_front(eye))]`` is a painter's index list."""
        return self.polygons.triangle_order(polygon_order)

    def draw_batches(self, eye):
        """The painter's pass from ``eye``: ``polygons.draw_batches(back_to_front(eye))``."""
        return self.polygons.draw_batches(self.back_to_front(eye))

    def ray(self, origin, direction):
        """The nearest fragment along the ray ``origin + t * direction`` (``t > 0``) by BSP
        traversal, near side first, stopping at the first hit: ``(t, fragment, owner)`` or None
        (``t`` in units of ``direction``: the world distance for a unit direction)."""
        o = np.asarray(origin, dtype=np.float64).reshape(-1)
        d = np.asarray(direction, dtype=np.float64).reshape(-1)
        if o.shape != (3,) or d.shape != (3,) or not (np.isfinite(o).all() and np.isfinite(d).all()):
            raise ValueError(f"BSP ray needs finite 3-vectors, got {o.tolist()}, {d.tolist()}")
        if not np.any(d):
            raise ValueError("BSP ray direction is zero")
        if self.node_count == 0:
            return None
        tris, tp = self.triangulate()
        first = self.polygons._fans[2]
        pos = self.polygons.positions
        plane, front, back, lo, hi, offs = self._ray_tables()
        ox, oy, oz = (float(x) for x in o)
        dx, dy, dz = (float(x) for x in d)
        slack = self.eps / max(float(np.linalg.norm(d)), 1e-300)
        box = self.eps
        stack = [(0, 0.0, float("inf"), -1.0)]
        while stack:
            node, t0, t1, th = stack.pop()
            if th >= 0:  # the node's polygons, on its plane, which the ray meets at th
                px, py, pz = ox + th * dx, oy + th * dy, oz + th * dz
                bl, bh = lo[node], hi[node]
                if not (bl[0] - box <= px <= bh[0] + box and bl[1] - box <= py <= bh[1] + box
                        and bl[2] - box <= pz <= bh[2] + box):
                    continue  # misses every polygon of the node
                a, b = first[offs[node]], first[offs[node + 1]]
                t = ray_triangles(o, d, pos[tris[a:b]])
                k = int(np.argmin(t))
                if np.isfinite(t[k]) and t0 - slack <= t[k] <= t1 + slack:
                    f = int(tp[a + k])
                    return float(t[k]), f, int(self.polygons.owner[f])
                continue
            a_, b_, c_, e_ = plane[node]
            dist = a_ * ox + b_ * oy + c_ * oz + e_
            denom = a_ * dx + b_ * dy + c_ * dz
            near_front = dist > 0 or (dist == 0 and denom > 0)
            near, far = (front[node], back[node]) if near_front else (back[node], front[node])
            th = -dist / denom if denom != 0 else float("inf")
            if th < 0:
                th = float("inf")  # the plane is behind the origin: the ray stays on the near side
            if th > t0 - slack:  # the far side, then the plane, then the near side (popped first)
                if far >= 0 and th < t1:
                    stack.append((far, max(th, t0), t1, -1.0))
                if th <= t1 + slack and offs[node + 1] > offs[node]:
                    stack.append((node, t0, t1, th))
            else:  # the ray starts this segment on the far side already
                if far >= 0:
                    stack.append((far, t0, t1, -1.0))
                continue
            if near >= 0:
                stack.append((near, t0, min(th, t1), -1.0))
        return None

    def _ray_tables(self):
        """Python lists for the ray walk: planes, children, each node's polygons' box, offsets."""
        if getattr(self, "_ray", None) is None:
            frag = self.polygons
            corner = np.repeat(self.fragment_node, np.diff(frag.offsets))
            p = frag.positions[frag.indices]
            n = self.node_count
            lo = np.full((n, 3), np.inf)
            hi = np.full((n, 3), -np.inf)
            np.minimum.at(lo, corner, p)
            np.maximum.at(hi, corner, p)
            self._ray = (self.plane.tolist(), self.front.tolist(), self.back.tolist(),
                         lo.tolist(), hi.tolist(), self.node_offsets.tolist())
        return self._ray

    # views ---------------------------------------------------------------------------------
    def partition_planes(self, lo, hi, max_depth: int | None = None, nodes=None):
        """Each node's plane clipped to the box ``lo..hi`` and to the node's cell (the half-spaces
        of its ancestors): a list of ``(corners (k, 3), depth, node)`` in node order, nodes
        whose clipped plane is empty left out; only nodes up to ``max_depth`` (root 0) and only
        ``nodes`` (ids, e.g. the one a tree widget hovers) if given.
        Computed for all nodes at once, one clip per ancestor level: the cost grows with the sum
        of the nodes' depths (a degenerate 150,000-node tree of depth 287 takes tens of seconds;
        to depth 10, milliseconds), so pass ``max_depth`` for deep trees and cache the result."""
        lo = np.asarray(lo, dtype=np.float64).reshape(3)
        hi = np.asarray(hi, dtype=np.float64).reshape(3)
        if not (np.isfinite(lo).all() and np.isfinite(hi).all()) or (hi < lo).any():
            raise ValueError(f"partition_planes box must be finite with lo <= hi, got {lo}, {hi}")
        n = self.node_count
        if n == 0:
            return []
        node = np.arange(n) if max_depth is None else np.flatnonzero(self.depth <= max_depth)
        if nodes is not None:
            want = np.unique(np.asarray(nodes, dtype=np.int64).reshape(-1))
            if len(want) and (want.min() < 0 or want.max() >= n):
                raise ValueError(f"partition_planes: node ids must be in 0..{n - 1}")
            node = np.intersect1d(node, want)
        if not len(node):
            return []
        centre, r = (lo + hi) / 2, max(float(np.linalg.norm(hi - lo)), 1e-9)
        nrm, d = self.plane[node, :3], self.plane[node, 3]
        c = centre - (nrm @ centre + d)[:, None] * nrm
        helper = np.where(np.abs(nrm[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
        u = np.cross(nrm, helper)
        u /= np.linalg.norm(u, axis=1)[:, None]
        v = np.cross(nrm, u)
        quad = np.stack([c + r * (su * u + sv * v) for su, sv in
                         ((-1, -1), (1, -1), (1, 1), (-1, 1))], axis=1)  # (n, 4, 3)
        pos = quad.reshape(-1, 3)
        off = np.arange(len(node) + 1, dtype=np.int64) * 4
        idx = np.arange(4 * len(node), dtype=np.int64)
        # constraints: the six box faces, then every ancestor's half-space; a polygon whose
        # walk reached the root is set aside, so the cost is the sum of the nodes' depths
        cur = node.copy()
        box = [np.r_[e, -lo[k]] for k, e in enumerate(np.eye(3))]
        box += [np.r_[-e, hi[k]] for k, e in enumerate(np.eye(3))]
        done_pos, done_len, done_node = [], [], []
        step = 0
        while len(node):
            if step < 6:
                pl = np.repeat(np.asarray(box[step])[None], len(node), 0)
            else:
                par = self.parent[cur]
                top = par < 0
                if top.any():  # finished: clipped by every ancestor
                    fin = np.flatnonzero(top)
                    o, x = csr_take(off, idx, fin)
                    done_pos.append(pos[x])
                    done_len.append(np.diff(o))
                    done_node.append(node[fin])
                    rest = np.flatnonzero(~top)
                    off, idx = csr_take(off, idx, rest)
                    node, cur, par = node[rest], cur[rest], par[rest]
                    if not len(node):
                        break
                sign = np.where(self.front[par] == cur, 1.0, -1.0)
                pl = self.plane[par] * sign[:, None]
                cur = par
            step += 1
            lens = np.diff(off)
            s = np.einsum("ij,ij->i", pos[idx], np.repeat(pl, lens, 0)[:, :3]) + np.repeat(
                pl[:, 3], lens)
            s[np.abs(s) <= self.eps] = 0.0
            npos, _, (fo, fi), _ = split_convex(pos, np.zeros((len(pos), 0)), off, idx, s)
            keep = np.flatnonzero(np.diff(fo) >= 3)
            off, idx = csr_take(fo, fi, keep)
            pos = np.concatenate([pos, npos])[idx]  # one row per corner: no garbage piles up
            idx = np.arange(len(idx), dtype=np.int64)
            node, cur = node[keep], cur[keep]
        if not done_node:
            return []
        nodes = np.concatenate(done_node)
        order = np.argsort(nodes, kind="stable")
        lens = np.concatenate(done_len)
        starts = np.zeros(len(lens) + 1, dtype=np.int64)
        np.cumsum(lens, out=starts[1:])
        allpos = np.concatenate(done_pos)
        corners = [allpos[starts[k]:starts[k + 1]] for k in order]
        nodes = nodes[order]
        return list(zip(corners, self.depth[nodes].tolist(), nodes.tolist(), strict=True))

    def children(self, i: int) -> tuple[int, int]:
        """``(front, back)`` node ids of node ``i``, -1 for none."""
        self._check(i)
        return int(self.front[i]), int(self.back[i])

    def node_info(self, i: int) -> dict:
        """What a tree widget shows for node ``i``: label, plane, depth, fragments, owners,
        children (front, back), parent and the polygon count of its subtree."""
        self._check(i)
        frags = np.arange(self.node_offsets[i], self.node_offsets[i + 1])
        owners = sorted({int(x) for x in self.polygons.owner[frags]})
        a, b, c, dd = (float(x) for x in self.plane[i])
        label = (f"node {i}: {a:+.3g}x {b:+.3g}y {c:+.3g}z {dd:+.3g} = 0, "
                 f"{len(frags)} polygon{'s' if len(frags) != 1 else ''}"
                 + (f", owners {owners}" if owners else ""))
        return dict(node=i, label=label, plane=self.plane[i].copy(), depth=int(self.depth[i]),
                    polygons=frags, owners=owners, front=int(self.front[i]),
                    back=int(self.back[i]), parent=int(self.parent[i]),
                    subtree_polygons=int(self._sub[i]))

    def _check(self, i):
        if not 0 <= int(i) < self.node_count:
            raise ValueError(f"BSP node {i!r} out of range for {self.node_count} nodes")

    def __repr__(self) -> str:
        s = self.stats
        return (f"BSPTree({s['strategy']}: {s['nodes']} nodes, depth {s['depth']}, "
                f"{s['polygons_in']} -> {s['polygons_out']} polygons, {s['splits']} splits)")
