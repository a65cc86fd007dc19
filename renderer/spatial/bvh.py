"""A bounding volume hierarchy over one mesh's triangles (the course's 2.4, inside big meshes).

Build: binned SAH (Wald 2007: bin the centroids along the axis of largest centroid extent,
sweep the bins, split where ``area(left) * n(left) + area(right) * n(right)`` is least), done
*level-synchronously*: every node of one level is split in the same handful of numpy calls, so
a 1.3 M triangle mesh takes a dozen rounds of vectorised work instead of a million Python
steps.  The bin statistics of a big node come from an evenly strided sample of at most
``sample`` of its triangles (the partition itself moves every triangle, stably, and every box
is exact).  A node whose centroids coincide, or whose SAH split would leave a side empty, is
halved by index.  As in hybrid builders (HLBVH), SAH stops at subtrees of at most ``bottom``
triangles: those are sorted once along a Morton curve (one global argsort) and halved by
index down to leaves of at most ``leaf_size`` triangles, which costs no per-triangle work per
level.  Build time for S2 (1.3 M triangles) is about 1 s of CPU; see ``bench.spatial``.

Layout: flat arrays, nodes numbered level by level, the two children of an inner node next to
each other (``right == left + 1``); node ``i`` owns ``triangles[start[i]:start[i] + count[i]]``.

Ray query: a frontier of nodes is advanced a level at a time (one slab test for the whole
frontier, one Moller-Trumbore call for all the leaves reached), pruned by the nearest hit so
far.  Boxes are tested slightly inflated, and ties go to the lowest triangle index, so the
answer is exactly brute force's ``argmin`` over ``ray_triangles``.

``mesh_bvh(mesh)`` caches one BVH per ``MeshData`` (weakly: it goes with the mesh) and builds
it again if the mesh's arrays were replaced.
"""

from __future__ import annotations

import time
import weakref

import numpy as np

__all__ = ["MeshBVH", "mesh_bvh", "moller_trumbore", "slab", "check_ray", "ranges"]


# ray helpers (shared with picking) ------------------------------------------------------------
def check_ray(origin, direction) -> tuple[np.ndarray, np.ndarray]:
    """``origin`` and ``direction`` as float64 (3,) arrays; ValueError if either is not three
    finite numbers or the direction is zero."""
    try:
        o = np.asarray(origin, dtype=np.float64).reshape(3)
        d = np.asarray(direction, dtype=np.float64).reshape(3)
    except (ValueError, TypeError):
        raise ValueError(f"ray: origin {origin!r} and direction {direction!r} must be 3 numbers") from None
    if not np.isfinite(o).all():
        raise ValueError(f"ray: origin {o.tolist()} is not finite")
    if not np.isfinite(d).all():
        raise ValueError(f"ray: direction {d.tolist()} is not finite")
    if not d.any():
        raise ValueError("ray: direction is zero")
    return o, d


def moller_trumbore(o, d, v0, v1, v2) -> np.ndarray:
    """Distances along ``o + t d`` to triangles (v0, v1, v2) (each (n, 3) float64); ``inf``
    where the ray misses, is parallel (|det| <= 1e-12) or ``t <= 1e-9``.  Every row is
    computed by the same scalar formula, so a triangle's ``t`` does not depend on which
    other triangles share the call."""
    e1x, e1y, e1z = (v1 - v0).T
    e2x, e2y, e2z = (v2 - v0).T
    px, py, pz = d[1] * e2z - d[2] * e2y, d[2] * e2x - d[0] * e2z, d[0] * e2y - d[1] * e2x
    det = e1x * px + e1y * py + e1z * pz
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    sx, sy, sz = (o - v0).T
    u = (sx * px + sy * py + sz * pz) * inv
    qx, qy, qz = sy * e1z - sz * e1y, sz * e1x - sx * e1z, sx * e1y - sy * e1x
    v = (qx * d[0] + qy * d[1] + qz * d[2]) * inv
    t = (e2x * qx + e2y * qy + e2z * qz) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-9)
    return np.where(hit, t, np.inf)


def slab(o, d, lo, hi) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit ``t`` of the ray through boxes ``lo``/``hi`` (k, 3); for an axis the ray
    is parallel to, the slab is everything (origin inside it) or nothing.  Empty boxes
    (lo > hi) come out as ``tmin > tmax``.  No NaN for any input."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        inv = 1.0 / d
        t0, t1 = (lo - o) * inv, (hi - o) * inv
    tn, tf = np.minimum(t0, t1), np.maximum(t0, t1)
    zero = d == 0
    if zero.any():
        inside = (lo[:, zero] <= o[zero]) & (o[zero] <= hi[:, zero])
        tn[:, zero] = np.where(inside, -np.inf, np.inf)
        tf[:, zero] = np.where(inside, np.inf, -np.inf)
    tmin, tmax = tn.max(axis=1), tf.min(axis=1)
    empty = (lo > hi).any(axis=1)
    if empty.any():
        tmin, tmax = np.where(empty, np.inf, tmin), np.where(empty, -np.inf, tmax)
    return tmin, tmax


def ranges(starts, counts) -> np.ndarray:
    """``concatenate([arange(s, s + c) for s, c in zip(starts, counts)])`` without a loop."""
    counts = np.asarray(counts, dtype=np.int64)
    total = int(counts.sum())
    beg = np.cumsum(counts) - counts
    return np.arange(total, dtype=np.int64) + np.repeat(np.asarray(starts, np.int64) - beg, counts)


def _ro(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


class MeshBVH:
    """A BVH over ``positions[indices]`` (``indices`` (n, 3)); see the module docstring.

    Attributes (all read-only arrays; ``m`` nodes, ``n`` triangles)
    ----------------------------------------------------------------
    lo, hi : (m, 3) float64
        Each node's box in the mesh's own coordinates (exact bounds of its triangles).
    left : (m,) int64
        First child (the second is ``left + 1``), -1 for a leaf.
    start, count : (m,) int64
        The node's range in ``triangles``.
    depth : (m,) int64
        0 at the root.
    triangles : (n,) int64
        The triangle permutation (indices into ``indices``).
    build_seconds : float
        How long the build took.

    Parameters
    ----------
    positions : (V, 3) array_like
    indices : (n, 3) array_like of int
    leaf_size : int
        Most triangles in a leaf.
    bins : int
        SAH bins per split (fewer for small nodes).
    sample : int
        Most triangles of one node whose centroids feed its SAH bins.
    bottom : int
        Subtrees of at most this many triangles are built in Morton order instead of by SAH.
    """

    def __init__(self, positions, indices, leaf_size: int = 4, bins: int = 16, sample: int = 64,
                 bottom: int = 256):
        if int(leaf_size) < 1 or int(bins) < 2 or int(sample) < 2 or int(bottom) < int(leaf_size):
            raise ValueError(f"MeshBVH: leaf_size {leaf_size!r} >= 1, bins {bins!r} >= 2, sample "
                             f"{sample!r} >= 2 and bottom {bottom!r} >= leaf_size are needed")
        p = np.asarray(positions, dtype=np.float64)
        idx = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
        if p.ndim != 2 or p.shape[1] != 3 or not np.isfinite(p).all():
            raise ValueError(f"MeshBVH: positions must be finite (N, 3), got shape {p.shape}")
        if idx.size and (idx.min() < 0 or idx.max() >= len(p)):
            raise ValueError("MeshBVH: an index is outside the positions")
        t0 = time.perf_counter()
        self.leaf_size = int(leaf_size)
        self._p, self._idx = p, idx
        self._build(int(bins), int(sample), int(bottom))
        self.build_seconds = time.perf_counter() - t0
        scale = float(np.abs(p).max()) if p.size else 0.0
        self._eps = 1e-9 * (1.0 + scale)  # boxes are tested this much larger
        self._spheres: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._qlo = self._qhi = None

    # build ----------------------------------------------------------------------------------
    def _build(self, bins: int, sample: int, bottom: int) -> None:
        p, idx = self._p, self._idx
        n = len(idx)
        if n == 0:
            z = np.zeros(0, np.int64)
            self.lo = self.hi = _ro(np.zeros((0, 3)))
            self.left = self.start = self.count = self.depth = self.triangles = _ro(z)
            return
        pt = np.ascontiguousarray(p.T)  # one row per axis: 1-D gathers are the fast ones
        corner = [np.ascontiguousarray(idx[:, j]) for j in range(3)]
        tlo, thi = np.empty((3, n)), np.empty((3, n))
        for ax in range(3):
            a, b, c = pt[ax][corner[0]], pt[ax][corner[1]], pt[ax][corner[2]]
            np.minimum(np.minimum(a, b), c, out=tlo[ax])
            np.maximum(np.maximum(a, b), c, out=thi[ax])
        cen = (tlo + thi) * 0.5
        cen_flat = cen.ravel()
        perm = np.arange(n, dtype=np.int64)
        starts, counts = np.zeros(1, np.int64), np.array([n], np.int64)
        sah = np.array([n > bottom])
        roots = [starts[~sah]]  # starts of the subtrees finished in Morton order
        lv_start, lv_count, lv_left = [], [], []
        next_id = 1
        while True:
            lv_start.append(starts)
            lv_count.append(counts)
            left = np.full(len(starts), -1, np.int64)
            lv_left.append(left)
            active = np.flatnonzero(counts > self.leaf_size)
            if not active.size:
                break
            nleft = counts[active] // 2  # the Morton-ordered bottom halves by index
            big = sah[active]
            if big.any():
                nleft[big] = self._sah_split(perm, starts[active[big]], counts[active[big]],
                                             tlo, thi, cen, cen_flat, bins, sample)
            st, ct = starts[active], counts[active]
            left[active] = next_id + 2 * np.arange(len(active))
            next_id += 2 * len(active)
            starts = np.stack([st, st + nleft], axis=1).ravel()
            counts = np.stack([nleft, ct - nleft], axis=1).ravel()
            was = np.repeat(big, 2)
            sah = was & (counts > bottom)
            roots.append(starts[was & ~sah])
        roots = np.sort(np.concatenate(roots))
        if roots.size:  # order each bottom subtree's triangles along the Morton curve
            span = np.diff(np.append(roots, n))
            rbits = max(1, int(len(roots)).bit_length())
            bits = max(1, min(16, (62 - rbits) // 3))
            code = _morton(cen, bits)
            key = (np.repeat(np.arange(len(roots), dtype=np.int64), span) << (3 * bits)) | code[perm]
            perm = perm[np.argsort(key, kind="stable")]
        self.start = _ro(np.concatenate(lv_start))
        self.count = _ro(np.concatenate(lv_count))
        self.left = _ro(np.concatenate(lv_left))
        self.depth = _ro(np.repeat(np.arange(len(lv_start)), [len(s) for s in lv_start]))
        self.triangles = _ro(perm)
        # exact boxes: leaves from their triangles, inner nodes from their children ------------
        mcount = len(self.start)
        lo, hi = np.empty((mcount, 3)), np.empty((mcount, 3))
        leaves = np.flatnonzero(self.left < 0)
        leaves = leaves[np.argsort(self.start[leaves])]  # they tile [0, n) in order
        first = self.start[leaves]
        for ax in range(3):
            lo[leaves, ax] = np.minimum.reduceat(tlo[ax][perm], first)
            hi[leaves, ax] = np.maximum.reduceat(thi[ax][perm], first)
        offsets = np.cumsum([0] + [len(x) for x in lv_start])
        for d in range(len(lv_start) - 2, -1, -1):
            nodes = np.arange(offsets[d], offsets[d + 1])
            nodes = nodes[self.left[nodes] >= 0]
            ch = self.left[nodes]
            lo[nodes] = np.minimum(lo[ch], lo[ch + 1])
            hi[nodes] = np.maximum(hi[ch], hi[ch + 1])
        self.lo, self.hi = _ro(lo), _ro(hi)

    def _sah_split(self, perm, st, ct, tlo, thi, cen, cen_flat, bins, sample) -> np.ndarray:
        """Split the nodes ``[st, st + ct)`` of ``perm`` by binned SAH, in place; returns the
        left counts."""
        n = len(perm)
        k = len(st)
        ar = np.arange(k)
        # bin statistics from an evenly strided sample of each node
        m = np.minimum(ct, sample)
        sbeg = np.cumsum(m) - m
        sseg = np.repeat(ar, m)
        off = np.arange(int(m.sum())) - sbeg[sseg]
        tri = perm[st[sseg] + (off * ct[sseg]) // m[sseg]]
        sc = cen[:, tri]
        cmin = np.minimum.reduceat(sc, sbeg, axis=1)
        ext = np.maximum.reduceat(sc, sbeg, axis=1) - cmin
        axis = np.argmax(ext, axis=0)
        ea, ca = ext[axis, ar], cmin[axis, ar]
        ok = ea > 0
        nb = int(min(bins, max(2, np.ceil(m.mean()))))
        scale = np.where(ok, nb / np.where(ok, ea, 1.0), 0.0)
        x = sc[axis[sseg], np.arange(len(tri))]
        bi = np.clip(((x - ca[sseg]) * scale[sseg]).astype(np.int64), 0, nb - 1)
        key = sseg * nb + bi
        cnt = np.bincount(key, minlength=k * nb).reshape(k, nb)
        box = np.full((6, k * nb), np.inf)  # lo x y z, -hi x y z
        for j in range(3):
            np.minimum.at(box[j], key, tlo[j, tri])
            np.minimum.at(box[3 + j], key, -thi[j, tri])
        box = box.reshape(6, k, nb)
        lft = np.minimum.accumulate(box, axis=2)[:, :, :-1]
        rgt = np.minimum.accumulate(box[:, :, ::-1], axis=2)[:, :, ::-1][:, :, 1:]
        nl = np.cumsum(cnt, axis=1)[:, :-1]
        nr = m[:, None] - nl
        with np.errstate(invalid="ignore", over="ignore"):
            cost = nl * _area(lft) + nr * _area(rgt)
        cost = np.where((nl > 0) & (nr > 0) & np.isfinite(cost), cost, np.inf)
        best = np.argmin(cost, axis=1)
        good = ok & np.isfinite(cost[ar, best])
        split = ca + (best + 1) * np.where(ok, ea, 0.0) / nb
        # partition every triangle of the nodes, stably: each node's lefts, then its rights,
        # both in their old order (two compressions written to sorted destinations)
        pos = ranges(st, ct)
        t = perm[pos]
        right = cen_flat[np.repeat(axis * n, ct) + t] >= np.repeat(split, ct)
        cr = np.cumsum(right)
        abeg = np.cumsum(ct) - ct
        nleft = ct - (cr[abeg + ct - 1] - cr[abeg] + right[abeg])
        bad = ~good | (nleft == 0) | (nleft == ct)
        if bad.any():  # coincident centroids, or a side left empty: halve by index
            half = ct // 2
            nleft = np.where(bad, half, nleft)
            sel = np.repeat(bad, ct)
            right[sel] = (pos - np.repeat(st, ct))[sel] >= np.repeat(half, ct)[sel]
        perm[ranges(st, nleft)] = t[~right]
        perm[ranges(st + nleft, ct - nleft)] = t[right]
        return nleft

    # queries --------------------------------------------------------------------------------
    @property
    def node_count(self) -> int:
        return len(self.start)

    @property
    def max_depth(self) -> int:
        """The deepest level (-1 for an empty mesh)."""
        return int(self.depth.max()) if self.node_count else -1

    @property
    def right(self) -> np.ndarray:
        """Second child of each node (-1 for a leaf)."""
        return np.where(self.left >= 0, self.left + 1, -1)

    def ray(self, origin, direction, t_max: float = np.inf) -> tuple[float, int] | None:
        """The nearest triangle hit by ``origin + t * direction``, ``0 < t <= t_max``.

        Coordinates are the mesh's own; ``t`` is in units of ``direction`` (which need not be
        unit length).  Returns ``(t, triangle index)`` (into the mesh's ``indices``) or None.
        Equals ``argmin(ray_triangles(...))`` over all triangles, ties to the lower index.
        Raises ValueError for a NaN, infinite or zero direction or origin.
        """
        o, d = check_ray(origin, direction)
        t_max = float(t_max)
        if np.isnan(t_max):
            raise ValueError("MeshBVH.ray: t_max is NaN")
        if not self.node_count:
            return None
        best_t, best_k = t_max, -1
        front = np.zeros(1, np.int64)
        p, idx, perm = self._p, self._idx, self.triangles
        if self._qlo is None:  # inflated boxes, one contiguous row per axis
            self._qlo = np.ascontiguousarray((self.lo - self._eps).T)
            self._qhi = np.ascontiguousarray((self.hi + self._eps).T)
        axes = []
        for a in range(3):
            if abs(d[a]) < 1e-300:  # parallel to this slab: in it or not, for every t
                axes.append((a, None, None, None))
            else:
                inv = 1.0 / d[a]
                near, far = (self._qlo[a], self._qhi[a]) if inv > 0 else (self._qhi[a], self._qlo[a])
                axes.append((a, near, far, inv))
        while front.size:
            tmin = np.zeros(len(front))  # (the ray starts at t = 0)
            tmax = np.full(len(front), best_t * (1 + 1e-9) + 1e-12)
            for a, near, far, inv in axes:
                if inv is None:
                    tmax[(self._qlo[a][front] > o[a]) | (self._qhi[a][front] < o[a])] = -1.0
                else:
                    np.maximum(tmin, (near[front] - o[a]) * inv, out=tmin)
                    np.minimum(tmax, (far[front] - o[a]) * inv, out=tmax)
            front = front[tmax >= tmin]
            lf = self.left[front]
            leaves = front[lf < 0]
            if leaves.size:
                tri = perm[ranges(self.start[leaves], self.count[leaves])]
                f = idx[tri]
                t = moller_trumbore(o, d, p[f[:, 0]], p[f[:, 1]], p[f[:, 2]])
                hit = (t <= best_t) & (t < np.inf)
                if hit.any():
                    tt, kk = t[hit], tri[hit]
                    tm = tt.min()
                    k = int(kk[tt == tm].min())
                    if tm < best_t or best_k < 0 or k < best_k:
                        best_t, best_k = float(tm), k
            inner = lf[lf >= 0]
            front = np.concatenate([inner, inner + 1])
        return None if best_k < 0 else (best_t, best_k)

    def boxes_at_depth(self, depth: int) -> tuple[np.ndarray, np.ndarray]:
        """``(lo, hi)``, each (k, 3): the boxes of the nodes at ``depth`` (mesh coordinates)."""
        sel = self.depth == int(depth)
        return self.lo[sel], self.hi[sel]

    def nodes_at_depth(self, depth: int) -> np.ndarray:
        """Indices of the nodes at ``depth``."""
        return np.flatnonzero(self.depth == int(depth))

    def spheres_at_depth(self, depth: int) -> tuple[np.ndarray, np.ndarray]:
        """``(center (k, 3), radius (k,))`` of the nodes at ``depth``: centred on the node's
        box, just large enough for the vertices of its triangles (computed once per depth)."""
        depth = int(depth)
        if depth not in self._spheres:
            nodes = self.nodes_at_depth(depth)
            c = (self.lo[nodes] + self.hi[nodes]) * 0.5
            r = np.zeros(len(nodes))
            if nodes.size:
                seg = np.repeat(np.arange(len(nodes)), self.count[nodes])
                f = self._idx[self.triangles[ranges(self.start[nodes], self.count[nodes])]]
                dist = np.zeros(len(f))
                for j in range(3):
                    dist = np.maximum(dist, np.linalg.norm(self._p[f[:, j]] - c[seg], axis=1))
                np.maximum.at(r, seg, dist)
            self._spheres[depth] = (_ro(c), _ro(r))
        return self._spheres[depth]

    def __repr__(self) -> str:
        return (f"MeshBVH({len(self.triangles)} triangles, {self.node_count} nodes, "
                f"depth {self.max_depth})")


def _spread(bits: int) -> np.ndarray:
    """``table[v]``: the bits of ``v`` (< 2**bits) moved to every third place."""
    v = np.arange(1 << bits, dtype=np.int64)
    out = np.zeros_like(v)
    for b in range(bits):
        out |= ((v >> b) & 1) << (3 * b)
    return out


def _morton(c: np.ndarray, bits: int) -> np.ndarray:
    """Morton codes (``3 * bits`` bits) of points ``c`` (3, n), quantised in their bounding box."""
    lo, hi = c.min(axis=1, keepdims=True), c.max(axis=1, keepdims=True)
    top = (1 << bits) - 1
    q = np.minimum(((c - lo) * (top / np.where(hi > lo, hi - lo, 1.0))).astype(np.int64), top)
    t = _spread(bits)
    return (t[q[0]] << 2) | (t[q[1]] << 1) | t[q[2]]


def _area(box: np.ndarray) -> np.ndarray:
    """Half the surface area of boxes stored as (lo x y z, -hi x y z, ...)."""
    dx, dy, dz = -box[3] - box[0], -box[4] - box[1], -box[5] - box[2]
    return dx * dy + dy * dz + dz * dx


_cache: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def mesh_bvh(mesh) -> MeshBVH:
    """The BVH of a triangle ``MeshData``, built on first use and kept while the mesh lives
    (built again if its ``positions`` or ``indices`` arrays were replaced)."""
    if getattr(mesh, "mode", None) != "triangles":
        raise ValueError(f"mesh_bvh: {getattr(mesh, 'name', mesh)!r} is not a triangle mesh "
                         f"(mode {getattr(mesh, 'mode', None)!r})")
    entry = _cache.get(mesh)
    if entry is None or entry[0] is not mesh.positions or entry[1] is not mesh.indices:
        entry = (mesh.positions, mesh.indices, MeshBVH(mesh.positions, mesh.indices))
        _cache[mesh] = entry
    return entry[2]
