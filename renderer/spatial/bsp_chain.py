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

from .polygons import csr_take

__all__ = ["CHAIN_MAX", "CHAIN_MIN", "chain", "chains", "first_has_front", "side_tables"]

CHAIN_MIN = 8  # lists shorter than this are left to the builder's levels
CHAIN_MAX = 4096  # nor longer (the k x k tables): past this a list is split by levels first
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
    ``(steps, rest)``, ``steps`` a list of ``(partition, coincident, front, link_front)``
    positions in the list (arrays, in list order; node ``i + 1`` is node ``i``'s back child,
    ``front`` its front list, left to the builder; or, ``link_front``, with nothing behind,
    node ``i + 1`` is its front child) and ``rest`` the positions of the back list of the last step
    where the chain stops (empty when the list ran out)."""
    k = len(planes)
    for link_front in (False, True):  # nothing in front of any plane, or nothing behind
        pairs = _convex_pairs(pos, off, idx, -planes if link_front else planes, eps)
        if pairs is None:
            continue
        if not len(pairs[0]):
            # no two polygons in one plane: every strategy takes the first of the list (it is
            # its own first sample, so its back count is the lowest), node by node
            ar = np.arange(k)
            return [(int(i), ar[i:i + 1], ar[:0], link_front) for i in range(k)], ar[:0]
        steps = _convex_chain(k, pairs, strategy, weight, candidates, sample)
        return [(s, co, f, link_front) for s, co, f in steps], np.arange(0)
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
        if row_b.any():  # on down the back side, what is in front a list of its own
            steps.append((int(sp), cur[coin], cur[row_f], False))
            cur = cur[row_b]
        else:  # nothing behind: on down the front side
            steps.append((int(sp), cur[coin], cur[:0], True))
            cur = cur[row_f]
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
    plain = strategy == "first" or (strategy in ("mixed", "axis") and weight >= 1.0)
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


def chains(pos, off, idx, plane, gstart, gcount, gnode, groups, chainy, strategy, weight,
           candidates, eps, n_nodes, node_depth, sample):
    """Build the chains of ``groups`` of the builder's working list in one step.

    Returns None when no chain starts, else ``(keep, rest_node, tried, new_nodes, records,
    coincident, coincident_node)``: the working rows still to build, the node each row moves to
    (-1 for its own), the list size a chain stopped early at, the nodes made, and per chain
    ``(nodes, planes, parents, depths, is_front)``: the chain's nodes (the first is the group's
    own) and their planes, then the parent, depth and side of each node made (ids in order).
    ``chainy``: per group, whether its parent had nothing in front (else only a spine with
    front lists is looked for)."""
    big = float(len(off))
    n = len(off) - 1
    keep = np.ones(n, dtype=bool)
    rest_node = np.full(n, -1, dtype=np.int64)
    tried = np.full(n, np.iinfo(np.int64).max, dtype=np.int64)
    recs, coin, coin_node = [], [], []
    made = 0
    for gi in groups:
        rows = np.arange(gstart[gi], gstart[gi] + gcount[gi])
        so, si = csr_take(off, idx, rows)
        pl = plane[rows]
        if first_has_front(pos, so, si, pl, strategy, weight, candidates, sample, big,
                           eps, fronts=True):
            continue
        steps, rest = chain(pos, so, si, pl, strategy, weight, candidates, sample, big, eps)
        if not steps:
            continue
        m = len(steps) + (1 if len(rest) else 0)  # chain nodes, then the remainder's node
        nodes = np.r_[gnode[gi], n_nodes + made + np.arange(m - 1)]
        has_f = np.array([len(st[2]) > 0 for st in steps])
        link = np.array([st[3] for st in steps], dtype=bool)
        nf = int(has_f.sum())
        f_id = n_nodes + made + m - 1 + np.arange(nf)
        made += m - 1 + nf
        split_at = np.array([st[0] for st in steps])
        d0 = node_depth[gnode[gi]]
        recs.append((nodes[:len(steps)], plane[rows[split_at]],
                     np.r_[nodes[:-1], nodes[:len(steps)][has_f]],
                     np.r_[d0 + np.arange(1, m), d0 + 1 + np.flatnonzero(has_f)],
                     np.r_[link[:m - 1], np.ones(nf, bool)]))
        keep[rows] = False
        for i, st in enumerate(steps):
            c = st[1]
            coin.append(rows[c])
            coin_node.append(np.full(len(c), nodes[i], dtype=np.int64))
        for j, f in zip(f_id, [st[2] for st in steps if len(st[2])], strict=True):
            keep[rows[f]] = True
            rest_node[rows[f]] = j
        if len(rest):
            keep[rows[rest]] = True
            rest_node[rows[rest]] = nodes[-1]
            if len(steps) < len(rows) // 4:
                tried[rows[rest]] = len(rows)
        if len(steps) < CHAIN_MIN // 2:  # hardly a chain: its lists wait till they halve
            tried[rows[keep[rows]]] = len(rows)
    if not recs:
        return None
    return (np.flatnonzero(keep), rest_node, tried, made, recs,
            np.concatenate(coin), np.concatenate(coin_node))
