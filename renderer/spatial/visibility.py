"""Which instances of a scene's world cache are drawn: visible, and chosen by every Switch above.

A node is hidden when its own ``visible`` is off or when it is a child its parent does not draw
(``children_to_draw``: a Switch draws one child, a CSG node none of its operands); a hidden node
hides its whole subtree.  The cache stores the tree in pre-order with each node's subtree ending
at ``end[i]``, so one forward walk that skips hidden subtrees decides every instance.  Picking
and the render list both ask this one function.
"""

from __future__ import annotations

import numpy as np

from ..scene.node import Node

_ALL = Node.children_to_draw  # a parent whose class keeps this draws all its children

__all__ = ["visibility"]


def visibility(cache) -> np.ndarray:
    """A bool array, one entry per instance of ``cache`` (a ``WorldCache``): is it drawn?"""
    n = len(cache.nodes)
    visible = np.ones(n, dtype=bool)
    i = 0
    nodes, parent, end = cache.nodes, cache.parent, cache.end
    while i < n:
        node = nodes[i]
        p = int(parent[i])
        hidden = not node.visible or (
            p >= 0 and type(nodes[p]).children_to_draw is not _ALL  # a Switch, a CSG node
            and node not in nodes[p].children_to_draw()
        )
        if hidden or (p >= 0 and not visible[p]):
            visible[i : end[i]] = False
            i = int(end[i])
            continue
        i += 1
    return visible
