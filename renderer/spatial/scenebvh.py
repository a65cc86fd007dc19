"""The scene's bounding volume hierarchy: the scene graph's own shape (the course's 2.4).

One volume pair per *instance* of the ``WorldCache`` (a path through the DAG), enclosing its
whole subtree in world coordinates: an axis-aligned box ``lo``/``hi`` and a sphere
``center``/``radius``.  A geometry instance's box is its mesh box carried into the world (the
corners' AABB), its sphere the mesh's bounding sphere moved by the world matrix and grown by
its largest singular value; a parent's box is the union of its children's, its sphere is
centred on its box and just encloses its children's spheres.  So every child volume lies
inside its parent's (boxes and spheres), which is what culling and picking rely on.  Empty
subtrees have ``lo = inf``, ``hi = -inf``, ``center = 0`` and ``radius = -inf``.

``refit()`` follows the course: the instances whose world matrix (or mesh) changed since the
last refit get tight volumes again, bottom-up; then each such instance whose parent is not
itself being recomputed is checked against its parent's volume.  Still inside: the hierarchy
is valid and the refit stops there (``stopped``); outside (``escaped``): the parent's volume
grows just enough to take the child's back in (box union; the sphere keeps its centre and
grows its radius), and the parent is checked against *its* parent, and so on up.  So a
refit costs the moved instances plus the ancestors they escaped from, never a sweep over
siblings.  Volumes may be looser than tight after refits (children that moved inwards, a
sphere off its box's centre); ``rebuild()`` recomputes everything tightly.  A change of
topology rebuilds.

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
    stopped: int  # recomputed instances found still inside their parent: the refit stopped
    escaped: int  # recomputed instances outside their parent: the parent was recomputed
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


def _all3(b: np.ndarray) -> np.ndarray:
    """``b.all(axis=1)`` for (k, 3) (numpy's short-axis reductions are slow)."""
    return b[:, 0] & b[:, 1] & b[:, 2]


def _dist(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = a - b
    return np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])


def _apply(m3: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``m3[k] @ v[k]`` for each k (explicit products: no BLAS threads)."""
    return m3[:, :, 0] * v[:, 0:1] + m3[:, :, 1] * v[:, 1:2] + m3[:, :, 2] * v[:, 2:3]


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
        self.stats = RefitStats(True, 0, 0, 0, 0, 0.0)
        self.version = 0  # bumped whenever any volume changed
        self._derived_version = -1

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
        self._isgeo = np.zeros(n, bool)
        self._isgeo[geo] = True
        self._tris = np.zeros(n, np.int64)
        self._tris[geo] = [m.triangle_count for m in meshes]
        self._tri_mesh = np.zeros(n, bool)
        self._tri_mesh[geo] = [m.mode == "triangles" for m in meshes]
        self._mlo = np.zeros((n, 3))
        self._mhi = np.zeros((n, 3))
        self._mc = np.zeros((n, 3))
        self._mr = np.zeros(n)
        if len(geo):
            self._mlo[geo] = [m.aabb[0] for m in meshes]
            self._mhi[geo] = [m.aabb[1] for m in meshes]
            sph = [_mesh_sphere(m) for m in meshes]
            self._mc[geo] = [s[0] for s in sph]
            self._mr[geo] = [s[1] for s in sph]
        self._me = (self._mhi - self._mlo) * 0.5
        return changed & self._isgeo

    # fitting --------------------------------------------------------------------------------
    def rebuild(self) -> RefitStats:
        """Recompute every volume tightly."""
        t0 = time.perf_counter()
        cache = self.cache
        cache.update()
        self._refresh_geometry()
        n = len(cache.nodes)
        self._lo, self._hi = np.empty((n, 3)), np.empty((n, 3))
        self._c, self._r = np.empty((n, 3)), np.empty(n)
        mark = np.zeros(n, bool)
        for d in range(len(cache.levels) - 1, -1, -1):
            self._recompute(cache.levels[d], d, mark)
        self._key = (cache.rebuilds, self.scene.topology_version)
        self._stamps = cache.stamps
        self.version += 1
        self.stats = RefitStats(True, n, n, 0, 0, time.perf_counter() - t0)
        return self.stats

    def refit(self) -> RefitStats:
        """Bring the volumes up to date, touching only what moved and the ancestors it
        escaped from (see the module docstring); returns (and keeps in ``stats``) what it did."""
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
        roots = np.flatnonzero(own)
        diff = np.zeros(n + 1, np.int64)
        np.add.at(diff, roots, 1)
        np.add.at(diff, cache.end[roots], -1)
        redo = np.cumsum(diff[:n]) > 0  # the moved subtrees
        moved = int(redo.sum())
        recomputed = stopped = escaped = 0
        mark = np.zeros(n, bool)
        check = np.zeros(n, bool)  # volume changed: is it still inside its parent's?
        parent = cache.parent
        lo, hi, c, r = self._lo, self._hi, self._c, self._r
        for d in range(len(cache.levels) - 1, 0, -1):
            idx = cache.levels[d]
            sel = idx[redo[idx]]
            if sel.size:
                self._recompute(sel, d, mark)
                recomputed += len(sel)
                check[sel] = True
            chk = idx[check[idx]]
            if not chk.size:
                continue
            par = parent[chk]
            free = ~redo[par]  # (a moved parent is recomputed from its children anyway)
            s, p = chk[free], par[free]
            inside = self._inside(s, p)
            stopped += int(inside.sum())
            out_s, out_p = s[~inside], p[~inside]
            escaped += len(out_s)
            if out_s.size:  # the parent grows to take the child back in, then is checked itself
                np.minimum.at(lo, out_p, lo[out_s])
                np.maximum.at(hi, out_p, hi[out_s])
                with np.errstate(invalid="ignore"):
                    reach = _dist(c[out_s], c[out_p]) + r[out_s]
                np.maximum.at(r, out_p, reach)
                check[out_p] = True
        if redo[0]:
            self._recompute(cache.levels[0], 0, mark)
            recomputed += 1
        self.version += 1
        self.stats = RefitStats(False, moved, recomputed, stopped, escaped, time.perf_counter() - t0)
        return self.stats

    def _inside(self, child: np.ndarray, par: np.ndarray) -> np.ndarray:
        """Does each child's box and sphere lie inside its parent's?"""
        box = _all3(self._lo[child] >= self._lo[par]) & _all3(self._hi[child] <= self._hi[par])
        with np.errstate(invalid="ignore"):
            reach = _dist(self._c[child], self._c[par]) + self._r[child]
            rp = self._r[par]
            sph = (self._r[child] == -np.inf) | (reach <= rp + 1e-12 * (1 + np.abs(rp)))
        return box & sph

    def _recompute(self, sel: np.ndarray, d: int, mark: np.ndarray) -> None:
        """Tight volumes for instances ``sel`` (all at depth ``d``) from their own mesh and
        their children's current volumes."""
        cache = self.cache
        lo, hi, c, r = self._lo, self._hi, self._c, self._r
        g = sel[self._isgeo[sel]]
        o = sel[~self._isgeo[sel]]
        lo[o], hi[o], c[o], r[o] = np.inf, -np.inf, 0.0, -np.inf
        if g.size:
            w = cache.world[g]
            a = w[:, :3, :3]
            wc = _apply(a, self._mc[g]) + w[:, :3, 3]  # the box centre is the sphere centre
            we = _apply(np.abs(a), self._me[g])
            lo[g], hi[g], c[g] = wc - we, wc + we, wc
            r[g] = self._mr[g] * _sigma(a)
        if d + 1 < len(cache.levels):
            below = cache.levels[d + 1]
            mark[sel] = True
            ch = below[mark[cache.parent[below]]]
            mark[sel] = False
            if ch.size:  # (sorted, so each parent's children are one run)
                pc = cache.parent[ch]
                run = np.flatnonzero(np.r_[True, pc[1:] != pc[:-1]])
                p = pc[run]
                lo[p] = np.minimum(lo[p], np.minimum.reduceat(lo[ch], run, axis=0))
                hi[p] = np.maximum(hi[p], np.maximum.reduceat(hi[ch], run, axis=0))
                full = o[lo[o, 0] < np.inf]
                c[full] = (lo[full] + hi[full]) * 0.5
                with np.errstate(invalid="ignore"):
                    reach = _dist(c[ch], c[pc]) + r[ch]
                reach = np.where(np.isnan(reach), -np.inf, reach)
                r[p] = np.maximum(r[p], np.maximum.reduceat(reach, run))

    def derived(self) -> dict:
        """Arrays culling needs, made once per ``version``: ``box`` (7, n): per instance
        centre, half extent and a size for rounding tolerances (zeros for empty boxes);
        ``sphere`` (5, n): centre, radius, size; the ``*_empty`` flags; all of these again
        per level (``*_levels``); and per level the
        parents and ``same`` (the instance's box and sphere equal its parent's, so the
        parent's verdict holds for it without a test)."""
        if self._derived_version != self.version:
            lo, hi = self._lo, self._hi
            empty = ~_all3(lo <= hi)
            lo0, hi0 = np.where(empty[:, None], 0.0, lo), np.where(empty[:, None], 0.0, hi)
            bc, be = (lo0 + hi0) * 0.5, (hi0 - lo0) * 0.5
            par = np.maximum(self.cache.parent, 0)
            same = (_all3(lo == lo[par]) & _all3(hi == hi[par]) & _all3(self._c == self._c[par])
                    & (self._r == self._r[par]))
            same[self.cache.parent < 0] = False
            cz = np.where(self._r[:, None] >= 0, self._c, 0.0)
            rz = np.maximum(self._r, 0.0)
            levels = self.cache.levels
            self._derived = {
                # per instance [centre, half extent, tolerance size] for one gather + one matmul
                "box": np.ascontiguousarray(np.vstack([bc.T, be.T, np.abs(bc).sum(axis=1) + be.sum(axis=1)])),
                "sphere": np.ascontiguousarray(np.vstack([cz.T, rz, np.abs(cz).sum(axis=1) + rz])),
                "box_empty": empty, "sphere_empty": ~(self._r >= 0),
                "parent": [self.cache.parent[idx] for idx in levels],
                "same": [same[idx] for idx in levels]}
            for kind in ("box", "sphere"):  # the same, level by level (no gather per frame)
                self._derived[kind + "_levels"] = [np.ascontiguousarray(self._derived[kind][:, idx])
                                                   for idx in levels]
                self._derived[kind + "_empty_levels"] = [self._derived[kind + "_empty"][idx]
                                                         for idx in levels]
            self._derived_version = self.version
        return self._derived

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
        if depth < len(cache.levels):
            idx = cache.levels[depth]
            idx = idx[keep[idx] & (self._r[idx] > -np.inf)]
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
