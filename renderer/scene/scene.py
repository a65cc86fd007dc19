"""``Scene``: the root of a graph, its settings, its events and its world-matrix cache.

Views (the tree model, the renderer) never poll nodes: the scene tells them what changed.
Listeners get ``SceneEvent``s in pairs around structural edits (``about_to_insert`` /
``inserted``, ``about_to_remove`` / ``removed``), which is what a Qt item model needs for
``beginInsertRows``/``endInsertRows``, plus ``changed`` for a node's field and ``matrices``
for a batch of new transforms.

Three counters say what kind of change happened, so each consumer does only the work needed:
``topology_version`` (children added or removed), ``state_version`` (a field that changes what
is drawn or how: a renderer rebuilds its render list), ``uniform_version`` (a field that only
changes a uniform value, ``Node.uniform_field``: a colour, a fog density) and the matrix pool's
stamps (transforms; see ``WorldCache``).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable
from typing import NamedTuple

import numpy as np

from .cache import WorldCache
from .limits import MAX_PATHS
from .node import Group, Node
from .pool import POOL
from .state import RenderState
from .transform import Camera, Transform

__all__ = ["Scene", "SceneEvent", "TransformBatch"]

_serials = itertools.count(1)
_MATRIX_FIELDS = {"matrix", "translation", "rotation", "rotation_order", "scale", "shear", "order",
                  "mode", "components", "eye", "center", "up", "pose", "placement"}


class SceneEvent(NamedTuple):
    kind: str  # about_to_insert, inserted, about_to_remove, removed, changed, matrices
    node: Node | None
    parent: Node | None = None
    index: int | None = None
    field: str | None = None


class Scene:
    """A scene graph with a root ``Group``, scene-wide ``settings`` and an active camera."""

    def __init__(self, root: Node | None = None, settings: RenderState | None = None,
                 _instances: int | None = None):
        self.serial = next(_serials)  # unique per scene, unlike id(), for caches keyed by scene
        self._listeners: list[Callable[[SceneEvent], None]] = []
        self._nodes: dict[str, Node] = {}
        self.topology_version = 0
        self.state_version = 0
        self.uniform_version = 0  # uniform-only fields (Node.uniform_field): no list rebuild
        self.root = root if root is not None else Group("Root")
        self._bind(self.root)
        # paths from the root (see limits); a loader that counted them already passes the count
        self._instances = subtree_instances(self.root) if _instances is None else _instances
        self._pending = 0
        self.settings = settings if settings is not None else RenderState.defaults()
        self.settings._scene = self
        self._active_camera: Camera | None = None
        self._parked_camera: Camera | None = None  # the active camera a removal took away
        self.cache = WorldCache(self)
        self.time = 0.0  # the animation clock, seconds (``update``, ``seek``; see ``animation``)

    # events ---------------------------------------------------------------------------------
    def subscribe(self, fn: Callable[[SceneEvent], None]) -> Callable[[], None]:
        """Call ``fn(event)`` on every change; returns a function that unsubscribes."""
        self._listeners.append(fn)
        return lambda: self._listeners.remove(fn) if fn in self._listeners else None

    def _emit(self, ev: SceneEvent) -> None:
        for fn in list(self._listeners):
            fn(ev)

    def _about_to_insert(self, parent, index, child) -> None:
        for n in child.walk():  # refuse before anything changes
            other = self._nodes.get(n.id)
            if other is not None and other is not n:
                raise ValueError(f"a different node with id {n.id!r} is already in the scene")
        added = paths_to(parent, self) * subtree_instances(child)
        if self._instances + added > MAX_PATHS:  # twenty Ctrl+drags under shared nodes: 2^20
            raise ValueError(
                f"adding {child.name!r} under {parent.name!r} would make {self._instances + added:,} "
                f"instances (paths from the root); the limit is {MAX_PATHS:,}")
        self._pending = added
        self._emit(SceneEvent("about_to_insert", child, parent, index))

    def _inserted(self, parent, index, child) -> None:
        self._instances += self._pending
        self._bind(child)
        parked = self._parked_camera
        if parked is not None and self._active_camera is None and parked._scene is self:
            self._active_camera = parked  # a move (remove, then add) keeps the view
            self._parked_camera = None
        self.topology_version += 1
        self._emit(SceneEvent("inserted", child, parent, index))

    def _about_to_remove(self, parent, index, child) -> None:
        self._pending = paths_to(parent, self) * subtree_instances(child)
        self._emit(SceneEvent("about_to_remove", child, parent, index))

    def _removed(self, parent, index, child) -> None:
        self._instances -= self._pending
        reachable = {id(n) for n in self.root.walk()}
        for n in child.walk():
            if id(n) not in reachable:
                n._scene = None
                self._nodes.pop(n.id, None)
                if n is self._active_camera:
                    self._active_camera = None
                    self._parked_camera = n  # comes back if the node is re-inserted
        self.topology_version += 1
        self._emit(SceneEvent("removed", child, parent, index))

    def _node_changed(self, node, field) -> None:
        if node.uniform_field(field):
            self.uniform_version += 1
        elif not (field in _MATRIX_FIELDS and isinstance(node, Transform | Camera)):
            self.state_version += 1
        self._emit(SceneEvent("changed", node, field=field))

    def _bind(self, node: Node) -> None:
        nodes, stack = self._nodes, [node]
        while stack:
            n = stack.pop()
            if n._scene is self:
                continue  # (and so is everything below it)
            if n._scene is not None:
                raise ValueError(f"{n.name!r} belongs to another scene")
            n._scene = self
            nodes[n._id] = n
            stack.extend(n._children)

    # lookup ---------------------------------------------------------------------------------
    def find(self, node_id: str) -> Node:
        try:
            return self._nodes[node_id]
        except KeyError:
            raise ValueError(f"no node with id {node_id!r} in the scene") from None

    def __contains__(self, node) -> bool:
        return isinstance(node, Node) and self._nodes.get(node.id) is node

    @property
    def nodes(self) -> list[Node]:
        """Every node once, depth-first from the root."""
        return list(self.root.walk())

    @property
    def active_camera(self) -> Camera | None:
        return self._active_camera

    @active_camera.setter
    def active_camera(self, cam: Camera | None) -> None:
        if cam is not None and cam not in self:
            raise ValueError(f"camera {getattr(cam, 'name', cam)!r} is not in the scene")
        self._active_camera = cam
        self._parked_camera = None
        self.state_version += 1
        self._emit(SceneEvent("changed", cam, field="active_camera"))

    # matrices and bounds --------------------------------------------------------------------
    def paths(self, node: Node) -> list[tuple[Node, ...]]:
        return [self.cache.path(i) for i in self.cache.instances(node)]

    def world_matrices(self, node: Node) -> np.ndarray:
        """``(k, 4, 4)``: one world matrix per path to ``node`` (read-only)."""
        idx = self.cache.instances(node)  # (updates the cache first)
        w = self.cache.world[idx]
        w.flags.writeable = False
        return w

    def world_matrix(self, node: Node, path: int = 0) -> np.ndarray:
        ws = self.world_matrices(node)
        if not 0 <= path < len(ws):
            raise ValueError(f"{node.name!r} has {len(ws)} path(s); no path {path}")
        return ws[path]

    def bounds(self, node: Node | None = None) -> np.ndarray | None:
        """World AABB ``[[min], [max]]`` of ``node``'s subtree over all its paths (None if empty)."""
        idx = self.cache.instances(node or self.root)
        b = self.cache.bounds()[idx]
        lo, hi = b[:, 0].min(axis=0), b[:, 1].max(axis=0)
        return None if not np.all(np.isfinite(lo)) else np.array([lo, hi])

    def bounding_sphere(self, node: Node | None = None) -> tuple[np.ndarray, float] | None:
        b = self.bounds(node)
        if b is None:
            return None
        return b.mean(axis=0), float(np.linalg.norm(b[1] - b[0]) / 2)

    def transform_batch(self, transforms: Iterable[Transform]) -> TransformBatch:
        return TransformBatch(self, list(transforms))

    # passes ---------------------------------------------------------------------------------
    def update(self, dt: float = 0.0) -> None:
        """The course's ``updateScene``: advance ``time`` by ``dt`` seconds and pose every
        animated node there (``animation.advance``), then ``node.update(dt)`` depth-first,
        once per node, for the nodes that override it."""
        from .animation import advance

        advance(self, dt)

    def seek(self, t: float) -> None:
        """Set the animation clock to ``t`` seconds: the scene is posed as at ``t``, whatever
        time it was at before (``animation.seek``)."""
        from .animation import seek

        seek(self, t)


class TransformBatch:
    """Many transforms set in one vectorised write (animation, simulation, S3 of the benchmark).

    The transforms switch to raw-matrix mode; ``set`` validates the whole array first.
    """

    def __init__(self, scene: Scene, transforms: list[Transform]):
        for t in transforms:
            if not isinstance(t, Transform):
                raise ValueError(f"TransformBatch takes Transform nodes, not {t!r}")
            t._f_mode = "matrix"
        self.scene = scene
        self.transforms = transforms
        self.slots = np.array([t._slot for t in transforms], dtype=np.int64)

    def set(self, matrices: np.ndarray) -> None:
        m = np.asarray(matrices, dtype=np.float64)
        if m.shape != (len(self.slots), 4, 4):
            raise ValueError(f"TransformBatch.set: expected shape ({len(self.slots)}, 4, 4), got {m.shape}")
        if not np.isfinite(m).all():
            raise ValueError("TransformBatch.set: the matrices contain NaN or infinity")
        POOL.write_many(self.slots, m)
        self.scene._emit(SceneEvent("matrices", None))


def paths_to(node: Node, scene: Scene) -> int:
    """How many paths lead from the scene's root to ``node`` (through parents in the scene),
    exactly; 1 for a node not yet in the scene's graph."""
    return _dag_sum(node, lambda n: [p for p in n._parents if p._scene is scene],
                    lambda n, ups: 0 if ups else 1)


def subtree_instances(node: Node) -> int:
    """Instances of ``node``'s subtree below one path to it: paths from ``node`` to every node
    under it (itself included), exactly."""
    return _dag_sum(node, lambda n: n._children, lambda n, kids: 1)


def _dag_sum(node, neighbours, own) -> int:
    """``f(n) = own(n, nb) + sum(f(m) for m in nb)`` with ``nb = neighbours(n)``, over a DAG,
    each node once (iterative post-order, so any depth works)."""
    memo: dict[int, int] = {}
    stack = [(node, False)]
    while stack:
        n, ready = stack.pop()
        if id(n) in memo:
            continue
        nb = neighbours(n)
        if ready or not nb:
            memo[id(n)] = own(n, nb) + sum(memo[id(m)] for m in nb)
            continue
        stack.append((n, True))
        stack.extend((m, False) for m in nb if id(m) not in memo)
    return memo[id(node)]
