"""A world-space polygon soup: the input of the BSP tree and of the painter's depth sort.

Layout (all flat numpy arrays, read-only):

- ``positions`` ``(V, 3)`` float64, world coordinates.
- ``attributes`` ``(V, k)`` float64, per-vertex values interpolated linearly wherever a polygon
  is split.  ``soup_from_scene`` always gives ``k = 12`` with ``layout`` = ``SCENE_LAYOUT`` =
  ``{"normal": (0, 3), "uv": (3, 5), "color": (5, 9), "object": (9, 12)}`` (column ranges):
  the world normal (unit at the mesh's vertices, through the cofactor normal matrix; the
  polygon's face normal where the mesh has none; not renormalised where a split interpolates
  it), the texture coordinate ((0, 0) where the mesh has none), the RGBA vertex colour (the
  node's ``color`` where the mesh has none) and the position in the mesh's own coordinates
  (for object-linear texgen; ``positions`` are ``world_matrix @ object``).
- ``offsets`` ``(P + 1,)`` int64 and ``indices`` ``(offsets[-1],)`` int64: polygon ``p``'s
  corners, in order, are ``positions[indices[offsets[p]:offsets[p + 1]]]`` (CSR).
- ``plane`` ``(P, 4)``: unit normal and ``d`` with ``n.x + d = 0`` on the polygon; the front
  side is ``n.x + d > 0``, the side from which the corners turn counter-clockwise (right-hand
  rule, Newell's normal), as OpenGL's default ``glFrontFace(GL_CCW)``.
- ``owner`` ``(P,)``: the ``WorldCache`` instance index of the geometry the polygon came from
  (-1 for hand-made soups); ``source`` ``(P,)``: the index in that mesh of the first triangle
  merged into the polygon; ``origin`` ``(P,)``: for a soup of BSP fragments, the input polygon
  each fragment is a piece of (``arange(P)`` otherwise).

``soup_from_scene`` merges coplanar, edge-sharing triangles of one mesh into convex polygons
(a cube gives six quads) only where every attribute stays affine over the merged polygon, so
that the fan triangulation of a polygon draws exactly what the mesh's triangles drew.  The
merge is done once per mesh in its own coordinates (planarity, convexity and affinity survive
an affine world matrix) and cached by the mesh's ``id``.  A mirrored instance (negative
determinant) has its corner order reversed so that the winding still gives the outside.
Polygons are listed by owner in the scene's preorder, each mesh's in its own order (the BSP's
"first polygon" strategy depends on that order); ``scene_key`` says when the soup is stale.

For drawing: ``triangulate()`` (fans), ``triangle_order(order)`` and ``draw_batches(order)``
(the painter's triangle list for any polygon order, in runs of one owner).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .. import math as fm
from .visibility import visibility

__all__ = ["PolygonSoup", "soup_from_scene", "scene_key_of", "depth_sort", "SCENE_LAYOUT", "csr_take",
           "newell_planes", "split_convex"]

SCENE_LAYOUT = {"normal": (0, 3), "uv": (3, 5), "color": (5, 9), "object": (9, 12)}


def _ro(a):
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


# CSR kernels ------------------------------------------------------------------------------
def csr_take(offsets, indices, order):
    """The polygons ``order`` of a CSR list, as a new ``(offsets, indices)``."""
    order = np.asarray(order, dtype=np.int64)
    lens = offsets[1:][order] - offsets[:-1][order]
    new_off = np.zeros(len(order) + 1, dtype=np.int64)
    np.cumsum(lens, out=new_off[1:])
    start = np.repeat(offsets[:-1][order] - new_off[:-1], lens)
    return new_off, indices[np.arange(new_off[-1], dtype=np.int64) + start]


def newell_planes(positions, offsets, indices):
    """``(P, 4)`` planes and ``(P,)`` areas of CSR polygons by Newell's method."""
    n = len(offsets) - 1
    if n == 0:
        return np.zeros((0, 4)), np.zeros(0)
    lens = np.diff(offsets)
    p = positions[indices]
    nxt = np.arange(len(indices)) + 1
    nxt[offsets[1:] - 1] = offsets[:-1]
    cr = np.cross(p, p[nxt])  # sum of p_i x p_{i+1} is twice the vector area
    poly = np.repeat(np.arange(n), lens)
    normal = np.stack([np.bincount(poly, cr[:, k], minlength=n) for k in range(3)], axis=1)
    length = np.linalg.norm(normal, axis=1)
    unit = normal / np.where(length > 0, length, 1.0)[:, None]
    centre = np.stack([np.bincount(poly, p[:, k], minlength=n) for k in range(3)], axis=1)
    centre /= lens[:, None]
    d = -np.einsum("ij,ij->i", unit, centre)
    return np.column_stack([unit, d]), 0.5 * length


def split_convex(positions, attributes, offsets, indices, s):
    """Split convex CSR polygons by the signed corner distances ``s`` (0 means on the plane).

    Returns ``(new_positions, new_attributes, (front_offsets, front_indices),
    (back_offsets, back_indices))``; new vertices (one per edge that crosses the plane, shared
    by both pieces) are numbered from ``len(positions)`` on.  A corner on the plane goes to
    both pieces; a piece of a polygon that does not reach that side has fewer than 3 corners.
    The attributes of a new vertex are interpolated with the same ``t`` as its position.
    """
    n = len(offsets) - 1
    lens = np.diff(offsets)
    m = len(indices)
    nxt = np.arange(m) + 1
    if n:
        nxt[offsets[1:] - 1] = offsets[:-1]
    si, sj = s, s[nxt]
    cross = ((si > 0) & (sj < 0)) | ((si < 0) & (sj > 0))
    c = np.flatnonzero(cross)
    a, b = indices[c], indices[nxt[c]]
    t = (si[c] / (si[c] - sj[c]))[:, None]
    new_pos = positions[a] + t * (positions[b] - positions[a])
    new_attr = attributes[a] + t * (attributes[b] - attributes[a])
    new_id = np.full(m, -1, dtype=np.int64)
    new_id[c] = len(positions) + np.arange(len(c))
    poly = np.repeat(np.arange(n), lens)

    def piece(keep):
        count = keep.astype(np.int64) + cross
        start = np.zeros(m + 1, dtype=np.int64)
        np.cumsum(count, out=start[1:])
        out = np.empty(start[-1], dtype=np.int64)
        out[start[:-1][keep]] = indices[keep]
        out[start[:-1][cross] + keep[cross]] = new_id[cross]
        off = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(poly, count, minlength=n).astype(np.int64), out=off[1:])
        return off, out

    return new_pos, new_attr, piece(si >= 0), piece(si <= 0)


# the soup ---------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class PolygonSoup:
    """Convex polygons in world space (see the module docstring for the array layout)."""

    positions: np.ndarray
    attributes: np.ndarray
    offsets: np.ndarray
    indices: np.ndarray
    plane: np.ndarray
    owner: np.ndarray
    source: np.ndarray
    origin: np.ndarray
    layout: dict = field(default_factory=dict)
    scene_key: tuple | None = None  # soup_from_scene: what it was built from (see there)

    @property
    def polygon_count(self) -> int:
        return len(self.offsets) - 1

    def __len__(self) -> int:
        return self.polygon_count

    def corners(self, p: int) -> np.ndarray:
        """``(k, 3)`` world corners of polygon ``p``."""
        return self.positions[self.indices[self.offsets[p]:self.offsets[p + 1]]]

    def areas(self) -> np.ndarray:
        return newell_planes(self.positions, self.offsets, self.indices)[1]

    def centroids(self) -> np.ndarray:
        """``(P, 3)`` vertex averages."""
        lens = np.diff(self.offsets)
        poly = np.repeat(np.arange(len(lens)), lens)
        p = self.positions[self.indices]
        return np.stack([np.bincount(poly, p[:, k], minlength=len(lens)) for k in range(3)],
                        axis=1) / np.maximum(lens, 1)[:, None]

    def triangulate(self):
        """Fans: ``(triangles (T, 3) indices into positions, tri_polygon (T,))``, grouped by
        polygon in polygon order (polygon ``p``'s fan is ``(c0, ci, ci+1)`` over its corners)."""
        return self._fans[0], self._fans[1]

    @cached_property
    def _fans(self):
        lens = np.diff(self.offsets)
        nt = np.maximum(lens - 2, 0)
        tri_polygon = np.repeat(np.arange(len(lens)), nt)
        first = np.zeros(len(lens) + 1, dtype=np.int64)
        np.cumsum(nt, out=first[1:])
        k = np.arange(first[-1]) - first[:-1][tri_polygon] + 1
        base = self.offsets[:-1][tri_polygon]
        tris = np.stack([self.indices[base], self.indices[base + k], self.indices[base + k + 1]],
                        axis=1).reshape(-1, 3)
        return _ro(tris), _ro(tri_polygon), _ro(first)

    def triangle_order(self, polygon_order) -> np.ndarray:
        """Rows of ``triangulate()[0]`` that draw the polygons in ``polygon_order``."""
        first = self._fans[2]
        order = np.asarray(polygon_order, dtype=np.int64)
        lens = first[1:][order] - first[:-1][order]
        total = np.zeros(len(order) + 1, dtype=np.int64)
        np.cumsum(lens, out=total[1:])
        return np.arange(total[-1]) + np.repeat(first[:-1][order] - total[:-1], lens)

    def draw_batches(self, polygon_order):
        """What a painter's pass draws, in order: ``(triangles (T, 3) vertex indices into
        positions, batch_owner (B,), batch_offsets (B + 1,))``; batch ``b`` is the triangle rows
        ``batch_offsets[b]:batch_offsets[b + 1]``, all of owner ``batch_owner[b]``, so one draw
        call with that owner's material and texture draws it."""
        rows = self.triangle_order(polygon_order)
        tris = self._fans[0][rows]
        own = self.owner[self._fans[1][rows]]
        if not len(own):
            return tris, own, np.zeros(1, dtype=np.int64)
        starts = np.flatnonzero(np.r_[True, own[1:] != own[:-1]])
        return tris, own[starts], np.r_[starts, len(own)].astype(np.int64)

    @classmethod
    def from_arrays(cls, positions, offsets, indices, attributes=None, owner=None, source=None,
                    origin=None, layout=None, plane=None, scene_key=None) -> PolygonSoup:
        """Validate and wrap CSR polygons; planes by Newell's method unless given.

        Raises ``ValueError`` for a non-finite vertex, a polygon of fewer than 3 corners, an
        index out of range or a polygon of zero area."""
        pos = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
        off = np.asarray(offsets, dtype=np.int64)
        idx = np.asarray(indices, dtype=np.int64)
        bad = ~np.isfinite(pos).all(axis=1)
        if bad.any():
            raise ValueError(f"polygon soup: vertex {int(np.flatnonzero(bad)[0])} is not finite "
                             f"({pos[bad][0].tolist()})")
        if off.ndim != 1 or len(off) < 1 or off[0] != 0 or off[-1] != len(idx):
            raise ValueError(f"polygon soup: offsets must run from 0 to {len(idx)}")
        lens = np.diff(off)
        if (lens < 3).any():
            p = int(np.flatnonzero(lens < 3)[0])
            raise ValueError(f"polygon soup: polygon {p} has {int(lens[p])} corners (needs 3)")
        if len(idx) and (idx.min() < 0 or idx.max() >= len(pos)):
            raise ValueError(f"polygon soup: corner index out of range for {len(pos)} vertices")
        n = len(off) - 1
        attr = (np.zeros((len(pos), 0)) if attributes is None
                else np.asarray(attributes, dtype=np.float64))
        if attr.ndim != 2 or len(attr) != len(pos):
            raise ValueError(f"polygon soup: attributes must be ({len(pos)}, k), got {attr.shape}")
        if not np.isfinite(attr).all():
            raise ValueError("polygon soup: attributes contain NaN or infinity")
        if plane is None:
            plane, area = newell_planes(pos, off, idx)
            scale = float(np.ptp(pos[idx], axis=0).max()) if len(idx) else 1.0
            flat = area <= 1e-12 * max(scale, 1e-300) ** 2
            if flat.any():
                p = int(np.flatnonzero(flat)[0])
                raise ValueError(f"polygon soup: polygon {p} has zero area")
        ar = np.arange(n, dtype=np.int64)
        return cls(_ro(pos), _ro(attr), _ro(off), _ro(idx), _ro(np.asarray(plane, np.float64)),
                   _ro(np.full(n, -1, np.int64) if owner is None else np.asarray(owner, np.int64)),
                   _ro(ar if source is None else np.asarray(source, np.int64)),
                   _ro(ar if origin is None else np.asarray(origin, np.int64)), dict(layout or {}),
                   scene_key)

    @classmethod
    def from_polygons(cls, polygons, owner=None, attributes=None) -> PolygonSoup:
        """From a list of ``(k, 3)`` corner arrays (and optional ``(k, a)`` attribute arrays)."""
        polys = [np.asarray(p, dtype=np.float64).reshape(-1, 3) for p in polygons]
        lens = np.array([len(p) for p in polys], dtype=np.int64)
        off = np.zeros(len(polys) + 1, dtype=np.int64)
        np.cumsum(lens, out=off[1:])
        pos = np.concatenate(polys) if polys else np.zeros((0, 3))
        attr = None
        if attributes is not None:
            attr = np.concatenate([np.asarray(a, np.float64).reshape(len(p), -1)
                                   for a, p in zip(attributes, polys, strict=True)])
        return cls.from_arrays(pos, off, np.arange(off[-1]), attr, owner)

    @classmethod
    def empty(cls, k: int = 0, layout=None) -> PolygonSoup:
        return cls.from_arrays(np.zeros((0, 3)), [0], [], np.zeros((0, k)), layout=layout)


# merging one mesh's triangles into convex polygons ------------------------------------------
_MESH_POLYS: dict[int, tuple] = {}


def _mesh_polygons(mesh, merge: bool):
    """Object-space polygons of a triangle mesh: ``(offsets, vertex indices, source triangle)``;
    degenerate triangles are dropped.  Cached by ``(mesh.id, merge)``."""
    key = (mesh.id, merge)
    if key in _MESH_POLYS:
        return _MESH_POLYS[key]
    pos = mesh.positions.astype(np.float64)
    tris = mesh.indices.astype(np.int64)
    e1 = pos[tris[:, 1]] - pos[tris[:, 0]]
    e2 = pos[tris[:, 2]] - pos[tris[:, 0]]
    nrm = np.cross(e1, e2)
    length = np.linalg.norm(nrm, axis=1)
    scale = float(np.ptp(pos, axis=0).max()) if len(pos) else 1.0
    good = np.flatnonzero(length > 1e-12 * max(scale, 1e-30) ** 2)
    loops = [[int(a), int(b), int(c)] for a, b, c in tris[good]] if merge else None
    srcs = good
    if merge and len(good) > 1:
        loops, srcs = _merge(mesh, pos, tris, good, nrm[good] / length[good, None], scale)
    if loops is None:
        lens = np.full(len(good), 3, dtype=np.int64)
        idx = tris[good].reshape(-1)
    else:
        lens = np.array([len(lp) for lp in loops], dtype=np.int64)
        idx = np.array([v for lp in loops for v in lp], dtype=np.int64)
    off = np.zeros(len(lens) + 1, dtype=np.int64)
    np.cumsum(lens, out=off[1:])
    out = (off, idx, np.asarray(srcs, dtype=np.int64))
    if len(_MESH_POLYS) > 256:
        _MESH_POLYS.clear()
    _MESH_POLYS[key] = out
    return out


def _merge(mesh, pos, tris, good, unit, scale):
    parts = [a for a in (mesh.normals, mesh.uvs, mesh.colors) if a is not None]
    attr = np.hstack([pos] + [np.asarray(a, np.float64) for a in parts])
    # weld vertices equal in position and attributes so that unshared meshes merge too
    _, weld = np.unique(np.round(attr / max(scale, 1e-30) * 1e6), axis=0, return_inverse=True)
    weld = weld.reshape(-1)
    first_of = np.full(weld.max() + 1, -1, dtype=np.int64)
    first_of[weld[::-1]] = np.arange(len(weld))[::-1]
    t = first_of[weld[tris[good]]]  # triangles on welded (representative) vertices
    d = -np.einsum("ij,ij->i", unit, pos[t[:, 0]])
    keys = np.column_stack([np.round(unit * 1e5), np.round(d / max(scale, 1e-30) * 1e5)])
    _, group = np.unique(keys, axis=0, return_inverse=True)
    group = group.reshape(-1)
    order = np.argsort(group, kind="stable")
    bounds = np.flatnonzero(np.diff(group[order])) + 1
    loops, srcs = [], []
    for members in np.split(order, bounds):
        if len(members) == 1:
            loops.append([int(v) for v in t[members[0]]])
            srcs.append(int(good[members[0]]))
            continue
        for lp, src in _merge_group(pos, attr[:, 3:], t[members], unit[members[0]], scale):
            loops.append(lp)
            srcs.append(int(good[members[src]]))
    return loops, srcs


def _merge_group(pos, attr, tris, n, scale):
    """Greedy merge of coplanar triangles across shared edges while the loop stays convex and
    every attribute stays affine over it.  Yields ``(loop, first triangle)``.

    Merging two convex polygons along an edge ``(a, b)`` can only break convexity at ``a`` and
    ``b``, so only those two turns are checked; a merge only widens angles, so an edge that
    failed once never needs another try: each polygon grows from a work list of its new edges.
    The attributes' affine map of a polygon is fitted once, on its first triangle, and only the
    new corners are checked against it."""
    tol = 1e-6 * scale
    nx, ny, nz = (float(x) for x in n)
    hx, hy, hz = (1.0, 0.0, 0.0) if abs(nx) < 0.9 else (0.0, 1.0, 0.0)
    u = np.array([ny * hz - nz * hy, nz * hx - nx * hz, nx * hy - ny * hx])
    u /= np.sqrt(u @ u)
    v = np.array([ny * u[2] - nz * u[1], nz * u[0] - nx * u[2], nx * u[1] - ny * u[0]])
    flat = tris.reshape(-1)
    xy = np.stack([pos[flat] @ u, pos[flat] @ v], axis=1).tolist()
    pts = dict(zip(flat.tolist(), map(tuple, xy), strict=True))
    has_attr = attr.shape[1] > 0
    ref = 1e-4 * (1.0 + (float(np.abs(attr[flat]).max()) if has_attr else 0.0))

    def turn_ok(i0, i1, i2):
        ax, ay = pts[i0]
        bx, by = pts[i1]
        cx, cy = pts[i2]
        e0x, e0y, e1x, e1y = bx - ax, by - ay, cx - bx, cy - by
        cr = e0x * e1y - e0y * e1x
        if cr < -tol * (abs(e0x) + abs(e0y) + abs(e1x) + abs(e1y)):
            return False
        return not (abs(cr) <= tol * tol and e0x * e1x + e0y * e1y <= 0)

    loops = {j: tr for j, tr in enumerate(tris.tolist())}
    edge = {}
    for j, lp in loops.items():
        edge[(lp[0], lp[1])] = edge[(lp[1], lp[2])] = edge[(lp[2], lp[0])] = j
    for j in range(len(loops)):
        if j not in loops:
            continue
        lp = loops[j]
        coef = None
        if has_attr:
            m = np.array([[*pts[i], 1.0] for i in lp])
            if abs(np.linalg.det(m)) <= 1e-300:
                continue
            coef = np.linalg.solve(m, attr[lp])
        work = [(lp[0], lp[1]), (lp[1], lp[2]), (lp[2], lp[0])]
        while work:
            a, b = work.pop()
            q = edge.get((b, a))
            if q is None or q == j or q not in loops or edge.get((a, b)) != j:
                continue
            lp = loops[j]
            size = len(lp)
            k = lp.index(a)
            if lp[(k + 1) % size] != b:
                continue
            ql = loops[q]
            lq = len(ql)
            r = ql.index(a)  # ql runs ..., b, a, rest...
            if not (turn_ok(lp[k - 1], a, ql[(r + 1) % lq])
                    and turn_ok(ql[(r - 2) % lq], b, lp[(k + 2) % size])):
                continue
            rest = ql[r + 1:] + ql[:r - 1] if r >= 1 else ql[1:-1]
            if not set(rest).isdisjoint(lp):
                continue
            if has_attr:
                qxy = np.array([[*pts[i], 1.0] for i in rest])
                if np.abs(qxy @ coef - attr[rest]).max() > ref:
                    continue
            loops[j] = lp[k + 1:] + lp[:k + 1] + rest
            del loops[q]
            chain = [a, *rest, b]
            for i in range(lq):
                edge[(ql[i], ql[(i + 1) % lq])] = j
            del edge[(a, b)], edge[(b, a)]
            work.extend(zip(chain[:-1], chain[1:], strict=True))
    for j, lp in loops.items():
        yield lp, j


# the scene's soup ---------------------------------------------------------------------------
def soup_from_scene(scene, root=None, visible_only: bool = True,
                    merge_coplanar: bool = True) -> PolygonSoup:
    """Every drawn triangle-mode geometry instance under ``root`` (None: the whole scene) as
    world-space convex polygons (``layout`` = ``SCENE_LAYOUT``).

    ``owner`` holds ``scene.cache`` instance indices, valid while the scene's topology stays;
    ``scene_key`` is ``(scene.serial, topology_version, cache.world_version, state_version)``
    at build time: when it differs from ``scene_key_of(scene)`` the soup (and a BSP tree of it)
    is stale."""
    cache = scene.cache
    cache.update()
    key = scene_key_of(scene)
    n = len(cache.nodes)
    chosen = np.zeros(n, dtype=bool)
    if root is None:
        chosen[:] = True
    else:
        for i in cache.instances(root):
            chosen[i:cache.end[i]] = True
    if visible_only:
        chosen &= visibility(cache)
    by_mesh: dict[int, tuple] = {}
    for i in np.flatnonzero(chosen):
        node = cache.nodes[i]
        if node.kind != "geometry":
            continue
        mesh = node.mesh
        if mesh.mode != "triangles" or mesh.triangle_count == 0:
            continue
        by_mesh.setdefault(mesh.id, (mesh, []))[1].append(int(i))
    chunks = []
    for mesh, inst in by_mesh.values():
        c = _instances_soup(cache, mesh, np.array(inst, dtype=np.int64), merge_coplanar)
        if c is not None:
            chunks.append(c)
    if not chunks:
        return PolygonSoup.from_arrays(np.zeros((0, 3)), [0], [], np.zeros((0, 12)),
                                       layout=SCENE_LAYOUT, scene_key=key)
    pos, attr, lens, plane, owner, source = (np.concatenate([c[k] for c in chunks])
                                             for k in range(6))
    off = np.zeros(len(lens) + 1, dtype=np.int64)
    np.cumsum(lens, out=off[1:])
    order = np.argsort(owner, kind="stable")  # the scene's preorder, each mesh's own order
    off, idx = csr_take(off, np.arange(off[-1]), order)
    return PolygonSoup.from_arrays(pos, off, idx, attr, owner[order], source[order],
                                   layout=SCENE_LAYOUT, plane=plane[order], scene_key=key)


def scene_key_of(scene) -> tuple:
    """What a soup of ``scene`` depends on: serial, topology, world matrices, drawn state."""
    scene.cache.update()
    return (scene.serial, scene.topology_version, scene.cache.world_version, scene.state_version)


def _instances_soup(cache, mesh, inst, merge):
    off, idx, src = _mesh_polygons(mesh, merge)
    if len(src) == 0:
        return None
    world = cache.world[inst]  # (k, 4, 4)
    det = np.linalg.det(world[:, :3, :3])
    keep = np.abs(det) > 1e-300
    inst, world, det = inst[keep], world[keep], det[keep]
    if not len(inst):
        return None
    lens = np.diff(off)
    # each instance's corners in order, reversed for mirrored instances
    rev = np.arange(len(idx))
    start = np.repeat(off[:-1], lens)
    rev = start + (np.repeat(off[1:], lens) - 1 - rev)
    p_obj = mesh.positions.astype(np.float64)
    corners = p_obj[idx]  # (C, 3)
    wp = np.matmul(corners[None], world[:, :3, :3].transpose(0, 2, 1)) + world[:, None, :3, 3]
    mirrored = det < 0
    wp[mirrored] = wp[mirrored][:, rev]
    ci = np.where(mirrored[:, None], rev[None, :], np.arange(len(idx))[None, :])  # (k, C)
    k, c = len(inst), len(idx)
    pos = wp.reshape(-1, 3)
    plen = np.tile(lens, k)
    off_all = np.zeros(k * len(lens) + 1, dtype=np.int64)
    np.cumsum(plen, out=off_all[1:])
    plane, area = newell_planes(pos, off_all, np.arange(k * c))
    ok = area > 1e-14 * max(float(np.ptp(pos, axis=0).max()), 1e-30) ** 2
    if mesh.normals is not None:
        nv = mesh.normals.astype(np.float64)[idx][ci]  # (k, C, 3)
        cof = fm.cofactor_normal_matrix(world)
        nw = np.matmul(nv, cof.transpose(0, 2, 1)).reshape(-1, 3)
        nw /= np.maximum(np.linalg.norm(nw, axis=1), 1e-300)[:, None]
    else:
        nw = np.repeat(plane[:, :3], plen, axis=0)
    if mesh.uvs is not None:
        uvs = mesh.uvs.astype(np.float64)[idx][ci].reshape(-1, 2)
    else:
        uvs = np.zeros((k * c, 2))
    if mesh.colors is not None:
        col = mesh.colors.astype(np.float64)[idx][ci].reshape(-1, 4)
    else:
        col = np.repeat(np.array([cache.nodes[i].color for i in inst], np.float64), c, axis=0)
    obj = p_obj[idx][ci].reshape(-1, 3)  # the mesh's own coordinates, for object-linear texgen
    attr = np.hstack([nw, uvs, col, obj])
    owner = np.repeat(inst, len(lens))
    source = np.tile(src, k)
    if not ok.all():  # a flattening instance: drop its zero-area polygons
        keepc = np.repeat(ok, plen)
        return (pos[keepc], attr[keepc], plen[ok], plane[ok], owner[ok], source[ok])
    return pos, attr, plen, plane, owner, source


def depth_sort(soup: PolygonSoup, view, key: str = "centroid") -> np.ndarray:
    """The simple painter's order (the course's figure 2.12, left): polygon indices far to near
    by eye-space depth of each polygon's vertex average (``key="centroid"``) or of its farthest
    corner (``key="farthest"``); ``view`` is the 4x4 world-to-eye matrix.  Stable for ties."""
    if key not in ("centroid", "farthest"):
        raise ValueError(f"depth_sort key must be 'centroid' or 'farthest', not {key!r}")
    view = np.asarray(view, dtype=np.float64)
    if view.shape != (4, 4) or not np.isfinite(view).all():
        raise ValueError(f"depth_sort view must be a finite 4x4 matrix, got shape {view.shape}")
    n = soup.polygon_count
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    depth = -(soup.positions[soup.indices] @ view[2, :3] + view[2, 3])  # distance ahead
    starts = soup.offsets[:-1]
    if key == "centroid":
        per = np.add.reduceat(depth, starts) / np.diff(soup.offsets)
    else:
        per = np.maximum.reduceat(depth, starts)
    return np.argsort(-per, kind="stable")
