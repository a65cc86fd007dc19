"""Spines of the course's ``first`` strategy built in one step (for ``bsp_build``).

With ``first``, a closed convex object in a node's list makes a spine: each node's partition is
the first polygon behind all the partitions above it, the object's other faces go on down the
back side, and the other objects' polygons leave it where a partition has them in front (or
split them).  ``spine`` replays that walk on one list with a table of the list's first polygons
against their planes and sends the other polygons down the spine at once (see its docstring),
so a spine of hundreds of nodes costs a few vectorised steps, not hundreds of levels.
"""

from __future__ import annotations

import numpy as np

from .bsp_chain import _corner_tables, _padded, side_tables
from .polygons import csr_take, split_convex

__all__ = ["SPINE_MIN", "SPINE_WALK", "spine", "spine_nodes"]

SPINE_MIN = 4  # a spine shorter than this is left to the builder's levels
SPINE_WALK = 1024  # list positions a spine is looked for in (rows of the table in blocks)


def _first_hits(pos, off, idx, planes, start, eps):
    """For each polygon, the first plane from ``start`` on that does not have it behind
    (-1 for none) and its class there; planes in growing chunks, the resolved polygons
    leaving the search."""
    n = len(off) - 1
    first = np.full(n, -1, dtype=np.int64)
    cls = np.full(n, 4, dtype=np.int64)
    todo = np.arange(n)
    a, step = int(start.min()) if n else 0, 32
    corners = _padded(pos, off, idx) if n else None
    while len(todo) and a < len(planes):
        b = min(a + step, len(planes))
        f, bk = _corner_tables(corners[todo], planes[a:b], eps)
        cl = np.where(f & bk, 3, np.where(f, 1, np.where(bk, 0, 2)))  # (b - a, todo)
        cl[(np.arange(a, b)[:, None] < start[todo][None, :])] = 0
        hit = cl != 0
        any_ = hit.any(axis=0)
        h = hit.argmax(axis=0)
        got = np.flatnonzero(any_)
        first[todo[got]] = a + h[got]
        cls[todo[got]] = cl[h[got], got]
        todo = todo[~any_]
        a, step = b, 2 * step
    return first, cls


def _classes(pos, off, idx, planes, eps):
    """``(r, k)`` classes of polygon ``j`` against plane ``i``: 0 behind, 1 in front,
    2 coincident, 3 spanning (the builder's rule)."""
    f, b = side_tables(pos, off, idx, planes, eps)
    return np.where(f & b, 3, np.where(f, 1, np.where(b, 0, 2)))


def spine(pos, attr, off, idx, planes, eps, walk=SPINE_WALK, probe=False):
    """The course's ``first`` strategy down one node's back side while it lasts, in one step.

    The node's list (``k`` polygons in list order, planes ``planes``) takes its first polygon as
    the partition; the next node's partition is the first polygon behind it, and so on: a
    *spine* of nodes, each the back child of the one before, while no polygon of the list
    before the next partition spans a spine plane (its back piece would come first there).
    Every other polygon travels down the spine until a plane has it in front (it goes to that
    node's front list), on the plane (it stays there) or across (it is split: the front piece
    goes to the front list, the back piece travels on); whatever passes the last plane is that
    node's back list.

    A list longer than 64 is probed first (``probe``: the walk over its first 64 polygons
    only, True if that finds a spine).  Returns None when the spine would be shorter than
    ``SPINE_MIN``; else ``(spine, npos,
    nattr, items)``: the spine's partition positions in the list; the new split vertices
    (numbered from ``len(pos)``); and the items ``(off, idx, key, kind, at)`` in CSR, the
    list's polygons and then the pieces, ``key`` the list position each comes from, ``kind``
    0 coincident at spine node ``at``, 1 front list of node ``at``, 2 the last node's back list,
    -1 split (a piece of it is an item)."""
    k = len(planes)
    if walk > 64 and k > 64 and not spine(pos, attr, off, idx, planes, eps, 64, probe=True):
        return None  # no spine in the first 64 polygons: not worth the table of 1024
    m = min(k, walk)
    so, si = csr_take(off, idx, np.arange(m))
    walk_corners = _padded(pos, so, si)
    block, block_at = None, -1
    alive = np.ones(m, dtype=bool)
    kind = np.full(k, 2, dtype=np.int64)
    at = np.zeros(k, dtype=np.int64)
    chosen, stop = [], m
    left = np.zeros(m, dtype=np.int64)  # the class where a polygon left the spine
    for j in range(m):
        if j >= stop:
            break
        if not alive[j]:
            continue
        if block is None or j >= block_at + len(block):  # the next rows of the table, lazily
            block_at = j
            f, bk = _corner_tables(walk_corners, planes[j:min(j + 64, m)], eps)
            block = np.where(f & bk, 3, np.where(f, 1, np.where(bk, 0, 2)))
            moves = block != 0
        r = j - block_at
        g = np.flatnonzero(moves[r, j + 1:stop] & alive[j + 1:stop])
        at[j] = len(chosen)
        chosen.append(j)
        if len(g):
            cg = block[r, j + 1 + g]
            s3 = np.flatnonzero(cg == 3)
            if len(s3):  # a split before the next partition: the spine ends there
                stop = j + 1 + int(g[s3[0]])
                g, cg = g[:s3[0]], cg[:s3[0]]
            alive[j + 1 + g] = False
            at[j + 1 + g] = len(chosen) - 1
            left[j + 1 + g] = cg
    kind[:stop] = np.where(left[:stop] == 1, 1, 0)
    if len(chosen) < SPINE_MIN:
        return None
    if probe:  # only whether the walk finds a spine
        return True
    chosen = np.array(chosen)
    spl = planes[chosen]
    kind[stop:] = 2
    # travellers: the list from ``stop`` on, then their back pieces, down the spine
    key = np.arange(k)
    lens_l, idx_l = [np.diff(off)], [idx[off[0]:off[-1]]]
    t_item = np.arange(stop, k)
    t_off, t_idx = csr_take(off, idx, t_item)
    t_from = np.zeros(len(t_item), dtype=np.int64)  # the first spine node still to meet
    allpos, allattr = pos, attr
    while len(t_item):
        first, c = _first_hits(allpos, t_off, t_idx, spl, t_from, eps)
        first = np.maximum(first, 0)
        kind[t_item] = np.select([c == 0, c == 1, c == 2, c == 3], [0, 1, 0, -1], 2)
        at[t_item] = first
        sp = np.flatnonzero(c == 3)
        if not len(sp):
            break
        so, si = csr_take(t_off, t_idx, sp)
        pl = np.repeat(spl[first[sp]], np.diff(so), axis=0)
        s = np.einsum("ij,ij->i", allpos[si], pl[:, :3]) + pl[:, 3]
        s[np.abs(s) <= eps] = 0.0
        q, qa, (fo, fi), (bo, bi) = split_convex(allpos, allattr, so, si, s)
        allpos, allattr = np.concatenate([allpos, q]), np.concatenate([allattr, qa])
        nsp, n_items = len(sp), len(kind)
        lens_l += [np.diff(fo), np.diff(bo)]
        idx_l += [fi, bi]
        key = np.r_[key, key[t_item[sp]], key[t_item[sp]]]
        kind = np.r_[kind, np.ones(nsp, np.int64), np.full(nsp, 2, np.int64)]
        at = np.r_[at, first[sp], np.zeros(nsp, np.int64)]
        t_item = n_items + nsp + np.arange(nsp)  # the back pieces travel on
        t_from = first[sp] + 1
        t_off, t_idx = bo, bi
    lens = np.concatenate(lens_l)
    i_off = np.zeros(len(lens) + 1, dtype=np.int64)
    np.cumsum(lens, out=i_off[1:])
    return chosen, allpos[len(pos):], allattr[len(pos):], (i_off, np.concatenate(idx_l), key,
                                                           kind, at)


def spine_nodes(chosen, items, node, depth, n_nodes, origin, planes):
    """The builder's records for one ``spine`` result of the list of ``node`` (at ``depth``;
    new nodes numbered from ``n_nodes``; ``origin`` / ``planes`` per list position): a dict of
    ``planes`` (nodes, their planes), per node made ``parent``, ``depth``, ``is_front`` (the
    spine's back children, then the front lists' nodes, then the last back list's), the
    ``coincident`` fragments (offsets' lengths, indices, origin, node) and the ``moved``
    polygons (offsets, indices, node, origin; grouped by node in list order)."""
    i_off, i_idx, key, kind, at = items
    m = len(chosen)
    has_front = np.bincount(at[kind == 1], minlength=m) > 0
    nfr = int(has_front.sum())
    rest = int((kind == 2).any())
    spine_id = np.r_[node, n_nodes + np.arange(m - 1)]
    front_id = np.where(has_front, n_nodes + m - 1 + np.cumsum(has_front) - 1, -1)
    rest_id = n_nodes + m - 1 + nfr
    ci = np.flatnonzero(kind == 0)
    o, x = csr_take(i_off, i_idx, ci)
    moved = np.flatnonzero(kind > 0)
    dest = np.where(kind[moved] == 1, front_id[at[moved]], rest_id)
    order = np.lexsort((key[moved], dest))
    moved, dest = moved[order], dest[order]
    mo, mi = csr_take(i_off, i_idx, moved)
    return dict(
        planes=(spine_id, planes[chosen]),
        parent=np.r_[spine_id[:-1], spine_id[has_front], spine_id[-1:][:rest]],
        depth=np.r_[depth + np.arange(1, m), depth + 1 + np.flatnonzero(has_front),
                    [depth + m] * rest].astype(np.int64),
        is_front=np.r_[np.zeros(m - 1, bool), np.ones(nfr, bool), np.zeros(rest, bool)],
        coincident=(np.diff(o), x, origin[key[ci]], spine_id[at[ci]]),
        moved=(mo, mi, dest, origin[key[moved]]))
