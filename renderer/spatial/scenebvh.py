"""The scene's bounding volume hierarchy: the scene graph's own shape (the course's 2.4).

One volume pair per *instance* of the ``WorldCache`` (a path through the DAG), enclosing its
whole subtree in world coordinates: an axis-aligned box ``lo``/``hi`` and a sphere
``center``/``radius``.  A geometry instance's box is its mesh box carried into the world
(``|M3| @ half extent`` around ``M @ centre``, Arvo's exact AABB of the carried box), its
sphere the mesh's bounding sphere moved by the world matrix and grown by its largest singular
value; a parent's box is the union of its children's, its sphere is centred on its box and
just encloses its children's spheres.  So every child volume lies inside its parent's (boxes
and spheres), which is what culling and picking rely on.  Empty subtrees have ``lo = inf``,
``hi = -inf``, ``center = 0`` and ``radius = -inf``.

``refit()`` follows the course: the instances whose world matrix (or mesh) changed since the
last refit get tight boxes again, bottom-up; then each such instance whose parent is not
itself being recomputed is checked against its parent's box.  Still inside: the hierarchy is
valid and the refit stops there (``stopped``); outside (``escaped``): the parent's box grows
just enough to take the child's back in, and the parent is checked against *its* parent, and
so on up.  So a refit costs the moved instances plus the ancestors they escaped from, never a
sweep over siblings.  The spheres follow the same climb (an escaping sphere grows the
parent's radius about its centre), deferred until someone reads them (``center``,
``radius``, sphere culling or volumes), over everything that moved since: box culling, every
frame, pays for boxes only.  Volumes may be looser than tight after refits (children that
moved inwards, a sphere off its box's centre); ``rebuild()`` recomputes everything tightly.
A change of topology rebuilds.

``volumes(depth, kind)`` lists the volumes at one depth of the *combined* hierarchy: scene
levels first (depth = the instance's depth in the graph), then, below each triangle-mesh
instance at depth ``g``, the nodes of its mesh BVH at mesh depth ``depth - g``.
"""

from __future__ import annotations

import time
import weakref
from dataclasses import dataclass

import numpy as np

from .bvh import mesh_bvh, slab
from .visibility import visibility

__all__ = ["SceneBVH", "RefitStats", "Volumes", "scene_bvh"]

@dataclass(frozen=True)
class RefitStats:
    """What the last ``refit()`` (or ``rebuild()``) did."""

    full: bool  # everything was recomputed tightly (first use, topology change, rebuild())
    moved: int  # instances whose world matrix or mesh changed
    recomputed: int  # instances whose volumes were recomputed
    stopped: int  # changed boxes found still inside their parent's: the refit stopped there
    escaped: int  # changed boxes outside their parent's: the parent's grew (and was checked)
    seconds: float


@dataclass(frozen=True)
class Volumes:
    """Volumes at one depth of the combined hierarchy, for an overlay.

    ``kind == "box"``: oriented boxes; box ``j`` is the local box ``lo[j]..hi[j]`` carried by
    ``matrix[j]`` (world = ``matrix @ local``).  Scene-level entries are world AABBs (identity
    matrix); mesh-BVH entries are the node's box in mesh coordinates with the instance's world
    matrix.  ``kind == "sphere"``: world spheres ``center``/``radius`` (a mesh node's sphere is
    grown by the largest singular value of the world matrix, so it stays a sphere).
    ``instance[j]`` is the owning instance, ``node[j]`` the mesh BVH node (-1 at scene level).
    """

    kind: str
    instance: np.ndarray
    node: np.ndarray
    matrix: np.ndarray | None = None
    lo: np.ndarray | None = None
    hi: np.ndarray | None = None
    center: np.ndarray | None = None
    radius: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.instance)


_spheres: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _mesh_sphere(mesh) -> tuple[np.ndarray, float]:
    s = _spheres.get(mesh)
    if s is None or s[2] is not mesh.positions:
        c, r = mesh.bounding_sphere()
        s = _spheres[mesh] = (np.asarray(c, np.float64), float(r), mesh.positions)
    return s[0], s[1]


def _sigma(m3: np.ndarray) -> np.ndarray:
    """An upper bound of the largest singular value of each (k, 3, 3): the square root of
    Gershgorin's bound on ``A^T A``, exact for ``R @ diag(s)`` (every translate-rotate-scale)."""
    a = np.abs(np.einsum("kji,kjl->kil", m3, m3)).reshape(-1, 9)
    rows = np.maximum(np.maximum(a[:, 0] + a[:, 1] + a[:, 2], a[:, 3] + a[:, 4] + a[:, 5]),
                      a[:, 6] + a[:, 7] + a[:, 8])
    return np.sqrt(rows) * (1 + 1e-12)


def _dist(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = a - b
    return np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])


def _apply(m3: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``m3[k] @ v[k]`` for each k (explicit products: no BLAS threads)."""
    return m3[:, :, 0] * v[:, 0:1] + m3[:, :, 1] * v[:, 1:2] + m3[:, :, 2] * v[:, 2:3]


_ALL_TRUE = np.ones(8, bool).view(np.uint64)[0]
_SIGN = np.array([1.0, 1.0, 1.0, -1.0, -1.0, -1.0])
_ROW = np.dtype((np.void, 48))  # one [lo, hi] row as one item: row scatters run as 1-D ones
_BLOCK = 2048
_ZERO = np.zeros(1, np.int64)


def matmul_blocked(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` for a tall ``a`` (m, n) and a small ``b`` (n,) or (n, p), in blocks of at most
    2,048 rows: OpenBLAS runs products that small on the calling thread, and its threads
    (on a machine whose cores are busy) cost far more than they save here."""
    if len(a) <= _BLOCK:
        return a @ b
    out = np.empty((len(a),) + b.shape[1:])
    for s in range(0, len(a), _BLOCK):
        np.matmul(a[s:s + _BLOCK], b, out=out[s:s + _BLOCK])
    return out


def _union(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    """The sorted union of two sorted index arrays below ``n`` (a mask: no sort)."""
    m = np.zeros(n, bool)
    m[a] = True
    m[b] = True
    return np.flatnonzero(m)


def _ro(a):
    v = a.view()
    v.flags.writeable = False
    return v


class SceneBVH:
    """Box and sphere per instance of ``scene.cache``; see the module docstring.

    Use ``scene_bvh(scene)`` for the one shared per scene.  Call ``refit()`` before reading
    (``cull`` and ``pick`` do).
    """

    def __init__(self, scene):
        self._scene = weakref.ref(scene)
        self._key = None  # (cache.rebuilds, topology_version): the flattening we fitted
        self._state = None
        self._stamps = None
        self._vis_key = self._vis = None
        self._sdirty = None  # instances whose spheres are stale (None: none)
        self.stats = RefitStats(True, 0, 0, 0, 0, 0.0)
        self.version = 0  # bumped whenever any volume changed
        self._lvver: list = []  # per depth: the version its volumes last changed at

    @property
    def scene(self):
        s = self._scene()
        if s is None:
            raise ValueError("SceneBVH: its scene is gone")
        return s

    @property
    def cache(self):
        return self.scene.cache

    # read-only views ------------------------------------------------------------------------
    def _fitted(self, name):
        if self._key is None:
            self.rebuild()
        if name in ("_c", "_r"):
            self._fit_spheres()
        return _ro(getattr(self, name))

    # (as of the last refit; the first read fits)
    lo = property(lambda self: self._fitted("_lo"), doc="(n, 3) box minimum per instance")
    hi = property(lambda self: self._fitted("_hi"), doc="(n, 3) box maximum per instance")
    center = property(lambda self: self._fitted("_c"), doc="(n, 3) sphere centre per instance")
    radius = property(lambda self: self._fitted("_r"), doc="(n,) sphere radius (-inf: empty)")
    geometry = property(lambda self: self._fitted("_isgeo"), doc="(n,) bool: a Geometry instance")
    triangles = property(lambda self: self._fitted("_tris"), doc="(n,) triangles of each instance")

    # geometry facts -------------------------------------------------------------------------
    def _refresh_geometry(self) -> np.ndarray:
        """Per-instance mesh facts; returns the instances whose mesh changed."""
        cache = self.cache
        n = len(cache.nodes)
        geo = np.array([i for i, nd in enumerate(cache.nodes) if nd.kind == "geometry"], np.int64)
        meshes = [cache.nodes[i].mesh for i in geo]
        ids = np.zeros(n, np.int64)
        ids[geo] = [m.id for m in meshes]
        old = getattr(self, "_mesh_ids", None)
        changed = (ids != old) if old is not None and len(old) == n else np.ones(n, bool)
        self._state = self.scene.state_version
        if old is not None and len(old) == n and not changed.any():
            return changed  # (a state edit that left every mesh as it was)
        self._mesh_ids, self._geo, self._meshes = ids, geo, meshes
        self._one_mesh = len({m.id for m in meshes}) == 1
        self._isgeo = np.zeros(n, bool)
        self._isgeo[geo] = True
        self._tris = np.zeros(n, np.int64)
        self._tris[geo] = [m.triangle_count for m in meshes]
        self._tri_mesh = np.zeros(n, bool)
        self._tri_mesh[geo] = [m.mode == "triangles" for m in meshes]
        mlo, mhi = np.zeros((n, 3)), np.zeros((n, 3))
        self._mc, self._mr = np.zeros((n, 3)), np.zeros(n)
        if len(geo):
            mlo[geo] = [m.aabb[0] for m in meshes]
            mhi[geo] = [m.aabb[1] for m in meshes]
            sph = [_mesh_sphere(m) for m in meshes]
            self._mc[geo] = [s[0] for s in sph]
            self._mr[geo] = [s[1] for s in sph]
        # the mesh box as [centre, 1] and [half extent, 0]: one product with the 4x4 world matrix
        self._mc1 = np.hstack([(mlo + mhi) * 0.5, np.ones((n, 1))])
        self._me0 = np.hstack([(mhi - mlo) * 0.5, np.zeros((n, 1))])
        return changed & self._isgeo

    # fitting --------------------------------------------------------------------------------
    def rebuild(self) -> RefitStats:
        """Recompute every box tightly (and every sphere, when next asked for)."""
        t0 = time.perf_counter()
        cache = self.cache
        cache.update()
        self._refresh_geometry()
        n = len(cache.nodes)
        self._box = np.empty((n, 6))  # [lo | hi] per instance (one gather for culling)
        self._lo, self._hi = self._box[:, :3], self._box[:, 3:]
        self._lo[:], self._hi[:] = np.inf, -np.inf
        self._c, self._r = np.zeros((n, 3)), np.full(n, -np.inf)
        everything = np.ones(n, bool)
        self._lvver = [0] * len(cache.levels)
        self._climb(everything, "box")  # (every parent is recomputed too: no containment checks)
        self._sdirty = everything
        self._key = (cache.rebuilds, self.scene.topology_version)
        self._stamps = cache.stamps
        self.stats = RefitStats(True, n, n, 0, 0, time.perf_counter() - t0)
        return self.stats

    def refit(self) -> RefitStats:
        """Bring the boxes up to date, touching only what moved and the ancestors it
        escaped from (see the module docstring); returns (and keeps in ``stats``) what it did.
        The spheres follow the same way when they are next read."""
        t0 = time.perf_counter()
        cache = self.cache
        cache.update()
        if self._key != (cache.rebuilds, self.scene.topology_version):
            return self.rebuild()
        own = None
        if cache.stamps is not self._stamps:
            own = cache.stamps != self._stamps
        if self._state != self.scene.state_version:
            ch = self._refresh_geometry()
            own = ch if own is None else own | ch
        self._stamps = cache.stamps
        if own is None or not own.any():
            self.stats = RefitStats(False, 0, 0, 0, 0, time.perf_counter() - t0)
            return self.stats
        n = len(cache.nodes)
        roots = np.flatnonzero(own)  # -> the moved subtrees [root, end[root])
        diff = np.bincount(roots, minlength=n + 1) - np.bincount(cache.end.take(roots), minlength=n + 1)
        redo = np.cumsum(diff[:n]) > 0
        self._sdirty = redo if self._sdirty is None else self._sdirty | redo
        recomputed, stopped, escaped = self._climb(redo, "box")
        self.stats = RefitStats(False, int(np.count_nonzero(redo)), recomputed, stopped, escaped,
                                time.perf_counter() - t0)
        return self.stats

    def _fit_spheres(self) -> None:
        """Bring the spheres up to date (the refit's climb over what moved since they last were)."""
        if self._sdirty is not None:
            dirty, self._sdirty = self._sdirty, None
            self._climb(dirty, "sphere")

    def _climb(self, redo: np.ndarray, kind: str) -> tuple[int, int, int]:
        """The refit of one kind of volume: ``redo`` (closed under subtrees) is recomputed
        bottom-up; every changed volume whose parent is not in ``redo`` is checked against the
        parent's, and an escape grows the parent, which is checked in turn.  Returns
        (recomputed, stopped, escaped).  Bumps ``version``, and ``_lvver[d]`` to it for each
        depth ``d`` where a volume changed."""
        self.version += 1
        cache = self.cache
        parent, levels = cache.parent, cache.levels
        recomputed = stopped = escaped = 0
        below = grown = None  # recomputed at the level below; parents grown by escapes from it
        for d in range(len(levels) - 1, -1, -1):
            idx = levels[d]
            sel = idx.compress(redo.take(idx))
            if sel.size:
                ch = below[redo.take(parent.take(below))] if below is not None and below.size else below
                self._recompute(kind, sel, ch)
                recomputed += len(sel)
                self._lvver[d] = self.version
            below = sel
            chk = sel if grown is None else grown if not sel.size else _union(sel, grown, len(redo))
            grown = None
            if d == 0 or not chk.size:
                continue
            par = parent.take(chk)
            free = ~redo.take(par)  # (a recomputed parent is made from its children anyway)
            if not free.all():
                chk, par = chk[free], par[free]
                if not chk.size:
                    continue
            inside = self._inside(kind, chk, par)
            held = int(np.count_nonzero(inside))
            stopped += held
            if held < len(chk):  # the parent grows to take the child back in, then is checked
                out_s, out_p = chk[~inside], par[~inside]
                escaped += len(out_s)
                grown = self._grow(kind, out_s, out_p)
                self._lvver[d - 1] = self.version
        return recomputed, stopped, escaped

    def _inside(self, kind: str, child: np.ndarray, par: np.ndarray) -> np.ndarray:
        """Does each child's volume lie inside its parent's?"""
        if kind == "box":  # [lo, -hi] of the child >= the parent's, all six
            cb = self._box.take(child, 0)
            cb *= _SIGN
            pb = self._box[par[0]] * _SIGN if par[0] == par[-1] and (par == par[0]).all() \
                else self._box.take(par, 0) * _SIGN  # (one parent: compare with its row)
            b = np.ones((len(child), 8), bool)  # six comparisons and two Trues per row ...
            np.greater_equal(cb, pb, out=b[:, :6])
            return b.view(np.uint64)[:, 0] == _ALL_TRUE  # ... all true: one 8-byte compare
        c, r = self._c, self._r
        rc, rp = r.take(child), r.take(par)
        with np.errstate(invalid="ignore"):
            reach = _dist(c.take(child, 0), c.take(par, 0)) + rc
            return (rc == -np.inf) | (reach <= rp + 1e-12 * (1 + np.abs(rp)))

    def _grow(self, kind: str, child: np.ndarray, par: np.ndarray) -> np.ndarray:
        """Grow each parent just enough to hold the child (box union; the sphere keeps its
        centre and grows its radius); returns the parents grown (sorted, once each).

        ``child`` is sorted and of one depth, so (preorder) ``par`` is sorted too: each
        parent's children are one run, reduced with ``reduceat`` (no ``ufunc.at``)."""
        if par[0] == par[-1]:  # (one parent: sorted, so all are it)
            run, many, up = _ZERO, len(par) > 1, par[:1]
        else:
            starts = np.empty(len(par), bool)
            starts[0] = True
            np.not_equal(par[1:], par[:-1], out=starts[1:])
            run = np.flatnonzero(starts)
            many = len(run) < len(par)  # some parent has more than one escaping child
            up = par.take(run) if many else par
        if kind == "box":
            cb = self._box.take(child, 0)
            if many:
                cb = np.concatenate([np.minimum.reduceat(cb[:, :3], run, axis=0),
                                     np.maximum.reduceat(cb[:, 3:], run, axis=0)], axis=1)
            pb = self._box.take(up, 0)
            np.minimum(pb[:, :3], cb[:, :3], out=pb[:, :3])
            np.maximum(pb[:, 3:], cb[:, 3:], out=pb[:, 3:])
            self._box.view(_ROW).reshape(-1)[up] = pb.view(_ROW).reshape(-1)
            return up
        with np.errstate(invalid="ignore"):
            reach = _dist(self._c[child], self._c[par]) + self._r[child]
        if many:
            reach = np.maximum.reduceat(reach, run)
        self._r[up] = np.maximum(self._r[up], reach)
        return up

    def _world_boxes(self, g: np.ndarray) -> np.ndarray:
        """``(k, 6)`` world AABBs ``[lo, hi]`` of geometry instances ``g``: ``|M3| @ half
        extent`` around ``M @ centre`` (Arvo), as two matrix-vector products when they all
        share one mesh."""
        w = self.cache.world.take(g, axis=0)
        mid = None if self._one_mesh else self._mesh_ids.take(g)
        if mid is None or (mid[0] == mid[-1] and (mid == mid[0]).all()):
            rows = w.reshape(-1, 4)  # (4k, 4): every row of every world matrix
            mc1 = self._mc1[g[0]]
            if mc1[0] == mc1[1] == mc1[2] == 0.0:  # a mesh centred on its origin: M's column 3
                wc = w[:, :, 3].copy()
            else:
                wc = matmul_blocked(rows, mc1).reshape(-1, 4)  # (fourth entries: 1, 0)
            we = matmul_blocked(np.abs(rows, out=rows), self._me0[g[0]]).reshape(-1, 4)
        else:
            wc = np.einsum("kij,kj->ki", w, self._mc1.take(g, 0))
            we = np.einsum("kij,kj->ki", np.abs(w), self._me0.take(g, 0))
        lo = wc - we
        wc += we
        return np.concatenate([lo[:, :3], wc[:, :3]], axis=1)

    def _recompute(self, kind: str, sel: np.ndarray, ch) -> None:
        """Tight volumes of kind ``kind`` for instances ``sel`` (one depth, sorted) from their
        own mesh and the current volumes of ``ch``: their children (the next depth, sorted)."""
        cache = self.cache
        k = len(sel)
        isg = self._isgeo.take(sel)
        anyg = bool(isg.any())
        gi = None if not anyg or isg.all() else np.flatnonzero(isg)
        g = None if not anyg else sel if gi is None else sel.take(gi)
        lone, pos, run, pc = True, slice(None), None, None
        if ch is not None and ch.size:
            pc = cache.parent.take(ch)
            if not (len(ch) == k and np.array_equal(pc, sel)):  # (not one child each, in order)
                lone = False  # (sorted, so each parent's children are one run)
                run = np.flatnonzero(np.r_[True, pc[1:] != pc[:-1]])
                pos = np.searchsorted(sel, pc.take(run))
        if kind == "box":
            if anyg and gi is None:
                box = self._world_boxes(g)
            else:
                box = np.empty((k, 6))
                box[:, :3], box[:, 3:] = np.inf, -np.inf
                if anyg:
                    box[gi] = self._world_boxes(g)
            if pc is not None:
                cb = self._box.take(ch, 0)
                if run is not None:
                    cb = np.concatenate([np.minimum.reduceat(cb[:, :3], run, axis=0),
                                         np.maximum.reduceat(cb[:, 3:], run, axis=0)], axis=1)
                if lone and not anyg:
                    box = cb
                else:
                    t = box[pos]
                    np.minimum(t[:, :3], cb[:, :3], out=t[:, :3])
                    np.maximum(t[:, 3:], cb[:, 3:], out=t[:, 3:])
                    box[pos] = t
            self._box.view(_ROW).reshape(-1)[sel] = box.view(_ROW).reshape(-1)  # (rows at once)
            return
        box = self._box.take(sel, 0)  # (current)
        c = np.zeros((k, 3))  # centred on the box, if any
        full = np.flatnonzero(box[:, 0] <= box[:, 3])
        if full.size:
            c[full] = (box[full, :3] + box[full, 3:]) * 0.5
        r = np.full(k, -np.inf)
        if anyg:
            w = cache.world.take(g, axis=0)
            m3 = w[:, :3, :3]
            cg = _apply(m3, self._mc.take(g, 0)) + w[:, :3, 3]
            rg = self._mr.take(g) * _sigma(m3)
            if gi is None:
                c, r = cg, rg
            else:
                c[gi], r[gi] = cg, rg
        if pc is not None:
            with np.errstate(invalid="ignore"):
                reach = _dist(self._c.take(ch, 0), c[np.searchsorted(sel, pc)]) + self._r.take(ch)
            reach = np.where(np.isnan(reach), -np.inf, reach)
            if run is not None:
                reach = np.maximum.reduceat(reach, run)
            r[pos] = np.maximum(r[pos], reach)
        self._c[sel], self._r[sel] = c, r

    # queries --------------------------------------------------------------------------------
    def visible(self) -> np.ndarray:
        """``visibility(cache)``, cached until the scene's state or topology changes."""
        cache = self.cache
        key = (cache.rebuilds, self.scene.topology_version, self.scene.state_version)
        if key != self._vis_key:
            self._vis = visibility(cache)
            self._vis.flags.writeable = False
            self._vis_key = key
        return self._vis

    def pickable(self, visible_only: bool = True) -> np.ndarray:
        """(n,) bool: a triangle-mesh geometry instance (and drawn, if ``visible_only``)."""
        ok = self._isgeo & self._tri_mesh
        return ok & self.visible() if visible_only else ok

    def ray_candidates(self, origin, direction) -> tuple[np.ndarray, np.ndarray]:
        """Geometry instances whose box, and every ancestor's box, the ray enters; with the
        entry distance (>= 0).  A group whose box is missed skips its whole subtree."""
        cache = self.cache
        n = len(cache.nodes)
        hit = np.zeros(n, bool)
        entry = np.full(n, np.inf)
        o, d = np.asarray(origin, np.float64), np.asarray(direction, np.float64)
        for lvl, idx in enumerate(cache.levels):
            cand = idx if lvl == 0 else idx[hit[cache.parent[idx]]]
            if not cand.size:
                break
            lo, hi = self._lo[cand], self._hi[cand]
            with np.errstate(invalid="ignore"):
                pad = 1e-9 * (1 + np.abs(np.where(np.isfinite(lo), lo, 0.0)))
            tmin, tmax = slab(o, d, lo - pad, hi + pad)
            ok = tmax >= np.maximum(tmin, 0.0)
            hit[cand[ok]] = True
            entry[cand[ok]] = np.maximum(tmin[ok], 0.0)
        g = self._geo[hit[self._geo]]
        return g, entry[g]

    def volumes(self, depth: int, kind: str = "box", mask=None) -> Volumes:
        """The volumes at ``depth`` of the combined hierarchy (see ``Volumes``); ``mask`` (n,)
        bool keeps only those instances (and their mesh nodes).  Empty volumes are left out."""
        if kind not in ("box", "sphere"):
            raise ValueError(f"volumes: kind must be 'box' or 'sphere', not {kind!r}")
        depth = int(depth)
        if depth < 0:
            raise ValueError(f"volumes: depth must be >= 0, not {depth}")
        cache = self.cache
        n = len(cache.nodes)
        keep = np.ones(n, bool) if mask is None else np.asarray(mask, bool).reshape(n)
        inst, node, mats, los, his, cs, rs = [], [], [], [], [], [], []
        if kind == "sphere":
            self._fit_spheres()
        if depth < len(cache.levels):
            idx = cache.levels[depth]
            full = self._lo[idx, 0] <= self._hi[idx, 0] if kind == "box" else self._r[idx] > -np.inf
            idx = idx[keep[idx] & full]
            inst.append(idx)
            node.append(np.full(len(idx), -1, np.int64))
            mats.append(np.broadcast_to(np.eye(4), (len(idx), 4, 4)))
            los.append(self._lo[idx])
            his.append(self._hi[idx])
            cs.append(self._c[idx])
            rs.append(self._r[idx])
        g = self._geo[keep[self._geo] & self._tri_mesh[self._geo] & (cache.depth[self._geo] < depth)]
        groups: dict = {}
        for i in g:
            groups.setdefault((cache.nodes[i].mesh, int(cache.depth[i])), []).append(i)
        for (mesh, gd), members in groups.items():
            bvh = mesh_bvh(mesh)
            nodes = bvh.nodes_at_depth(depth - gd)
            if not nodes.size:
                continue
            members = np.array(members, np.int64)
            ii, nn = np.repeat(members, len(nodes)), np.tile(nodes, len(members))
            w = cache.world[ii]
            inst.append(ii)
            node.append(nn)
            mats.append(w)
            los.append(bvh.lo[nn])
            his.append(bvh.hi[nn])
            sc, sr = bvh.spheres_at_depth(depth - gd)
            pos = np.searchsorted(nodes, nn)
            cs.append(_apply(w[:, :3, :3], sc[pos]) + w[:, :3, 3])
            rs.append(sr[pos] * _sigma(w[:, :3, :3]))
        def cat(xs, shape):
            return np.concatenate(xs) if xs else np.zeros(shape)

        inst_a, node_a = cat(inst, (0,)).astype(np.int64), cat(node, (0,)).astype(np.int64)
        if kind == "box":
            return Volumes("box", inst_a, node_a, matrix=cat(mats, (0, 4, 4)), lo=cat(los, (0, 3)),
                           hi=cat(his, (0, 3)))
        return Volumes("sphere", inst_a, node_a, center=cat(cs, (0, 3)), radius=cat(rs, (0,)))

    def max_depth(self) -> int:
        """The deepest level of the combined hierarchy (builds the meshes' BVHs)."""
        cache = self.cache
        deepest = len(cache.levels) - 1
        for i in self._geo[self._tri_mesh[self._geo]]:
            deepest = max(deepest, int(cache.depth[i]) + mesh_bvh(cache.nodes[i].mesh).max_depth)
        return deepest


_bvhs: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def scene_bvh(scene) -> SceneBVH:
    """The scene's one ``SceneBVH`` (kept while the scene lives)."""
    b = _bvhs.get(scene)
    if b is None:
        b = _bvhs[scene] = SceneBVH(scene)
    return b
