"""Whole-node state snapshots, so that an undo puts a node back exactly as it was.

``capture`` records every field plus what fields do not hold: a Transform's raw matrix, a
Camera's pose, a Geometry's primitive/parameters or mesh, its own material and its own texture
(the objects, so undo re-attaches the very same ones, and their fields), and a Texture's image
state: the image bytes it holds and what its image resolved to.  The bytes are immutable and
kept by reference; restoring the resolved state means an image that was refused (a FIFO, a file
too large: ``Texture.mark_unusable``) is refused again on undo and never opened.  ``restore``
applies a snapshot through the nodes' own validated setters.
"""

from __future__ import annotations

from renderer.scene import Camera, Geometry, Texture, Transform, fields_of

__all__ = ["capture", "restore"]

_MAT_FIELDS = ("ambient", "diffuse", "specular", "emission", "shininess", "face")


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
        st["image_state"] = (node._data, node._resolved)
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
    if isinstance(node, Texture):
        _restore_texture(node, f, st["image_state"])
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
        if node.texture is not st["texture"]:
            node.texture = st["texture"]
        if st["texture"] is not None:
            restore(st["texture"], st["texture_state"])
    node.set_fields(**f)


def _restore_texture(tex, fields: dict, image_state) -> None:
    """The fields, then the image bytes and the resolved image exactly as captured (the same
    bytes object, so the resolved image's key matches and nothing is read or decoded again)."""
    data, resolved = image_state
    tex.set_fields(**fields)  # (a new image resets its bytes and what it resolved to)
    tex.restore_image(data, resolved)
