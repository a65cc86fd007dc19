"""Copies of subtrees with fresh ids (Duplicate, Make unique).

Most nodes are copied through the scene file format, so they carry exactly what saving would:
fields, matrices, a camera's pose, a render state's overrides.  A geometry and a texture are
copied directly instead, field by field, because the file would lose or re-read what they hold:

* a geometry keeps its primitive and parameters or its mesh (meshes are immutable and are
  shared), its own material (every field, the name too) and its own texture (a copy);
* a texture keeps its image's bytes as they were read (the file may have changed or gone
  since; the bytes are immutable and are shared, not re-encoded), and an image that was refused
  (``Texture.mark_unusable``: a FIFO, a file too large) stays refused in the copy, which never
  opens it.

Nodes shared *within* the subtree stay shared within the copy.
"""

from __future__ import annotations

from .fields import fields_of
from .geometry import Geometry
from .node import Node, new_id
from .serialize import _make_node, _node_dict
from .state import Material
from .texture import BUILTIN_PREFIX, Texture

__all__ = ["clone", "copy_texture"]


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


def copy_texture(tex: Texture, node_id: str | None = None) -> Texture:
    """A new ``Texture`` (id ``node_id``, or a new one) with ``tex``'s fields and image: the
    same bytes when ``tex`` holds them, the same refusal when its image file was refused."""
    c = Texture.from_values(node_id or new_id(), _values(tex))
    if tex.data is not None:
        c.attach_data(tex.data)
    elif not tex.image.startswith(BUILTIN_PREFIX) and tex.error:
        c.mark_unusable(tex.error)  # (read from a file on use: a refused one stays unopened)
    return c


def _values(node: Node) -> dict:
    return {k: getattr(node, k) for k in fields_of(type(node))}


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
    if isinstance(n, Texture):
        return copy_texture(n)
    if hasattr(n, "copy_node"):  # a CSG node (scene/csg.py): its fields and own material/texture
        return n.copy_node()
    if isinstance(n, Geometry):
        return _copy_geometry(n)
    d = _node_dict(n, None)
    d["id"] = new_id()
    d.pop("children", None)
    return _make_node(d, f"copy of {n.name}", None)


def _copy_geometry(n: Geometry) -> Geometry:
    if n.primitive is not None:
        c = Geometry.from_values(new_id(), _values(n), primitive=n.primitive, params=n.params)
    else:
        c = Geometry.from_values(new_id(), _values(n), mesh=n.base_mesh, source=n.source)
    if n.material is not None:
        c.material = Material.from_values(new_id(), _values(n.material))
    if n.texture is not None:
        c.texture = copy_texture(n.texture)
    return c
