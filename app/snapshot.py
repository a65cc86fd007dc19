"""Whole-node state snapshots, so that an undo puts a node back exactly as it was.

``capture`` records every field plus what fields do not hold: a Transform's raw matrix, a
Camera's pose, a Geometry's primitive/parameters or mesh and its own material.  ``restore``
applies a snapshot through the nodes' own validated setters.
"""

from __future__ import annotations

from renderer.scene import Camera, Geometry, Transform, fields_of

__all__ = ["capture", "restore"]

_MAT_FIELDS = ("ambient", "diffuse", "specular", "emission", "shininess")


def capture(node) -> dict:
    st = {"fields": {k: getattr(node, k) for k in fields_of(type(node))}}
    if isinstance(node, Transform):
        st["matrix"] = node.matrix.copy()
    elif isinstance(node, Camera):
        st["pose"] = node.pose.copy()
    elif isinstance(node, Geometry):
        st.update(primitive=node.primitive, params=node.params, mesh=node._mesh, source=node.source,
                  material=node.material,
                  material_fields={k: getattr(node.material, k) for k in _MAT_FIELDS}
                  if node.material is not None else None)
    return st


def restore(node, st: dict) -> None:
    f = dict(st["fields"])
    if isinstance(node, Transform):
        node.set_fields(name=f.pop("name"), visible=f.pop("visible"))
        mode = f.pop("mode")
        if mode == "matrix":
            node.matrix = st["matrix"]
        else:
            node.set_components(**f)
        return
    if isinstance(node, Camera):
        placement = f.pop("placement")
        if placement == "matrix":
            node.set_fields(**f)
            node.pose = st["pose"]
        else:
            node.set_fields(placement="look_at", **f)
        return
    if isinstance(node, Geometry):
        if st["primitive"] is not None:
            if node.primitive != st["primitive"] or node.params != st["params"]:
                node.set_primitive(st["primitive"], st["params"])
        elif node._mesh is not st["mesh"]:
            node.set_mesh(st["mesh"], st["source"])
        if node.material is not st["material"]:
            node.material = st["material"]
        if st["material"] is not None:
            st["material"].set_fields(**st["material_fields"])
    node.set_fields(**f)
