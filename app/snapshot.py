"""Whole-node state snapshots, so that an undo puts a node back exactly as it was.

``capture`` records every field plus what fields do not hold: a Transform's raw matrix, a
Camera's pose, a Geometry's primitive/parameters or mesh and its own material and texture, a
Texture's image bytes (``Texture.data``: an undo of "set image" must bring back the old bytes,
not only the old file name).  ``restore``
applies a snapshot through the nodes' own validated setters.
"""

from __future__ import annotations

from renderer.scene import Camera, Geometry, Texture, Transform, fields_of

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
                  if node.material is not None else None,
                  texture=node.texture,
                  texture_state=capture(node.texture) if node.texture is not None else None)
    elif isinstance(node, Texture):
        st["data"] = node.data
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
        if "texture" in st:
            if node.texture is not st["texture"]:
                node.texture = st["texture"]
            if st["texture"] is not None:
                restore(st["texture"], st["texture_state"])
    if isinstance(node, Texture) and node.data is not st.get("data"):
        node._data = st.get("data")  # the bytes of the image named by the restored field
        if f.get("image") == node.image:
            node._changed("image")  # same file name, other bytes: decode again
    node.set_fields(**f)
