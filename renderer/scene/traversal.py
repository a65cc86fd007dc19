"""Depth-first traversal with pre- and post-visits (the course's render / postRender).

``traverse`` walks every *path* (a shared node is visited once per parent, as drawing does),
calling ``visitor.pre(node, path)`` on the way down and ``visitor.post(node, path)`` on the way
back up.  ``pre`` returning False skips the children (and the post-visit).  With
``drawn_only=True`` hidden nodes are skipped and a Switch only descends into its active child.

``StackVisitor`` replays a scene as the course's fixed-function program would: each Transform
pushes the modelview stack and multiplies its matrix in, its post-visit pops.  It records the
CTM at every node and the GL call sequence, which is what the CTM inspector shows.
"""

from __future__ import annotations

import numpy as np

from ..math import MatrixStack
from .node import Node

__all__ = ["Visitor", "traverse", "StackVisitor"]


class Visitor:
    def pre(self, node: Node, path: tuple[Node, ...]) -> bool:
        return True

    def post(self, node: Node, path: tuple[Node, ...]) -> None:
        pass


def traverse(root: Node, visitor: Visitor, drawn_only: bool = False) -> None:
    # iterative, so deep graphs do not hit Python's recursion limit
    stack: list[tuple[Node, tuple, bool]] = [(root, (root,), False)]
    while stack:
        node, path, leaving = stack.pop()
        if leaving:
            visitor.post(node, path)
            continue
        if drawn_only and not node.visible:
            continue
        if visitor.pre(node, path) is False:
            continue
        stack.append((node, path, True))
        kids = node.children_to_draw() if drawn_only else node.children
        for c in reversed(kids):
            stack.append((c, path + (c,), False))


class StackVisitor(Visitor):
    """Computes each path's modelview with a ``MatrixStack``, starting from ``view``."""

    def __init__(self, view=None):
        self.stack = MatrixStack()
        if view is not None:
            self.stack.load(view)
        self.ctm: dict[tuple[str, ...], np.ndarray] = {}

    def pre(self, node, path):
        if hasattr(node, "_slot"):
            self.stack.push()
            self.stack.mult(node.local_matrix, f"glMultMatrix({node.name})")
        self.ctm[tuple(n.id for n in path)] = self.stack.top()
        return True

    def post(self, node, path):
        if hasattr(node, "_slot"):
            self.stack.pop()
