"""Frustum's own round trip: ``extras.frustum`` in a glTF that Frustum wrote.

Only when ``asset.generator`` starts with "Frustum" (``is_frustum_file``).  The writer
(``gltf_write``, ``gltf_nodes``) puts ``{"id", "kind", "fields"}`` on every glTF node, the
fields being the scene file's values that differ from the defaults and that the glTF part does
not say exactly.  Each such node is rebuilt as that Frustum node, with that id and the glTF
node's name:

* ``transform``: the glTF node's TRS (components) or ``matrix`` (matrix mode, unless the fields
  hold components), the fields on top, the Euler angles computed in the ``rotation_order`` the
  fields name; a Transform the writer split into two nodes (its only child marked
  ``{"kind": "split", "of": its id}``: a shear, a projective matrix ...) or wrote without its
  projective row (``matrix`` in its fields) is made from its fields alone, as one Transform, and
  the inner node's children and mesh are its own (``children``);
* ``geometry`` (and ``csg``, ``shape``, whose drawn mesh is written): on the glTF node itself,
  or on the *mesh* of a Transform's node when the Transform's only child was a geometry (the
  writer merges the two): the named primitive with its ``params``, else the mesh, its fields,
  its own material (``material``: the Material's fields; absent, no own material: the one in
  scope comes from the Material node) and own texture
  (``texture``: its fields, the image from glTF texture ``texture_index``); a ``csg`` is made
  again, with its operands, from ``operands`` (the scene file's nodes of its subtree);
* ``texture``: its fields, the image from glTF texture ``texture``;
* ``camera``: its fields; one placed by a matrix takes the glTF node's matrix as its pose;
* ``light``: its fields exactly, where it is in the hierarchy (Frustum's scoping), not moved to
  the import root as a glTF light is;
* every other kind (group, switch, material, render_state, spin, keyframes ...): made from its
  fields as the scene file makes it.

Several glTF nodes with one id are the copies of a shared node: they become that one node again
(``reused``), its children taken from the first copy.  The glTF scene's ``extras.frustum``
holds the exported node's id (``root``: the scene's root group is unwrapped, its children are
the import root's), the scene ``settings`` and the ``active_camera`` (made the first camera).
Extras that cannot be used (an unknown kind, a bad field) fall back to the general glTF rules
with a warning: the glTF itself is still valid.
"""

from __future__ import annotations

from ..scene.fields import fields_of
from ..scene.geometry import Geometry
from ..scene.node import new_id
from ..scene.serialize import KINDS, SceneFormatError, _make_node
from ..scene.state import STATE_FIELDS, Material
from ..scene.subtree import subtree_from_dict
from ..scene.texture import Texture
from .gltf_materials import frustum_extras
from .gltf_transforms import local_matrix, transform_values

__all__ = ["is_frustum_file", "FrustumNodes"]

_COMPONENTS = ("translation", "rotation", "rotation_order", "scale", "shear", "order")
_GEOMETRY_KINDS = ("geometry", "csg", "shape")


def is_frustum_file(src) -> bool:
    gen = getattr(src.gltf.asset, "generator", None)
    return isinstance(gen, str) and gen.startswith("Frustum")


def _clean(fields: dict) -> dict:
    return {k: v for k, v in fields.items() if k not in ("id", "kind", "children", "name")}


class FrustumNodes:
    """Builds the nodes of a Frustum-written glTF for a ``gltf_read`` reader."""

    def __init__(self, reader):
        self.reader = reader
        self.src = reader.src
        self.by_id: dict[str, object] = {}
        self._reused: set[int] = set()
        self._splits = self._find_splits()
        self._inner = set(self._splits.values())

    def _find_splits(self) -> dict[int, int]:
        """``{outer: inner}`` for the nodes the writer split in two (``gltf_placement``): the
        inner one marked ``{"kind": "split", "of": ID}``, the only child of the node with ID."""
        nodes = self.src.gltf.nodes or []
        out = {}
        for p, gnode in enumerate(nodes):
            kids = gnode.children or []
            if len(kids) != 1 or not isinstance(kids[0], int) or not 0 <= kids[0] < len(nodes):
                continue
            fx = frustum_extras(nodes[kids[0]].extras)
            if fx.get("kind") == "split" and isinstance(fx.get("of"), str) and \
                    frustum_extras(gnode.extras).get("id") == fx["of"]:
                out[p] = kids[0]
        return out

    def is_split(self, i: int) -> bool:
        """True when ``nodes[i]`` is the inner half of a split node: its children and mesh are
        the outer node's (``children``), it makes no node of its own."""
        return i in self._inner

    def children(self, i: int, built: dict, extras: dict) -> list:
        """The built children of ``nodes[i]``, a split node's inner half replaced by what is
        below it (its children, then its mesh)."""
        out = []
        for c in self.src.gltf.nodes[i].children or []:
            if c in self._inner:
                out.extend(built[k] for k in self.src.gltf.nodes[c].children or [])
                out.extend(extras[c])
            else:
                out.append(built[c])
        return out + extras[i]

    def _placement(self, i: int):
        """The local matrix of ``nodes[i]``, times its inner half's when it was split."""
        m = local_matrix(self.src, i)
        inner = self._splits.get(i)
        return m if inner is None else m @ local_matrix(self.src, inner)

    def reused(self, i: int) -> bool:
        """True when ``nodes[i]`` is a further copy of a node already built."""
        return i in self._reused

    def _warn(self, where: str, exc: Exception) -> None:
        self.reader.warnings.append(f"{self.src.name}: {where}.extras.frustum: "
                                    f"{' '.join(str(exc).split())}; imported as glTF")

    def node(self, i: int):
        """``(node, extra children, None)`` for ``nodes[i]``, or None for the general rules
        (then also for the inner half of a split ``nodes[i]``: the general rules nest two
        Transforms)."""
        made = self._node(i)
        if made is None and i in self._splits:
            self._inner.discard(self._splits.pop(i))
        return made

    def _node(self, i: int):
        gnode = self.src.gltf.nodes[i]
        fx = frustum_extras(gnode.extras)
        if i in self._inner:  # (its mesh goes to the outer node, see children)
            return None, [self._merged(gnode.mesh)] if gnode.mesh is not None else [], None
        nid, kind = fx.get("id"), fx.get("kind")
        if kind == "split":  # (not below the node it is half of)
            return None
        if not isinstance(nid, str) or not nid or not isinstance(kind, str):
            return None
        if nid in self.by_id:
            self._reused.add(i)
            return self.by_id[nid], [], None
        name = gnode.name or f"node {i}"
        fields = fx.get("fields") or {}
        try:
            if not isinstance(fields, dict):
                raise ValueError("'fields' is not an object")
            if kind in _GEOMETRY_KINDS:
                node = self._geometry(fx, name, gnode.mesh)
            else:
                node = self._other(i, name, nid, kind, fx, _clean(fields))
        except ValueError as exc:
            self._warn(f"nodes[{i}]", exc)
            return None
        if node is None:
            return None
        self.by_id[nid] = node
        extras = []
        if gnode.mesh is not None and kind not in _GEOMETRY_KINDS:
            extras.append(self._merged(gnode.mesh))
        return node, extras, None

    def _merged(self, m: int):
        """The geometry a Transform's glTF node carries as its mesh (its extras on the mesh)."""
        mesh = self.src.gltf.meshes[m]
        fx = frustum_extras(mesh.extras)
        if fx.get("kind") in _GEOMETRY_KINDS and isinstance(fx.get("id"), str):
            got = self.by_id.get(fx["id"])
            if got is not None:
                return got
            try:
                geo = self._geometry(fx, mesh.name or f"mesh {m}", m)
            except ValueError as exc:
                self._warn(f"meshes[{m}]", exc)
                geo = None
            if geo is not None:
                self.by_id[fx["id"]] = geo
                return geo
        return self.reader.mesh_node(m)

    # kinds ------------------------------------------------------------------------------------
    def _other(self, i: int, name: str, nid: str, kind: str, fx: dict, fields: dict):
        if kind not in KINDS:
            raise ValueError(f"kind {kind!r} cannot be rebuilt from a glTF node")
        if kind == "texture":
            tex = Texture.from_values(nid, {"name": name, **fields})
            t = fx.get("texture")
            if t is not None:
                self.src.index(t, "textures", f"nodes[{i}].extras.frustum.texture")
                self.reader.mats.set_image(tex, t, rename=False)  # (the node's own name)
            return tex
        d = {**fields, "id": nid, "kind": kind, "name": name}
        if kind == "transform" and (i in self._splits or "matrix" in fields):
            # (split, or projective: the fields say it all, the glTF nodes only nearly)
            if not any(k in fields for k in (*_COMPONENTS, "matrix")):
                d.update(mode="matrix", matrix=self._placement(i).reshape(-1).tolist())
        elif kind == "transform":
            values, raw = transform_values(self.src, i, fields.get("rotation_order"))
            if raw is not None and not any(k in fields for k in _COMPONENTS):
                d.update(mode="matrix", matrix=raw.reshape(-1).tolist())
            elif raw is None:
                d = {**{k: list(v) if isinstance(v, tuple) else v for k, v in values.items()}, **d}
        elif kind == "camera" and fields.get("placement") == "matrix":
            d["pose"] = self._placement(i).reshape(-1).tolist()
        node = _make_node(d, f"nodes[{i}]", self.src.folder)
        if kind == "camera":
            self.reader.cameras.append(node)
        elif kind == "light":
            self.reader.lights.append(node)
        return node

    def _geometry(self, fx: dict, name: str, m):
        fields = _clean(fx.get("fields") or {})
        nid, kind = fx["id"], fx["kind"]
        prim = fx.get("primitive")
        if kind == "csg" and isinstance(fx.get("operands"), dict):
            try:  # the CSG node and its operands, as the writer put them (a scene file's nodes)
                csg = subtree_from_dict(fx["operands"], self.src.folder, "extras.frustum.operands")
            except SceneFormatError as exc:
                raise ValueError(str(exc)) from None
            if csg.id != nid or getattr(csg, "file_kind", None) != "csg":
                raise ValueError("'operands' does not hold this CSG node")
            csg.name = name
            return csg
        if kind == "shape":
            try:
                return self._dressed(_make_node({**fields, "id": nid, "kind": "shape", "name": name},
                                                "shape", self.src.folder), fx, m)
            except ValueError:
                pass  # (a shape the file cannot rebuild: its drawn mesh, as a geometry)
        if kind != "geometry":
            known = fields_of(Geometry)
            fields = {k: v for k, v in fields.items() if k in known}
        values = {"name": name, **fields}
        if isinstance(prim, str):
            params = fx.get("params") or {}
            if not isinstance(params, dict):
                raise ValueError("'params' is not an object")
            geo = Geometry.from_values(nid, values, primitive=prim, params=params)
        else:
            if m is None or len(self.src.gltf.meshes[m].primitives) != 1:
                return None
            pm = self.reader.prims[(m, 0)]
            geo = Geometry.from_values(nid, values, mesh=pm.mesh)
        return self._dressed(geo, fx, m)

    def _dressed(self, geo, fx: dict, m):
        """``geo`` with its own material and texture from ``fx``."""
        own = fx.get("material")
        if own is not None:
            if not isinstance(own, dict):
                raise ValueError("'material' is not an object")
            named = None
            if m is not None:
                i = self.src.gltf.meshes[m].primitives[0].material
                named = self.src.gltf.materials[i].name if i is not None else None
            geo.material = Material.from_values(
                new_id(), {"name": named or f"{geo.name} material", **_clean(own)})
        tf = fx.get("texture")
        if tf is not None:
            if not isinstance(tf, dict):
                raise ValueError("'texture' is not an object")
            tex = Texture.from_values(new_id(), {"name": f"{geo.name} texture", **_clean(tf)})
            t = fx.get("texture_index")
            if t is not None:
                self.src.index(t, "textures", "extras.frustum.texture_index")
                self.reader.mats.set_image(tex, t)
            geo.texture = tex
        return geo

    # the glTF scene's extras ------------------------------------------------------------------
    def _scene_fx(self) -> dict:
        gltf = self.src.gltf
        if not gltf.scenes:
            return {}
        s = gltf.scene if isinstance(gltf.scene, int) and 0 <= gltf.scene < len(gltf.scenes) else 0
        return frustum_extras(gltf.scenes[s].extras)

    def unwrap(self, roots, tops: list) -> list:
        """The import root's children: the exported root group's children when the file holds
        a whole scene (its root a group), else the scene's root nodes."""
        fx = self._scene_fx()
        if len(tops) == 1 and fx.get("root") == getattr(tops[0], "id", None) and \
                tops[0].kind == "group":
            top = tops[0]
            kids = list(top.children)
            for k in kids:
                top.remove_child(k)
            return kids
        return tops

    def scene_extras(self, cameras: list) -> tuple[list, dict]:
        """``(cameras with the active one first, the scene settings)``."""
        fx = self._scene_fx()
        active = fx.get("active_camera")
        first = [c for c in cameras if c.id == active]
        cameras = first + [c for c in cameras if c.id != active]
        settings = fx.get("settings") or {}
        if not isinstance(settings, dict):
            settings = {}
        good = {}
        for k, v in settings.items():
            if k not in STATE_FIELDS:
                self.reader.warnings.append(f"{self.src.name}: scenes.extras.frustum.settings: "
                                            f"{k!r} is not a setting (left out)")
                continue
            try:
                good[k] = STATE_FIELDS[k][1](v, k)
            except ValueError as exc:
                self.reader.warnings.append(f"{self.src.name}: scenes.extras.frustum.settings: "
                                            f"{' '.join(str(exc).split())} (left out)")
        return cameras, good
