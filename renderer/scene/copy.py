"""Copies of subtrees with fresh ids (Duplicate, Make unique).

A copy is made through the scene file format, so it carries exactly what saving would:
fields, matrices, primitive parameters or the mesh, the geometry's own material.  Nodes shared
*within* the subtree stay shared within the copy; meshes are immutable and are shared.
"""

from __future__ import annotations

from .geometry import Geometry
from .node import Node, new_id
from .serialize import _make_node, _node_dict

__all__ = ["clone"]


def clone(node: Node) -> Node:
    """A deep copy of ``node``'s subtree in which every node has a new id (iterative, so any
    depth the loader accepts can be duplicated)."""
    made: dict[int, Node] = {}
    for n in _post_order(node):
        c = _copy_one(n)
        made[id(n)] = c
        c._children.extend(made[id(k)] for k in n.children)
        for k in c._children:
            k._parents.append(c)
    return made[id(node)]


def _post_order(node: Node):
    """Each node of the subtree once, children before parents."""
    out, seen, stack = [], set(), [(node, False)]
    while stack:
        n, expanded = stack.pop()
        if expanded:
            out.append(n)
            continue
        if id(n) in seen:
            continue
        seen.add(id(n))
        stack.append((n, True))
        stack.extend((c, False) for c in reversed(n.children) if id(c) not in seen)
    return out


def _copy_one(n: Node) -> Node:
    d = _node_dict(n, None)
    d["id"] = new_id()
    if isinstance(n, Geometry) and n.primitive is None:
        c = Geometry(mesh=n.mesh, name=n.name, id=d["id"], source=n.source)
        c.color = n.color
        c.visible = n.visible
        if n.material is not None:
            c.get_material().set_fields(**{k: getattr(n.material, k) for k in
                                           ("ambient", "diffuse", "specular", "emission", "shininess")})
        return c
    d.pop("children", None)
    return _make_node(d, f"copy of {n.name}", None)
