"""Example 4's traversal printout, for any scene: depth-first pre- and post-order, breadth-first.

The course's ``SceneGraph::updateScene`` visits a node, then its children left to right, depth
first (section 2.2.1, figure 2.2): that is ``dfs-pre``, the order ``Scene.update`` calls
``update(dt)`` in.  ``dfs-post`` lists a node after all of its children (the course's
postRender, where a Transform pops its matrix); ``bfs`` lists the root, then every child of the
root, then every grandchild, "from left to right on the same level, before going to the next
lower level".  Depth-first orders come from ``renderer.scene.traversal.traverse``, so a node
shared by two parents is listed once per path, as drawing visits it.
"""

from __future__ import annotations

from collections import deque

from .scene import Node, Scene, Visitor, traverse
from .scene.limits import MAX_PATHS

__all__ = ["ORDERS", "visit_order", "traversal_lines"]

ORDERS = {"dfs-pre": "depth first, pre-order (the course's updateScene)",
          "dfs-post": "depth first, post-order (children before their parent)",
          "bfs": "breadth first (level by level, left to right)"}


class _Recorder(Visitor):
    def __init__(self, post: bool, limit: int):
        self.post_order, self.limit, self.out = post, limit, []

    def pre(self, node, path):
        if len(self.out) >= self.limit:
            return False
        if not self.post_order:
            self.out.append(path)
        return True

    def post(self, node, path):
        if self.post_order and len(self.out) < self.limit:
            self.out.append(path)


def visit_order(root: Node | Scene, order: str = "dfs-pre", limit: int = MAX_PATHS) -> list[tuple[Node, ...]]:
    """The paths (root first, the visited node last) in the ``order`` of ``ORDERS``, at most
    ``limit`` of them.

    Raises
    ------
    ValueError
        For an order not in ``ORDERS``.
    """
    if order not in ORDERS:
        raise ValueError(f"traversal order {order!r} is not one of {', '.join(ORDERS)}")
    node = root.root if isinstance(root, Scene) else root
    if order == "bfs":
        out, queue = [], deque([(node,)])
        while queue and len(out) < limit:
            path = queue.popleft()
            out.append(path)
            queue.extend(path + (c,) for c in path[-1].children)
        return out
    rec = _Recorder(order == "dfs-post", limit)
    traverse(node, rec)
    return rec.out


def traversal_lines(root: Node | Scene, order: str = "dfs-pre", style: str = "tree",
                    limit: int = 10_000) -> list[str]:
    """The printout: one line per visit.

    ``style="tree"`` numbers each visit and indents it by its depth (``3. Dummy AB  (group,
    depth 2)``); ``style="course"`` prints it as Example 4's ``DummyObject::update`` does
    (``Updating Dummy AB scene object``).  More than ``limit`` visits end with a line saying how
    many were left out.
    """
    if style not in ("tree", "course"):
        raise ValueError(f"traversal style {style!r} is not 'tree' or 'course'")
    paths = visit_order(root, order, limit + 1)
    lines = []
    for i, path in enumerate(paths[:limit], 1):
        n = path[-1]
        if style == "course":
            lines.append(f"Updating {n.name} scene object")
        else:
            lines.append(f"{'  ' * (len(path) - 1)}{i}. {n.name}  ({n.kind}, depth {len(path) - 1})")
    if len(paths) > limit:
        lines.append(f"... (more than {limit:,} visits: the rest left out)")
    return lines
