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
    """A deep copy of ``node``'s subtree in which every node has a new id."""
    made: dict[int, Node] = {}

    def copy(n: Node) -> Node:
        if id(n) in made:
            return made[id(n)]
        d = _node_dict(n, None)
        d["id"] = new_id()
        if isinstance(n, Geometry) and n.primitive is None:
            d.pop("mesh", None)
            c = Geometry(mesh=n.mesh, name=n.name, id=d["id"], source=n.source)
            c.color = n.color
            c.visible = n.visible
            if n.material is not None:
                c.get_material().set_fields(**{k: getattr(n.material, k) for k in
                                               ("ambient", "diffuse", "specular", "emission", "shininess")})
        else:
            c = _make_node(d, f"copy of {n.name}", None)
        made[id(n)] = c
        for child in n.children:
            c.add_child(copy(child))
        return c

    return copy(node)
