"""The Frustum scene graph as glTF nodes, with ``extras.frustum`` saying what glTF cannot.

Every Frustum node on every path below the exported node becomes one glTF node (glTF nodes have
one parent, so a node with several parents is written once per path, with the same id); its
children are the glTF nodes of its children, in order.  What each kind puts on its glTF node:

* ``Transform``, ``Spin``, ``Keyframes``, ``Redisplay``: their local matrix (an animator's at the
  scene's current time), as ``translation``/``rotation``/``scale`` when the matrix is exactly a
  TRS, else (a shear, a scale under a rotation in another order, a projective matrix: glTF has
  no node for them) *split* into that node, with ``T U S`` of the SVD, and one node below it with
  the rotation ``V^T``, marked ``extras.frustum = {"kind": "split", "of": ID}``, which takes the
  node's children, mesh, camera and light (``gltf_placement``; a projective row is left out, with
  a note).  One whose only child is a geometry (with no
  children of its own: any node may have them) carries that geometry's mesh itself, as Blender
  writes an object (the general import rule makes such a node a Transform with the mesh's
  Geometry below it, so the structure comes back); the geometry's ``extras.frustum`` is then on
  the glTF mesh.  This halves the nodes of a scene of
  placed objects (S1: 10,000 instead of 20,000, which keeps its file under 2 MB);
* ``Camera``: its pose and a glTF camera (``cameras.camera_to_gltf``); a node below it (a
  head-light) is below it in glTF too, so it moves with it;
* ``Light``: the ``KHR_lights_punctual`` light and the matrix that places it
  (``punctual.light_to_gltf``); a disabled light is written without the extension (glTF lights
  are always on);
* ``Geometry`` (also ``Shape`` and ``CSG``, whose mesh is what is drawn): the glTF mesh of its
  mesh with the material in scope on that path (``gltf_meshes``); a CSG's operands are not
  glTF nodes (they are not drawn): its ``extras.frustum.operands`` is the CSG and its operand
  subtree as a scene file's ``nodes`` and ``root`` (``renderer.scene.serialize``), from which
  Frustum's reader makes the CSG node again;
* everything else (``Group``, ``Switch``, ``Material``, ``RenderState``, ``Texture``) has no glTF
  meaning: a glTF node without mesh whose children are its children.

``extras.frustum`` on each of them is ``{"id", "kind", "fields"}``: the node's field values as the
scene file writes them, only those that differ from the field's default and only where the glTF
part does not say them exactly (a Transform with only a translation carries no fields; one
that is a TRS carries its components where the TRS does not say them: Euler angles, rotation
order; a split one carries all its fields, with ``mode`` and ``matrix`` in mode "matrix", from
which Frustum's reader rebuilds it exactly as one Transform).  A
geometry adds ``primitive`` and ``params`` (a named primitive), and its own material's and own
texture's fields (``material``, ``texture``, with the glTF texture index ``texture_index``); a
``Texture`` node adds its glTF texture index (``texture``) and leaves out the image file name
when the image is in the glTF (the importer takes it from there).  Hidden nodes are written (as
Blender writes hidden objects) with ``"visible": false`` in their fields.
"""

from __future__ import annotations

from ..scene.fields import fields_of
from ..scene.serialize import FORMAT, VERSION, _field_values, _node_dict
from ..scene.texture import BUILTIN_PREFIX
from ..scene.transform import Transform, _Posed
from .gltf_placement import Split, place_all
from .scope import enter, initial_scope

__all__ = ["NodeWriter"]

_IMAGE_FIELDS = ("image", "embed")


def _non_default(node, values: dict) -> dict:
    table = fields_of(type(node))
    out = {}
    for k, v in values.items():
        f = table.get(k)
        d = f.default if f is not None else None
        if f is not None and (list(d) if type(d) is tuple else d) == v:
            continue
        out[k] = v
    if not node.visible:
        out["visible"] = False
    return out


class NodeWriter:
    """Writes the glTF nodes for a subtree; ``meshes``/``textures`` write the shared parts."""

    def __init__(self, doc, meshes, textures, notes: list, used: set, scene):
        self.doc, self.meshes, self.textures, self.notes, self.used = doc, meshes, textures, notes, used
        self.scene = scene
        self.nodes: list = doc.nodes
        self._extras: dict[str, dict] = {}
        self._lights: dict[str, int | None] = {}
        self._cameras: dict[str, int] = {}
        self.light_list: list[dict] = []
        self.animated: list = []  # (glTF node index, Spin or Keyframes): see gltf_animation

    # nodes --------------------------------------------------------------------------------------
    def write(self, top) -> int:
        """Write ``top`` and everything below it; returns the glTF index of ``top``."""
        first = len(self.nodes)
        self._placed: list = []  # (node dict, matrix, Frustum node), placed in one pass
        stack = [(top, None, initial_scope(self.scene, top)[0])]
        while stack:
            node, parent, scope = stack.pop()
            index = len(self.nodes)
            d, merged = self._node(node, scope)
            self.nodes.append(d)
            if node.kind in ("spin", "keyframes"):
                self.animated.append((index, node))
            if parent is not None:
                self.nodes[parent].setdefault("children", []).append(index)
            if merged or getattr(node, "file_kind", None) == "csg":
                continue  # (a CSG's operands are not drawn: its mesh is)
            inner = enter(node, scope)
            for child in reversed(node.children):
                stack.append((child, index, inner))
        placed = self._placed
        split = set()
        for (d, _m, node), parts in zip(placed, place_all([(d, m) for d, m, _ in placed]), strict=True):
            tr = node if isinstance(node, Transform) else None
            if isinstance(parts, Split):
                split.add(id(d))
                self._split(d, node, parts)
                if tr is not None:
                    self._whole_fields(tr, d["extras"]["frustum"])
            elif tr is not None:
                self._transform_fields(tr, d["extras"]["frustum"], parts)
        for index, node in [a for a in self.animated if id(self.nodes[a[0]]) in split]:
            self.animated.remove((index, node))  # (a glTF animation would replace its T U S)
            self.notes.append(f"{node.kind} {node.name!r}: its matrix is not a TRS, so it is not "
                              "animated")
        return first

    def _split(self, d: dict, node, split: Split) -> None:
        """The node below ``d`` with the rotation ``split.inner`` (see ``gltf_placement``): it
        takes ``d``'s children, mesh, camera and light, so they are placed by the whole matrix;
        a projective matrix is said in a note."""
        if split.projective:
            self.notes.append(f"{type(node).__name__} {node.name!r}: its projective matrix has no "
                              "glTF form; written without its projective row")
        if split.inner is None:
            return
        inner = {"name": f"{d['name']} (rotation)", "rotation": split.inner}
        for k in ("camera", "mesh", "extensions", "children"):
            if k in d:
                inner[k] = d.pop(k)
        inner["extras"] = {"frustum": {"kind": "split", "of": node.id}}
        d["children"] = [len(self.nodes)]
        self.nodes.append(inner)

    def _geometry_mesh(self, node, scope):
        mat = node.material if node.material is not None else scope[0]
        tex = node.texture if node.texture is not None else scope[1]
        return self.meshes.mesh(node, mat, tex, scope[2], self._frustum(node))

    def _node(self, node, scope) -> tuple[dict, bool]:
        """The glTF node dict for ``node``, and whether its only child (a geometry) was merged
        into it as its mesh."""
        d = {"name": node.name}
        frustum = self._frustum(node)
        kind = node.kind
        merged = False
        if kind == "geometry":
            mesh = self._geometry_mesh(node, scope)
            if mesh is not None:
                d["mesh"] = mesh
        elif kind == "camera":
            self._placed.append((d, node.pose, node))
            d["camera"] = self._camera(node)
        elif kind == "light":
            light, m = self._light(node)
            self._placed.append((d, m, node))
            if light is not None:
                d["extensions"] = {"KHR_lights_punctual": {"light": light}}
            if node.children:
                self.notes.append(f"light {node.name!r}: its children are placed by the light's "
                                  "node in glTF (Frustum does not move them)")
        elif isinstance(node, _Posed):
            is_transform = isinstance(node, Transform)
            if is_transform:
                frustum = dict(frustum)  # (its fields depend on how its matrix is written)
            self._placed.append((d, node.local_matrix, node))
            kids = node.children
            if len(kids) == 1 and kids[0].kind == "geometry" and not kids[0].children:
                mesh = self._geometry_mesh(kids[0], enter(node, scope))
                if mesh is not None:
                    d["mesh"] = mesh
                    merged = True
        d["extras"] = {"frustum": frustum}
        return d, merged

    # extras --------------------------------------------------------------------------------------
    def _frustum(self, node) -> dict:
        cached = self._extras.get(node.id)
        if cached is not None:
            return cached
        kind = getattr(node, "file_kind", node.kind)
        out = {"id": node.id, "kind": kind}
        if node.kind == "render_state":
            fields = {k: (list(v) if type(v) is tuple else v) for k, v in node.overrides().items()}
            if not node.visible:
                fields["visible"] = False
        elif isinstance(node, Transform):
            fields = {}  # (see _transform_fields: it depends on how the matrix was written)
        else:
            fields = _non_default(node, _field_values(node))
        if node.kind == "texture":
            out["texture"] = self.textures.texture(node)
            if out["texture"] is not None and not node.image.startswith(BUILTIN_PREFIX):
                fields = {k: v for k, v in fields.items() if k not in _IMAGE_FIELDS}
        if node.kind == "geometry":
            if getattr(node, "primitive", None) is not None and kind == "geometry":
                out["primitive"] = node.primitive
                if node.params:
                    out["params"] = node.params
            if node.material is not None:
                out["material"] = _non_default(node.material, _field_values(node.material))
            if node.texture is not None:
                tex = node.texture
                index = self.textures.texture(tex)
                tf = _non_default(tex, _field_values(tex))
                if index is not None and not tex.image.startswith(BUILTIN_PREFIX):
                    tf = {k: v for k, v in tf.items() if k not in _IMAGE_FIELDS}
                out["texture"] = tf
                out["texture_index"] = index
        if kind == "csg":  # the operands, which glTF does not draw, in the scene file's form
            out["operands"] = {"format": FORMAT, "version": VERSION, "root": node.id,
                               "nodes": [_node_dict(n, None) for n in node.walk()]}
        if fields:
            out["fields"] = fields
        self._extras[node.id] = out
        return out

    @staticmethod
    def _transform_fields(node, frustum: dict, parts) -> None:
        """Put into ``frustum`` the fields of Transform ``node`` its glTF placement does not say:
        none in matrix mode (a glTF ``matrix`` imports as a matrix, a TRS as components that
        give the same matrix); the components other than an exact translation and scale."""
        own = node.__dict__
        fields = {}
        if own.get("_f_mode", "components") != "matrix":
            fields = _non_default(node, _field_values(node, skip=("mode",)))
            t, _r, s = parts if parts is not None else (None, None, None)
            if "translation" in fields and fields["translation"] == t:
                del fields["translation"]
            if "scale" in fields and fields["scale"] == s:
                del fields["scale"]
        if not node.visible:
            fields["visible"] = False
        if fields:
            frustum["fields"] = fields

    @staticmethod
    def _whole_fields(node, frustum: dict) -> None:
        """Put into ``frustum`` all the fields of Transform ``node`` that differ from the
        defaults, and its matrix in matrix mode: its glTF nodes (split, or without a projective
        row) do not say them exactly, and Frustum's reader rebuilds it from these alone."""
        fields = _non_default(node, _field_values(node))
        if fields.get("mode") == "matrix":
            fields["matrix"] = node.matrix.reshape(-1).tolist()
        frustum["fields"] = fields

    # cameras and lights ------------------------------------------------------------------------
    def _camera(self, cam) -> int:
        index = self._cameras.get(cam.id)
        if index is None:
            from .cameras import camera_to_gltf

            d, _pose, notes = camera_to_gltf(cam, cam.aspect)
            self.notes.extend(notes)
            self.doc.cameras.append(d)
            index = self._cameras[cam.id] = len(self.doc.cameras) - 1
        return index

    def _light(self, light):
        from .punctual import light_to_gltf

        d, m, notes = light_to_gltf(light)
        if light.id not in self._lights:
            self.notes.extend(notes)
            if light.enabled and light.light_kind != "ambient":
                self.light_list.append(d)
                self._lights[light.id] = len(self.light_list) - 1
                self.used.add("KHR_lights_punctual")
            else:
                why = "disabled" if not light.enabled else "an ambient light"
                self.notes.append(f"light {light.name!r}: {why}, written without a glTF light")
                self._lights[light.id] = None
        return self._lights[light.id], m
