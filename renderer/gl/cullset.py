"""Draw groups limited to the instances that view-frustum culling kept.

The renderer asks ``renderer.spatial.culling`` which instances can be seen (a bool per
WorldCache instance, whole subtrees skipped where a group's bounding volume is outside the
frustum) and draws only those: ``cull_orders`` turns that mask into, per draw group, the rows of
its instance data to upload (the selected instances still first, as ``outline.partition`` puts
them), so one instanced call per group draws exactly the kept instances.  A group whose
instances are all kept keeps its selection order (or None); one with none kept uploads nothing
and is skipped.  Nothing here calls GL.
"""

from __future__ import annotations

import numpy as np

__all__ = ["cull_orders"]


def cull_orders(groups, drawn: np.ndarray, marks: dict) -> dict[int, tuple[np.ndarray | None, int]]:
    """``{id(group): (rows, k)}`` like ``outline.partition``'s marks: ``rows`` the instance rows
    to upload in order (None: all, in the group's order), ``k`` how many of them (first) are
    selected; only the kept instances appear."""
    out = {}
    for g in groups:
        idx = np.asarray(g.instances, dtype=np.int64)
        order, k = marks.get(id(g), (None, 0))
        keep = drawn[idx]
        if keep.all():
            if id(g) in marks:
                out[id(g)] = marks[id(g)]
            continue
        base = np.arange(len(idx)) if order is None else np.asarray(order, dtype=np.int64)
        first, rest = base[:k], base[k:]
        first = first[keep[first]]
        out[id(g)] = (np.concatenate([first, rest[keep[rest]]]), len(first))
    return out
