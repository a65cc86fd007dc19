"""World matrices and bounds for every path through the DAG, recomputed only where needed.

The graph is flattened into *instances*: one per path from the root to a node, so a node shared
by four parents has four instances and four world matrices.  Instances are grouped by depth;
world matrices are computed a level at a time with one batched ``matmul``
(``world[i] = world[parent[i]] @ local[i]``), which is what lets 100,000 changed transforms
update in a few milliseconds.

What changed is found by comparing each instance's stamp with the pool's stamp for its slot
(see ``pool``); a dirty instance dirties its subtree.  When nothing changed since the last
update, ``update`` returns at once and ``recomputed`` is 0.  The flattening is redone only
when the scene's topology changes.
"""

from __future__ import annotations

import numpy as np

from .pool import POOL

__all__ = ["WorldCache"]


class WorldCache:
    def __init__(self, scene):
        self._scene = scene
        self._topology = -1
        self._seen_counter = -1
        self._bounds_key = None
        self.recomputed = 0  # world matrices the last update() computed
        self.world_version = 0  # bumped whenever any world matrix changed; consumers compare it
        self.rebuilds = 0  # how often the graph was flattened

    # flattening -----------------------------------------------------------------------------
    def _rebuild(self) -> None:
        nodes, parent, depth = [], [], []
        stack = [(self._scene.root, -1, 0)]
        while stack:
            node, par, d = stack.pop()
            i = len(nodes)
            nodes.append(node)
            parent.append(par)
            depth.append(d)
            for c in reversed(node._children):
                stack.append((c, i, d + 1))
        self.nodes = nodes
        self.parent = np.array(parent, dtype=np.int64)
        self.depth = np.array(depth, dtype=np.int64)
        self.slot = np.array([getattr(n, "_slot", 0) for n in nodes], dtype=np.int64)
        self.levels = [np.flatnonzero(self.depth == d) for d in range(int(self.depth.max()) + 1)]
        self._parents = [self.parent.take(idx) for idx in self.levels]  # each level's parents
        size = np.ones(len(nodes), dtype=np.int64)
        for idx in reversed(self.levels[1:]):
            np.add.at(size, self.parent[idx], size[idx])
        self.end = np.arange(len(nodes)) + size  # preorder: i's subtree is [i, end[i])
        self.by_node: dict[str, list[int]] = {}
        for i, n in enumerate(nodes):
            self.by_node.setdefault(n.id, []).append(i)
        self.world = np.empty((len(nodes), 4, 4))
        self.stamps = np.full(len(nodes), -1, dtype=np.int64)
        self._topology = self._scene.topology_version
        self._seen_counter = -1
        self._bounds_key = None
        self.rebuilds += 1

    def path(self, i: int) -> tuple:
        """The nodes from the root down to instance ``i``."""
        out = []
        while i >= 0:
            out.append(self.nodes[i])
            i = int(self.parent[i])
        return tuple(reversed(out))

    # update ---------------------------------------------------------------------------------
    def update(self) -> int:
        """Bring every world matrix up to date; returns how many were recomputed."""
        if self._topology != self._scene.topology_version:
            self._rebuild()
        if POOL.counter == self._seen_counter:
            self.recomputed = 0
            return 0
        pool_stamps = POOL.stamps[self.slot]
        dirty = pool_stamps != self.stamps
        data, world, parent, slot = POOL.data, self.world, self.parent, self.slot
        for d, idx in enumerate(self.levels):  # (take, not fancy indexing: the same, faster)
            if d:
                dirty[idx] = dirty.take(idx) | dirty.take(self._parents[d])
            sel = idx.compress(dirty.take(idx))
            if not sel.size:
                continue
            if d == 0:
                world[sel] = data.take(slot.take(sel), 0)
                continue
            ss = slot.take(sel)
            own = ss != 0
            if not own.all():
                plain = sel.compress(~own)
                world[plain] = world.take(parent.take(plain), 0)
                sel, ss = sel.compress(own), ss.compress(own)
            if sel.size:
                world[sel] = np.matmul(world.take(parent.take(sel), 0), data.take(ss, 0))
        self.stamps = pool_stamps
        self._seen_counter = POOL.counter
        self.recomputed = int(dirty.sum())
        if self.recomputed:
            self.world_version += 1
        return self.recomputed

    def instances(self, node) -> list[int]:
        self.update()
        try:
            return self.by_node[node.id]
        except KeyError:
            raise ValueError(f"{node.name!r} is not in this scene") from None

    # bounds ---------------------------------------------------------------------------------
    def bounds(self) -> np.ndarray:
        """``(n, 2, 3)`` world AABB of each instance's subtree; empty subtrees are (inf, -inf)."""
        self.update()
        key = (self._seen_counter, self._topology, self._scene.state_version)
        if key == self._bounds_key:
            return self._bounds
        n = len(self.nodes)
        lo = np.full((n, 3), np.inf)
        hi = np.full((n, 3), -np.inf)
        geo = [i for i, nd in enumerate(self.nodes) if nd.kind == "geometry"]
        if geo:
            boxes = np.array([self.nodes[i].mesh.aabb for i in geo])  # (k, 2, 3)
            corners = np.stack(np.meshgrid([0, 1], [0, 1], [0, 1], indexing="ij"), -1).reshape(8, 3)
            pts = boxes[:, corners, [0, 1, 2]]  # (k, 8, 3)
            w = self.world[geo]
            tp = np.einsum("kij,kpj->kpi", w[:, :3, :3], pts) + w[:, None, :3, 3]
            lo[geo], hi[geo] = tp.min(axis=1), tp.max(axis=1)
        for idx in reversed(self.levels[1:]):
            np.minimum.at(lo, self.parent[idx], lo[idx])
            np.maximum.at(hi, self.parent[idx], hi[idx])
        self._bounds = np.stack([lo, hi], axis=1)
        self._bounds.flags.writeable = False
        self._bounds_key = key
        return self._bounds
