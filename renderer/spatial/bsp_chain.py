"""Chains of Build_BSP_Tree nodes built in one step (for ``bsp_build``).

A closed convex object (a sphere) has every face's plane with all its other faces behind it, so
once a node's list holds one such object the course's routine makes a chain: the partition
polygon stays at the node, everything else goes to the back list, and the back child does the
same, as many levels deep as the object has faces.  The level-synchronous builder pays a fixed
numpy cost per level, so such a chain would cost hundreds of levels for one node each.

``chain(...)`` takes one node's list (``k`` polygons, in list order), classifies every polygon
against every polygon's plane at once (``k x k``, the same eps rule as the builder: a corner
within eps is on the plane) and replays the builder's choices on those tables: the same
partition polygon per strategy (``first``: the first of the list; the scored strategies: the same
candidates and samples, the same score), the coincident polygons kept at the node, the rest sent
back.  It stops at the first node whose partition plane has a polygon in front of it or
spanning it (that node and everything under it is left to the builder), so the nodes it returns
are exactly the ones the builder would make, and no polygon is split.
"""

from __future__ import annotations

import numpy as np

from .polygons import csr_take, split_convex

__all__ = ["CHAIN_MAX", "CHAIN_MIN", "chain", "first_has_front", "spine"]

CHAIN_MIN = 8  # lists shorter than this are left to the builder's levels
CHAIN_MAX = 4096  # nor longer (the k x k tables): past this a list is split by levels first
SPINE_MIN = 4  # a spine shorter than this is left to the builder's levels
SPINE_WALK = 1024  # list positions a spine is looked for in (an m x m table)
CELLS = 1 << 22  # corner-plane products per chunk of the tables


def _padded(pos, off, idx):
    lens = np.diff(off)
    k = int(lens.max())
    cidx = off[:-1, None] + np.minimum(np.arange(k)[None, :], lens[:, None] - 1)
    return pos[idx[cidx]]


def side_tables(pos, off, idx, planes, eps):
    """``(r, k)`` booleans: polygon ``j`` has a corner in front of plane ``i`` (more than eps),
    and one behind it."""
    return _corner_tables(_padded(pos, off, idx), planes, eps)


def _corner_tables(corners, planes, eps):
    """``side_tables`` of padded corners ``(k, K, 3)``."""
    k, kk = corners.shape[:2]
    r = len(planes)
    front = np.empty((r, k), dtype=bool)
    back = np.empty((r, k), dtype=bool)
    step = max(1, CELLS // max(k * kk, 1))
    ft = corners.transpose(2, 1, 0).reshape(3, -1).copy()  # corner-major: (3, K * k)
    for a in range(0, r, step):
        pl = planes[a:a + step]
        s = (np.einsum("ij,jk->ik", pl[:, :3], ft) + pl[:, 3:]).reshape(len(pl), kk, k)
        hi, lo = s[:, 0].copy(), s[:, 0].copy()
        for c in range(1, kk):  # elementwise over the few corners: faster than a reduce
            np.maximum(hi, s[:, c], out=hi)
            np.minimum(lo, s[:, c], out=lo)
        front[a:a + step] = hi > eps
        back[a:a + step] = lo < -eps
    return front, back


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


def _pick(front, back, cur, strategy, weight, candidates, sample, big):
    """The builder's partition polygon (a position in ``cur``) for the list ``cur``."""
    n = len(cur)
    if strategy == "first" or n == 1:
        return 0
    nc = min(n, candidates)
    cj = (np.arange(nc) * n) // nc
    ne = min(n, sample)
    ev = (np.arange(ne) * n) // ne
    score = _score(front[np.ix_(cur[cj], cur[ev])], back[np.ix_(cur[cj], cur[ev])], strategy,
                   weight, big)
    return int(cj[np.argmin(score)])


def _score(f, b, strategy, weight, big):
    """``bsp_build._scored_planes``'s score of candidate rows against sample columns."""
    splits = (f & b).sum(axis=1)
    imbalance = np.abs(f.sum(axis=1) - b.sum(axis=1))
    if strategy == "least_splits":
        return splits * big + imbalance
    if strategy == "balanced":
        return imbalance * big + splits
    return weight * splits + (1.0 - weight) * imbalance


def first_has_front(pos, off, idx, planes, strategy, weight, candidates, sample, big, eps,
                    fronts=False):
    """Whether the builder's partition polygon for this list has a polygon in front of its
    plane or spanning it (then no chain starts here; with ``fronts``, only spanning counts):
    one row of the tables (or the scored candidates' rows against the samples)."""
    n = len(off) - 1
    if strategy == "first":
        rows = np.array([0])
    else:
        nc = min(n, candidates)
        ne = min(n, sample)
        cj = (np.arange(nc) * n) // nc
        ev = (np.arange(ne) * n) // ne
        so, si = csr_take(off, idx, ev)
        f, b = side_tables(pos, so, si, planes[cj], eps)  # candidates x samples, as _pick
        rows = np.array([cj[np.argmin(_score(f, b, strategy, weight, big))]])
    f, b = side_tables(pos, off, idx, planes[rows], eps)
    f[0, rows[0]] = False  # the partition polygon itself is coincident
    if fronts:
        return bool((f & b).any())
    return bool(f.any())


def chain(pos, off, idx, planes, strategy, weight, candidates, sample, big, eps):
    """Replay the builder on one node's list of ``k`` polygons while its nodes split nothing:
    ``(steps, rest)``, ``steps`` a list of ``(partition, coincident, front)`` positions in the
    list (arrays, in list order; node ``i + 1`` is node ``i``'s back child, ``front`` its front
    list, left to the builder) and ``rest`` the positions of the back list of the last step
    where the chain stops (empty when the list ran out)."""
    k = len(planes)
    pairs = _convex_pairs(pos, off, idx, planes, eps)
    if pairs is not None:  # nothing in front of any plane: a convex set
        if not len(pairs[0]):
            # no two polygons in one plane: every strategy takes the first of the list (it is
            # its own first sample, so its back count is the lowest), node by node
            ar = np.arange(k)
            return [(int(i), ar[i:i + 1], ar[:0]) for i in range(k)], ar[:0]
        return _convex_chain(k, pairs, strategy, weight, candidates, sample), np.arange(0)
    front, back = side_tables(pos, off, idx, planes, eps)
    steps = []
    cur = np.arange(k)
    while len(cur):
        p = _pick(front, back, cur, strategy, weight, candidates, sample, big)
        sp = cur[p]
        row_f, row_b = front[sp, cur], back[sp, cur]
        row_f[p] = row_b[p] = False
        if (row_f & row_b).any():  # a split: left to the builder
            return steps, cur
        coin = ~(row_f | row_b)
        steps.append((int(sp), cur[coin], cur[row_f]))
        cur = cur[row_b]
    return steps, cur


def _convex_pairs(pos, off, idx, planes, eps):
    """None if a corner of the list is in front of one of its planes (more than eps); else the
    ``(plane, polygon)`` pairs, plane != polygon, of polygons with every corner on the plane
    (coincident: with nothing in front, every other polygon is behind).  One product of the
    planes with the list's distinct vertices, the corners on a plane found sparsely."""
    pts, inv = np.unique(pos[idx[off[0]:off[-1]]], axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    verts = pts  # distinct corner positions (one mesh's faces share them)
    p = pts.T.copy()
    k = len(planes)
    step = max(1, CELLS // max(len(verts), 1))
    on_pl, on_v = [], []
    for a in range(0, k, step):
        pl = planes[a:a + step]
        s = np.einsum("ij,jk->ik", pl[:, :3], p) + pl[:, 3:]  # (matmul is slower at 3)
        if (s > eps).any():
            return None
        r, v = np.nonzero(s >= -eps)
        on_pl.append(r + a)
        on_v.append(v)
    on_pl, on_v = np.concatenate(on_pl), np.concatenate(on_v)
    # corners of each vertex (CSR), then per (plane, polygon) the corners on the plane
    lens = np.diff(off)
    corner_poly = np.repeat(np.arange(k), lens)
    by_v = np.argsort(inv, kind="stable")
    v_start = np.searchsorted(inv[by_v], np.arange(len(verts) + 1))
    per = v_start[on_v + 1] - v_start[on_v]
    pl_rep = np.repeat(on_pl, per)
    c_rep = by_v[np.repeat(v_start[on_v], per) + np.arange(per.sum())
                 - np.repeat(np.cumsum(per) - per, per)]
    code = pl_rep * k + corner_poly[c_rep]
    u, cnt = np.unique(code, return_counts=True)
    pl_u, po_u = u // k, u % k
    full = (cnt == lens[po_u]) & (pl_u != po_u)
    return pl_u[full], po_u[full]


def _convex_chain(k, pairs, strategy, weight, candidates, sample):
    """``chain``'s steps for a list with nothing in front of any of its planes: coincident
    (not behind) pairs are the only thing the scores see, each candidate's score falls with
    the samples on its plane (``back = samples - coincident``), so the partner lists are all
    that is kept."""
    r = np.r_[np.arange(k), pairs[0]]
    c = np.r_[np.arange(k), pairs[1]]
    o = np.lexsort((c, r))
    r, c = r[o], c[o]
    cnt = np.bincount(r, minlength=k)
    width = int(cnt.max())
    part = np.full((k, width), k, dtype=np.int64)  # k: a slot that is never alive
    part[r, np.arange(len(r)) - np.repeat(np.cumsum(cnt) - cnt, cnt)] = c
    alive = np.ones(k + 1, dtype=bool)
    alive[k] = False
    mark = np.zeros(k + 1, dtype=bool)
    steps = []
    plain = strategy == "first" or (strategy == "mixed" and weight >= 1.0)
    while True:
        cur = np.flatnonzero(alive)
        n = len(cur)
        if not n:
            return steps
        if plain or n == 1:
            p = 0
        else:
            nc, ne = min(n, candidates), min(n, sample)
            cj = (np.arange(nc) * n) // nc
            if ne == n:
                on = alive[part[cur[cj]]].sum(axis=1)
            else:
                mark[:] = False
                mark[cur[(np.arange(ne) * n) // ne]] = True
                on = mark[part[cur[cj]]].sum(axis=1)
            p = int(cj[np.argmax(on)])  # the first of the most on its plane: the lowest score
        sp = cur[p]
        coin = part[sp][alive[part[sp]]]
        alive[coin] = False
        steps.append((int(sp), np.sort(coin), coin[:0]))


def _classes(pos, off, idx, planes, eps):
    """``(r, k)`` classes of polygon ``j`` against plane ``i``: 0 behind, 1 in front,
    2 coincident, 3 spanning (the builder's rule)."""
    f, b = side_tables(pos, off, idx, planes, eps)
    return np.where(f & b, 3, np.where(f, 1, np.where(b, 0, 2)))


def spine(pos, attr, off, idx, planes, eps, walk=SPINE_WALK):
    """The course's ``first`` strategy down one node's back side while it lasts, in one step.

    The node's list (``k`` polygons in list order, planes ``planes``) takes its first polygon as
    the partition; the next node's partition is the first polygon behind it, and so on: a
    *spine* of nodes, each the back child of the one before, while no polygon of the list
    before the next partition spans a spine plane (its back piece would come first there).
    Every other polygon travels down the spine until a plane has it in front (it goes to that
    node's front list), on the plane (it stays there) or across (it is split: the front piece
    goes to the front list, the back piece travels on); whatever passes the last plane is that
    node's back list.

    Returns None when the spine would be shorter than ``SPINE_MIN``; else ``(spine, npos,
    nattr, items)``: the spine's partition positions in the list; the new split vertices
    (numbered from ``len(pos)``); and the items ``(off, idx, key, kind, at)`` in CSR, the
    list's polygons and then the pieces, ``key`` the list position each comes from, ``kind``
    0 coincident at spine node ``at``, 1 front list of node ``at``, 2 the last node's back list,
    -1 split (a piece of it is an item)."""
    k = len(planes)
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
