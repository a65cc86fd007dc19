"""Frustum's own round trip: ``extras.frustum`` in a glTF that Frustum wrote.

Only when ``asset.generator`` starts with "Frustum" (``is_frustum_file``).  A glTF node whose
``extras.frustum`` is ``{"id": ID, "kind": KIND, "fields": {...}}`` is rebuilt as that Frustum
node, with that id, the glTF node's name and the fields (the scene file's field values, only
those the glTF part does not say exactly):

* ``transform``: the glTF node's TRS or matrix, with the fields on top (an Euler order, a
  composition order, a shear);
* ``geometry``: the node's mesh (one primitive) as the Geometry itself, its fields, its own
  material: the node's ``extras.frustum.material`` when present (an object, or null for none),
  else the primitive's material (whose ``extras.frustum.material`` gives the exact fields), and
  the base colour texture as its own texture (null ``extras.frustum.texture``: none);
* ``camera``: its fields exactly; a camera placed by a matrix takes the glTF node's matrix as
  its pose;
* ``light``: its fields exactly, left where it is in the hierarchy (Frustum's scoping), not
  moved to the import root as a glTF light is;
* any other kind (group, material, render_state, texture, switch, spin, keyframes ...): made
  from its fields as the scene file makes it; the glTF node's children are its children.

Several glTF nodes with one id are the copies of a shared node (a glTF node has one parent):
they become that one node again (``reused``), whose children come from the first copy.  A
node whose extras cannot be used (an unknown kind, a bad field) is imported by the general
rules, with a warning: the glTF itself is still valid.
"""

from __future__ import annotations

from ..scene.geometry import Geometry
from ..scene.node import new_id
from ..scene.serialize import KINDS, _make_node
from ..scene.state import Material
from .gltf_materials import frustum_extras
from .gltf_nodes import local_matrix, transform_values

__all__ = ["is_frustum_file", "FrustumNodes"]


def is_frustum_file(src) -> bool:
    gen = getattr(src.gltf.asset, "generator", None)
    return isinstance(gen, str) and gen.startswith("Frustum")


class FrustumNodes:
    """Builds the nodes of a Frustum-written glTF for a ``gltf_read`` reader."""

    def __init__(self, reader):
        self.reader = reader
        self.src = reader.src
        self.by_id: dict[str, object] = {}
        self._reused: set[int] = set()

    def reused(self, i: int) -> bool:
        """True when ``nodes[i]`` is a further copy of a node already built."""
        return i in self._reused

    def node(self, i: int, name: str, world):
        """``(node, takes_mesh)`` for ``nodes[i]``, or None to use the general rules."""
        gnode = self.src.gltf.nodes[i]
        fx = frustum_extras(gnode.extras)
        nid, kind, fields = fx.get("id"), fx.get("kind"), fx.get("fields") or {}
        if not isinstance(nid, str) or not nid or not isinstance(kind, str) or \
                not isinstance(fields, dict):
            return None
        if nid in self.by_id:
            self._reused.add(i)
            return self.by_id[nid], True
        try:
            if kind == "geometry":
                node = self._geometry(i, name, fx, fields)
                if node is None:
                    return None
                takes = True
            else:
                node = self._generic(i, name, nid, kind, fields)
                takes = False
        except ValueError as exc:
            self.reader.warnings.append(f"{self.src.name}: nodes[{i}].extras.frustum: "
                                        f"{' '.join(str(exc).split())}; imported as glTF")
            return None
        if kind == "camera":
            self.reader.cameras.append(node)
        elif kind == "light":
            self.reader.lights.append(node)
        self.by_id[nid] = node
        return node, takes

    def _generic(self, i: int, name: str, nid: str, kind: str, fields: dict):
        if kind not in KINDS or kind in ("geometry", "csg", "shape"):
            raise ValueError(f"kind {kind!r} cannot be rebuilt from a glTF node")
        d = {k: v for k, v in fields.items() if k not in ("id", "kind", "children")}
        d.update(id=nid, kind=kind, name=name)
        if kind == "transform":
            values, raw = transform_values(self.src, i, fields.get("rotation_order"))
            if raw is not None and fields.get("mode", "matrix") == "matrix":
                d.update(mode="matrix", matrix=raw.reshape(-1).tolist())
            else:
                d = {**{k: list(v) if isinstance(v, tuple) else v for k, v in values.items()
                        if k != "mode"}, **d}
                if raw is not None:  # components in the fields, a matrix in the glTF node
                    d.setdefault("mode", "components")
        elif kind == "camera" and fields.get("placement") == "matrix":
            d["pose"] = local_matrix(self.src, i).reshape(-1).tolist()
        return _make_node(d, f"nodes[{i}]", self.src.folder)

    def _geometry(self, i: int, name: str, fx: dict, fields: dict):
        gnode = self.src.gltf.nodes[i]
        m = gnode.mesh
        if m is None or len(self.src.gltf.meshes[m].primitives or []) != 1:
            return None
        pm = self.reader.prims[(m, 0)]
        values = {k: v for k, v in fields.items() if k not in ("id", "kind", "children")}
        values["name"] = name
        geo = Geometry.from_values(fx["id"], values, skip=("material", "texture"), mesh=pm.mesh)
        prim = self.src.gltf.meshes[m].primitives[0]
        mat, tex = self.reader.mats.for_primitive(prim.material, f"meshes[{m}].primitives[0]")
        if "material" in fx:
            own = fx["material"]
            if own is None:
                mat = None
            elif isinstance(own, dict):
                mat = Material.from_values(new_id(), {"name": f"{name} material", **own},
                                           skip=("id", "kind"))
            else:
                raise ValueError("'material' must be an object or null")
        if "texture" in fx and fx["texture"] is None:
            tex = None
        if mat is not None:
            geo.material = mat
        if tex is not None:
            geo.texture = tex
        if not pm.has_normals and pm.mesh.mode == "triangles" and "normals" not in fields:
            geo.normals = "face"
        return geo
