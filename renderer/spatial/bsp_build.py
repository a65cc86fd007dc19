"""Build_BSP_Tree (the course's section 2.5.1), level-synchronous and vectorised.

The course's routine takes the first polygon of a list as the partition plane, keeps the
polygons COINCIDENT with it at the node, sends those IN_FRONT_OF / IN_BACK_OF down the front
and back lists, splits the SPANNING ones into a front piece and a back piece, and recurses.
Here every node of one depth is processed at once: the working polygons are kept grouped by
their node, in list order, so the "first polygon of the list" of every node is the first of its
group; every corner is classified against its node's plane in one product; the spanning
polygons of the whole level are split together (``polygons.split_convex``); and the front and
back lists of the next level are one stable sort.  No recursion, so no recursion limit, and
the Python cost is per level, not per node.

A corner whose distance to the plane is within ``eps`` is on the plane; a polygon with every
corner on it is COINCIDENT (either facing).  The partition polygon itself is always coincident.

Strategies choose each node's plane:

- ``first``: the course: the first polygon of the node's list.
- ``least_splits`` / ``balanced`` / ``mixed``: score ``candidates`` polygons spread evenly over
  the node's list against (up to ``EVAL_SAMPLE`` polygons spread evenly over) the list and
  take the lowest
  ``weight * splits + (1 - weight) * |front - back|`` (``least_splits`` is weight 1 with ties
  broken by balance, ``balanced`` weight 0 with ties broken by splits); a split polygon counts
  on both sides.
- ``axis``: an axis-aligned plane near the median of the polygons' centres along the axis where
  they spread most (the course's figure 2.8; the best of a few cuts between the 25th and 75th
  percentile by the ``mixed`` score, so that it prefers gaps between objects) while a node has
  more than ``leaf_size`` polygons, is shallower than ``axis_depth`` and the cut splits at most
  ``AXIS_MAX_SPLITS`` of its polygons; otherwise a polygon's plane chosen as ``mixed`` does, so
  that every leaf still orders its polygons and an axis plane does not slice one object into
  pieces.  Polygons on an axis plane stay at that node.

Closed convex objects make chains (and, with ``first``, spines) as deep as the object has faces,
one node per level, where the fixed cost per level would add up to seconds.  Past
``log2(polygons) + CHAIN_AFTER`` levels (a balanced tree is done by then), on levels of few
nodes, the builder hands such lists to ``bsp_chain.chains`` (scored strategies: the builder's
choices replayed on a table of the list against its own planes, until a partition would split)
and ``bsp_spine.spine`` (``first``: the spine's partitions walked down at once, the other
polygons sent down it and split where they cross): the same nodes, several levels in one step.
So node depths differ within one step; each node keeps its own.

Nodes are renumbered in preorder (node, front subtree, back subtree) at the end, which is what
lets a traversal order be computed without walking the tree (see ``bsp``).
"""

from __future__ import annotations

import time

import numpy as np

from . import bsp_chain, bsp_spine
from .polygons import PolygonSoup, csr_take, split_convex

__all__ = ["STRATEGIES", "build_arrays"]

STRATEGIES = ("first", "least_splits", "balanced", "mixed", "axis")
EVAL_SAMPLE = 256  # polygons of a node each candidate plane is scored against
MAX_POLYGONS = 4_000_000  # fragments at most: past this a build is refused, not run for minutes
AXIS_POSITIONS = 9  # cuts near the median an axis plane chooses from
SPINE_GROUPS = 64  # spines are looked for on levels of at most this many nodes,
CHAIN_TRIES = 16  # in at most this many of the largest lists of a level,
CHAIN_AFTER = 6  # and only past log2(polygons) + this many levels (a balanced tree is done)
AXIS_MAX_SPLITS = 0.1  # an axis cut splitting more of a node's polygons gives way to a polygon's


def _group_starts(node):
    """Starts of the runs of equal values in a grouped array, and the run lengths."""
    starts = np.flatnonzero(np.r_[True, node[1:] != node[:-1]])
    counts = np.diff(np.r_[starts, len(node)])
    return starts, counts


def _classify(pos, off, idx, planes_per_poly, eps):
    """Per-corner signed distances (0 within eps) and per-polygon max/min."""
    lens = np.diff(off)
    pl = np.repeat(planes_per_poly, lens, axis=0)
    s = np.einsum("ij,ij->i", pos[idx], pl[:, :3]) + pl[:, 3]
    s[np.abs(s) <= eps] = 0.0
    return s, np.maximum.reduceat(s, off[:-1]), np.minimum.reduceat(s, off[:-1])


def _padded_corners(pos, off, idx):
    """``(n, K, 3)`` corners of CSR polygons, short ones padded with their last corner."""
    lens = np.diff(off)
    k = int(lens.max())
    cidx = off[:-1, None] + np.minimum(np.arange(k)[None, :], lens[:, None] - 1)
    return pos[idx[cidx]]


def _scored_planes(pos, off, idx, plane, gstart, gcount, strategy, weight, candidates, eps,
                   sample=EVAL_SAMPLE):
    """Index (into the working list) of the best of up to ``candidates`` polygons per group,
    each scored against up to ``sample`` polygons of its group (both spread evenly).

    Every evaluated polygon meets its group's candidate planes in one batched product
    ``(corners, 3) @ (3, candidates)``; groups with fewer candidates repeat their last one."""
    g = len(gstart)
    c = int(min(candidates, gcount.max()))
    nc = np.minimum(gcount, c)
    j = np.arange(c)
    cand = gstart[:, None] + (np.minimum(j[None, :], nc[:, None] - 1) * gcount[:, None]
                              ) // nc[:, None]  # (g, c), evenly spread over each list
    ne = np.minimum(gcount, sample)
    estart = np.zeros(g + 1, dtype=np.int64)
    np.cumsum(ne, out=estart[1:])
    eg = np.repeat(np.arange(g), ne)
    ej = np.arange(estart[-1]) - estart[:-1][eg]
    ev = gstart[eg] + (ej * gcount[eg]) // ne[eg]
    corners = _padded_corners(pos, off, idx)[ev]  # (e, K, 3)
    cpl = plane[cand][eg]  # (e, c, 4)
    s = np.matmul(corners, cpl[:, :, :3].transpose(0, 2, 1)) + cpl[:, None, :, 3]  # (e, K, c)
    pos_n = s.max(axis=1) > eps
    neg_n = s.min(axis=1) < -eps
    splits = np.add.reduceat(pos_n & neg_n, estart[:-1], axis=0)  # (g, c)
    front = np.add.reduceat(pos_n, estart[:-1], axis=0)
    back = np.add.reduceat(neg_n, estart[:-1], axis=0)
    imbalance = np.abs(front - back)
    big = float(len(off))
    if strategy == "least_splits":
        score = splits * big + imbalance
    elif strategy == "balanced":
        score = imbalance * big + splits
    else:
        score = weight * splits + (1.0 - weight) * imbalance
    best = np.argmin(score, axis=1)  # the first of the lowest
    return cand[np.arange(g), best]


def _axis_planes(pos, off, idx, gstart, gcount, weight, eps, positions=AXIS_POSITIONS):
    """An axis-aligned plane per group, or NaN rows where the centres do not spread.

    The axis is the one along which the polygons' centres spread most; the position is the
    best (``weight * splits + (1 - weight) * imbalance``) of ``positions`` cuts between
    consecutive sorted centres from the 25th to the 75th percentile, so that a plane through
    the median prefers a gap between objects to a cut through one."""
    corners = _padded_corners(pos, off, idx)  # (n, K, 3)
    lo, hi = corners.min(axis=1), corners.max(axis=1)
    cen = corners.mean(axis=1)  # padding repeats corners; close enough for choosing a cut
    g = len(gstart)
    n = len(cen)
    spread = np.maximum.reduceat(cen, gstart) - np.minimum.reduceat(cen, gstart)
    axis = np.argmax(spread, axis=1)
    pgroup = np.repeat(np.arange(g), gcount)
    val = cen[np.arange(n), axis[pgroup]]
    order = np.lexsort((val, pgroup))
    sv = val[order]
    q = np.linspace(0.25, 0.75, positions)
    k = np.clip(np.round(q[None, :] * gcount[:, None]).astype(np.int64), 1,
                np.maximum(gcount[:, None] - 1, 1))
    k = gstart[:, None] + np.minimum(k, gcount[:, None] - 1)
    cut = (sv[np.maximum(k - 1, gstart[:, None])] + sv[k]) / 2  # (g, q): between two centres
    c = cut[pgroup]  # (n, q)
    plo, phi = lo[np.arange(n), axis[pgroup]][:, None], hi[np.arange(n), axis[pgroup]][:, None]
    span = (plo < c - eps) & (phi > c + eps)
    fr = phi > c + eps
    bk = plo < c - eps
    splits = np.add.reduceat(span, gstart, axis=0)
    imbalance = np.abs(np.add.reduceat(fr, gstart, axis=0) - np.add.reduceat(bk, gstart, axis=0))
    best = np.argmin(weight * splits + (1.0 - weight) * imbalance, axis=1)
    out = np.zeros((g, 4))
    out[np.arange(g), axis] = 1.0
    out[:, 3] = -cut[np.arange(g), best]
    out[spread.max(axis=1) <= 0] = np.nan
    out[splits[np.arange(g), best] > AXIS_MAX_SPLITS * gcount] = np.nan  # inside one object
    return out


def build_arrays(soup: PolygonSoup, strategy="first", weight=0.5, candidates=16, eps=None,
                 leaf_size=2, axis_depth=None, max_polygons=MAX_POLYGONS):
    """The tree as a dict of flat arrays (see ``bsp.BSPTree`` for their meaning).

    Raises ``ValueError`` when the fragments would pass ``max_polygons`` (a strategy that
    splits too much for this soup), before the memory and the minutes run out."""
    t0 = time.perf_counter()
    if strategy not in STRATEGIES:
        raise ValueError(f"BSP strategy must be one of {', '.join(STRATEGIES)}, not {strategy!r}")
    if not 0.0 <= float(weight) <= 1.0:
        raise ValueError(f"BSP weight must be between 0 and 1, not {weight!r}")
    if int(candidates) < 1:
        raise ValueError(f"BSP candidates must be at least 1, not {candidates!r}")
    n_in = soup.polygon_count
    nv = len(soup.positions)
    pos_buf = np.empty((max(2 * nv, 16), 3))
    attr_buf = np.empty((len(pos_buf), soup.attributes.shape[1]))
    pos_buf[:nv], attr_buf[:nv] = soup.positions, soup.attributes
    pos, attr = pos_buf[:nv], attr_buf[:nv]  # views of the used part of growing buffers
    if eps is None:
        ext = float(np.ptp(pos, axis=0).max()) if len(pos) else 1.0
        eps = 1e-7 * max(ext, 1e-12)
    eps = float(eps)
    if not eps >= 0:
        raise ValueError(f"BSP eps must be >= 0, not {eps!r}")
    if axis_depth is None:
        axis_depth = int(np.ceil(np.log2(max(n_in, 2)))) + 2
    # working set, grouped by node in list order
    w_off, w_idx = np.array(soup.offsets), np.array(soup.indices)
    w_origin = np.arange(n_in, dtype=np.int64)
    w_node = np.zeros(n_in, dtype=np.int64)
    in_plane = np.asarray(soup.plane)
    w_tried = (None if strategy == "first" else  # the list size a chain stopped early at
               np.full(n_in, np.iinfo(np.int64).max, dtype=np.int64))
    planes, parent, depth_of, is_front = [], [], [], []  # per node, in creation order
    n_nodes = 1 if n_in else 0
    node_depth = np.zeros(max(n_in, 16), dtype=np.int64)  # growing: depth, chain candidate
    chainy = np.ones(len(node_depth), dtype=bool)
    spine_tried = np.zeros(len(node_depth), dtype=np.int64)  # a spine failed at size (0: none)
    parent.append(np.full(n_nodes, -1, dtype=np.int64))
    depth_of.append(np.zeros(n_nodes, dtype=np.int64))
    is_front.append(np.zeros(n_nodes, dtype=bool))
    out_off, out_idx, out_origin, out_node = [], [], [], []
    splits, level = 0, 0
    chains = spines = 0
    chain_after = int(np.ceil(np.log2(max(n_in, 2)))) + CHAIN_AFTER
    while len(w_origin):
        gstart, gcount = _group_starts(w_node)
        gnode = w_node[gstart]
        deep = level >= chain_after
        try_chain = None
        if strategy != "first" and deep:
            try_chain = ((chainy[gnode] | (len(gstart) <= SPINE_GROUPS))
                         & (gcount >= bsp_chain.CHAIN_MIN) & (gcount <= bsp_chain.CHAIN_MAX)
                         & (2 * gcount <= w_tried[gstart]))
            if strategy == "axis":
                try_chain &= node_depth[gnode] >= axis_depth
        if try_chain is not None and try_chain.any():
            tries = np.flatnonzero(try_chain)
            tries = np.sort(tries[np.argsort(-gcount[tries], kind="stable")[:CHAIN_TRIES]])
            ch = bsp_chain.chains(pos, w_off, w_idx, in_plane[w_origin], gstart, gcount, gnode,
                                  tries, chainy[gnode], strategy, float(weight),
                                  int(candidates), eps, n_nodes, node_depth, EVAL_SAMPLE)
            if ch is not None:
                keep, rest_node, tried, new_nodes, recs, ci, cnode = ch
                node_depth = _grown(node_depth, n_nodes + new_nodes)
                chainy = _grown(chainy, n_nodes + new_nodes)
                for nodes, pl, par, dep, isf in recs:  # the new ids in order
                    planes.append((nodes, pl))
                    parent.append(par)
                    is_front.append(isf)
                    depth_of.append(dep)
                    new = np.arange(n_nodes, n_nodes + len(par))
                    node_depth[new] = dep
                    chainy[new] = False  # a remainder: its first plane has a polygon in front
                    n_nodes += len(par)
                o, x = csr_take(w_off, w_idx, ci)
                out_off.append(np.diff(o))
                out_idx.append(x)
                out_origin.append(w_origin[ci])
                out_node.append(cnode)
                chains += new_nodes
                w_node = np.where(rest_node >= 0, rest_node, w_node)
                w_tried = np.minimum(w_tried, tried)
                keep = keep[np.argsort(w_node[keep], kind="stable")]  # grouped by node again
                w_off, w_idx = csr_take(w_off, w_idx, keep)
                w_node, w_origin, w_tried = w_node[keep], w_origin[keep], w_tried[keep]
                if not len(w_origin):
                    break
                gstart, gcount = _group_starts(w_node)
                gnode = w_node[gstart]
        if strategy == "first" and deep and len(gstart) <= SPINE_GROUPS:
            st = spine_tried[gnode]
            ok = (gcount >= 4 * bsp_spine.SPINE_MIN) & ((st == 0) | (2 * gcount <= st))
            for gi in np.flatnonzero(ok)[np.argsort(-gcount[ok], kind="stable")][:CHAIN_TRIES]:
                rows = np.arange(gstart[gi], gstart[gi] + gcount[gi])
                so, si = csr_take(w_off, w_idx, rows)
                res = bsp_spine.spine(pos, attr, so, si, in_plane[w_origin[rows]], eps)
                if res is None:  # its subtrees wait till their lists halve
                    spine_tried[gnode[gi]] = gcount[gi]
                    continue
                chosen, npos, nattr, (_, _, _, kind, _) = res
                pos_buf, attr_buf, nv = _appended(pos_buf, attr_buf, nv, npos, nattr)
                pos, attr = pos_buf[:nv], attr_buf[:nv]
                splits += int((kind == -1).sum())
                sn = bsp_spine.spine_nodes(res[0], res[3], gnode[gi], node_depth[gnode[gi]],
                                           n_nodes, w_origin[rows], in_plane[w_origin[rows]])
                made, m = len(sn["parent"]), len(chosen)
                node_depth = _grown(node_depth, n_nodes + made)
                chainy = _grown(chainy, n_nodes + made)
                spine_tried = _grown(spine_tried, n_nodes + made)
                planes.append(sn["planes"])
                parent.append(sn["parent"])
                is_front.append(sn["is_front"])
                depth_of.append(sn["depth"])
                node_depth[n_nodes:n_nodes + made] = sn["depth"]
                chainy[n_nodes:n_nodes + made] = False
                n_nodes += made
                for a, x in zip((out_off, out_idx, out_origin, out_node), sn["coincident"],
                                strict=True):
                    a.append(x)
                mo, mi, dest, morigin = sn["moved"]
                others = np.flatnonzero(w_node != gnode[gi])
                oo, oi = csr_take(w_off, w_idx, others)
                w_off = np.r_[oo, mo[1:] + oo[-1]]
                w_idx = np.r_[oi, mi]
                w_node = np.r_[w_node[others], dest]
                w_origin = np.r_[w_origin[others], morigin]
                spines += m
                if not len(w_origin):
                    break
                gstart, gcount = _group_starts(w_node)  # (the loop's groups are stale now:
                gnode = w_node[gstart]  # it takes one spine per level)
                break
            if not len(w_origin):
                break
        g = len(gstart)
        gdepth = node_depth[gnode]
        pgroup = np.repeat(np.arange(g), gcount)
        splitter = gstart.copy()  # "first"
        gplane = in_plane[w_origin[splitter]]
        if strategy != "first" and (gcount > 1).any():
            scored = "mixed" if strategy == "axis" else strategy  # axis: where no cut is taken
            splitter = _scored_planes(pos, w_off, w_idx, in_plane[w_origin], gstart, gcount,
                                      scored, float(weight), int(candidates), eps)
            gplane = in_plane[w_origin[splitter]]
        if strategy == "axis" and (gdepth < axis_depth).any():
            big = (gcount > leaf_size) & (gdepth < axis_depth)
            if big.any():
                sel = np.flatnonzero(big)
                sub = np.flatnonzero(np.isin(pgroup, sel))
                so, si = csr_take(w_off, w_idx, sub)
                _, gc2 = _group_starts(pgroup[sub])
                ap = _axis_planes(pos, so, si, np.r_[0, np.cumsum(gc2)[:-1]], gc2,
                                  float(weight), eps)
                ok = ~np.isnan(ap[:, 0])
                gplane = gplane.copy()
                gplane[sel[ok]] = ap[ok]
                splitter = splitter.copy()
                splitter[sel[ok]] = -1
        planes.append((gnode, gplane))
        pp = gplane[pgroup]
        s, smax, smin = _classify(pos, w_off, w_idx, pp, eps)
        is_split = np.zeros(len(w_origin), dtype=bool)
        is_split[splitter[splitter >= 0]] = True
        coin = ((smax == 0) & (smin == 0)) | is_split
        span = (smax > 0) & (smin < 0) & ~coin
        front = (smin >= 0) & (smax > 0) & ~coin
        back = (smax <= 0) & (smin < 0) & ~coin
        # the node's own polygons
        ci = np.flatnonzero(coin)
        o, x = csr_take(w_off, w_idx, ci)
        out_off.append(np.diff(o))
        out_idx.append(x)
        out_origin.append(w_origin[ci])
        out_node.append(w_node[ci])
        # children
        has_f = np.bincount(pgroup, front | span, minlength=g) > 0
        has_b = np.bincount(pgroup, back | span, minlength=g) > 0
        nf, nb = int(has_f.sum()), int(has_b.sum())
        f_id = np.where(has_f, n_nodes + np.cumsum(has_f) - 1, -1)
        b_id = np.where(has_b, n_nodes + nf + np.cumsum(has_b) - 1, -1)
        end = n_nodes + nf + nb
        node_depth = _grown(node_depth, end)
        kids = np.concatenate([gnode[has_f], gnode[has_b]])  # their parents
        kid_depth = node_depth[kids] + 1
        node_depth[n_nodes:end] = kid_depth
        if strategy == "first":
            spine_tried = _grown(spine_tried, end)
            spine_tried[n_nodes:end] = spine_tried[kids]
        else:
            chainy = _grown(chainy, end)
            chainy[n_nodes:end] = np.r_[~has_b[has_f], ~has_f[has_b]]  # one-sided parents
        n_nodes = end
        parent.append(kids)
        is_front.append(np.r_[np.ones(nf, bool), np.zeros(nb, bool)])
        depth_of.append(kid_depth)
        # split the spanning polygons of the whole level at once
        sp = np.flatnonzero(span)
        nw = len(w_origin)
        whole_f, whole_b = np.flatnonzero(front), np.flatnonzero(back)
        entry = [whole_f, whole_b]  # rows of the combined CSR: the working list, then pieces
        child = [f_id[pgroup[whole_f]], b_id[pgroup[whole_b]]]
        key = [whole_f, whole_b]
        offs, idxs = [w_off], [w_idx]
        if len(sp):
            so, si = csr_take(w_off, w_idx, sp)
            sub_s = s[np.repeat(w_off[:-1][sp] - so[:-1], np.diff(so)) + np.arange(len(si))]
            npos, nattr, (fo, fi), (bo, bi) = split_convex(pos, attr, so, si, sub_s)
            pos_buf, attr_buf, nv = _appended(pos_buf, attr_buf, nv, npos, nattr)
            pos, attr = pos_buf[:nv], attr_buf[:nv]
            splits += len(sp)
            m = len(w_idx)
            offs += [fo[1:] + m, bo[1:] + m + len(fi)]
            idxs += [fi, bi]
            entry += [nw + np.arange(len(sp)), nw + len(sp) + np.arange(len(sp))]
            child += [f_id[pgroup[sp]], b_id[pgroup[sp]]]
            key += [sp, sp]
        all_off, all_idx = np.concatenate(offs), np.concatenate(idxs)
        all_origin = np.concatenate([w_origin, w_origin[sp], w_origin[sp]])
        entry, child, key = np.concatenate(entry), np.concatenate(child), np.concatenate(key)
        order = np.argsort(child * (nw + 1) + key, kind="stable")  # by child, in list order
        w_off, w_idx = csr_take(all_off, all_idx, entry[order])
        w_node = child[order]
        w_origin = all_origin[entry[order]]
        if w_tried is not None:
            w_tried = np.concatenate([w_tried, w_tried[sp], w_tried[sp]])[entry[order]]
        level += 1
        if splits + n_in > max_polygons:
            raise ValueError(
                f"BSP ({strategy}) of {n_in} polygons passed {max_polygons} fragments after "
                f"{splits} splits at depth {level}; a strategy with fewer splits (least_splits, "
                f"mixed) suits this scene")
    return _finish(soup, pos, attr, n_nodes, planes, parent, is_front, depth_of, out_off,
                   out_idx, out_origin, out_node, dict(
                       strategy=strategy, polygons_in=n_in, splits=splits, eps=eps,
                       levels=level, chain_nodes=chains, spine_nodes=spines, seconds=0.0), t0)


def _appended(pos_buf, attr_buf, nv, npos, nattr):
    """The vertex buffers with ``npos`` / ``nattr`` written after their ``nv`` used rows
    (grown by doubling), and the new used count."""
    if nv + len(npos) > len(pos_buf):
        cap = 2 * (nv + len(npos))
        pos_buf = np.concatenate([pos_buf[:nv], np.empty((cap - nv, 3))])
        attr_buf = np.concatenate([attr_buf[:nv], np.empty((cap - nv, attr_buf.shape[1]))])
    pos_buf[nv:nv + len(npos)], attr_buf[nv:nv + len(npos)] = npos, nattr
    return pos_buf, attr_buf, nv + len(npos)


def _grown(a, n):
    """``a`` with room for ``n`` entries (doubling; new entries zero / False)."""
    if n <= len(a):
        return a
    return np.concatenate([a, np.zeros(max(n, 2 * len(a)) - len(a), dtype=a.dtype)])


def _finish(soup, pos, attr, n, planes, parent, is_front, depth_of, out_off, out_idx,
            out_origin, out_node, stats, t0):
    plane = np.zeros((n, 4))
    for nodes, pl in planes:
        plane[nodes] = pl
    par = np.concatenate(parent) if n else np.zeros(0, np.int64)
    isf = np.concatenate(is_front) if n else np.zeros(0, bool)
    dep = np.concatenate(depth_of) if n else np.zeros(0, np.int64)
    # preorder renumbering: subtree sizes bottom-up, then positions top-down (BFS ids grow
    # with depth, so one pass each way over the ids in order is a pass over the levels)
    size = np.ones(n, dtype=np.int64)
    front_child = np.full(n, -1, dtype=np.int64)
    back_child = np.full(n, -1, dtype=np.int64)
    kid = np.arange(1, n)
    front_child[par[kid][isf[kid]]] = kid[isf[kid]]
    back_child[par[kid][~isf[kid]]] = kid[~isf[kid]]
    maxd = int(dep.max()) if n else -1
    by_dep = np.argsort(dep, kind="stable")  # chains made ids out of depth order
    cuts = np.searchsorted(dep[by_dep], np.arange(maxd + 2))
    by_depth = [by_dep[cuts[d]:cuts[d + 1]] for d in range(maxd + 1)]
    for ids in reversed(by_depth[1:]):
        np.add.at(size, par[ids], size[ids])
    pre = np.zeros(n, dtype=np.int64)
    for ids in by_depth[1:]:
        p = par[ids]
        fsize = np.where(front_child[p] >= 0, size[np.maximum(front_child[p], 0)], 0)
        pre[ids] = pre[p] + 1 + np.where(isf[ids], 0, fsize)
    inv = np.empty(n, dtype=np.int64)
    inv[pre] = np.arange(n)

    def renum(a):
        return np.where(a >= 0, pre[np.maximum(a, 0)], -1)

    tree = dict(plane=plane[inv], front=renum(front_child)[inv], back=renum(back_child)[inv],
                parent=renum(par)[inv], depth=dep[inv], end=(pre + size)[inv])
    lens = np.concatenate(out_off) if out_off else np.zeros(0, np.int64)
    fo = np.zeros(len(lens) + 1, dtype=np.int64)
    np.cumsum(lens, out=fo[1:])
    fi = np.concatenate(out_idx) if out_idx else np.zeros(0, np.int64)
    origin = np.concatenate(out_origin) if out_origin else np.zeros(0, np.int64)
    fnode = pre[np.concatenate(out_node)] if out_node else np.zeros(0, np.int64)
    order = np.argsort(fnode, kind="stable")
    fo, fi = csr_take(fo, fi, order)
    origin, fnode = origin[order], fnode[order]
    node_off = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(fnode, minlength=n), out=node_off[1:])
    # drop vertices no fragment uses (split corners of pieces that were split again)
    used = np.zeros(len(pos), dtype=bool)
    used[fi] = True
    remap = np.cumsum(used) - 1
    frag = PolygonSoup.from_arrays(pos[used], fo, remap[fi], attr[used],
                                   soup.owner[origin], soup.source[origin], origin,
                                   soup.layout, plane=soup.plane[origin],
                                   scene_key=soup.scene_key)
    tree.update(node_offsets=node_off, fragments=frag, fragment_node=fnode)
    stats.update(nodes=n, depth=maxd + 1, polygons_out=frag.polygon_count)
    stats["seconds"] = time.perf_counter() - t0
    tree["stats"] = stats
    return tree
