"""Geometry and the state in scope as glTF meshes and materials, each written once.

A ``MeshData`` becomes one set of accessors, however many nodes draw it.  A glTF mesh is one
Geometry's data plus a material, so a Geometry drawn on several paths is one glTF mesh as long
as the same material is in scope on each (S1: 10,000 transforms over one cube are one mesh);
where a path has another material in scope it gets a second glTF mesh over the *same*
accessors, and so does another Geometry drawing the same ``MeshData``.  The mesh's
``extras.frustum`` is its Geometry's (id, kind, fields: see ``gltf_nodes``).

The material of a primitive is resolved as the renderer resolves it (``renderer.gl.renderlist``):
the geometry's own material, else the nearest ``Material`` in scope, else OpenGL's default; the
geometry's own texture, else the nearest ``Texture``; the ``RenderState`` values merged from the
scene settings down.  Then:

* the colours: ``pbr.material_to_gltf`` (Blinn-Phong to metallic-roughness); with
  ``color_material`` on, or lighting off, the geometry's ``color`` is the base colour (it is what
  OpenGL lights, or shows, then) and vertex colours are written as ``COLOR_0`` (which glTF
  multiplies in, as ``glColor`` per vertex replaces the current colour); lighting off is
  ``KHR_materials_unlit``; vertex colours the renderer does not draw are not written;
* ``blend`` on is ``alphaMode`` BLEND, an alpha test ``gequal``/``greater`` is MASK with
  ``alphaCutoff`` = ``alpha_ref``; culling ``none`` is ``doubleSided`` true (glTF culls back
  faces of every single-sided material, as ``cull back`` does);
* what glTF cannot say is written as the nearest it can, with one note per case naming the
  first geometry it applies to: a blend function other than ``src_alpha``/``one_minus_src_alpha``
  (glTF's BLEND) as BLEND, ``polygon_mode`` line or point as filled triangles, ``cull`` front
  or front_and_back as single-sided (glTF culls back faces only);
* the texture, when enabled and the mesh has texture coordinates, is ``baseColorTexture``, its
  texture matrix ``KHR_texture_transform``.  glTF's v runs down the image, OpenGL's t up it,
  so ``TEXCOORD_0`` is ``(s, 1 - t)``.

Normals are written normalised (the validator refuses non-unit normals; a zero normal becomes
+Z).  Indices are unsigned shorts below 65,535 vertices, else unsigned ints.
"""

from __future__ import annotations

import numpy as np
import pygltflib as g

from ..scene.state import Material
from .gltf_buffers import ELEMENT_ARRAY_BUFFER, BufferBuilder
from .gltf_textures import TextureWriter

__all__ = ["MeshWriter", "UNLIT"]

UNLIT = "KHR_materials_unlit"
_MODES = {"points": g.POINTS, "lines": g.LINES, "triangles": g.TRIANGLES}
_GL_DEFAULT = Material.opengl_default()


def _unit_normals(n: np.ndarray) -> np.ndarray:
    n = n.astype(np.float64)
    length = np.linalg.norm(n, axis=1)
    bad = ~(length > 1e-12)
    n[bad] = (0.0, 0.0, 1.0)
    length[bad] = 1.0
    return (n / length[:, None]).astype(np.float32)


class MeshWriter:
    """Adds meshes and materials to ``doc``, sharing what is already written."""

    def __init__(self, doc: g.GLTF2, buffers: BufferBuilder, textures: TextureWriter, notes: list,
                 used: set):
        self.doc, self.buffers, self.textures, self.notes, self.used = doc, buffers, textures, notes, used
        self._data: dict[int, dict] = {}
        self._colors: dict[int, int] = {}
        self._meshes: dict[tuple, int] = {}
        self._materials: dict[tuple, int] = {}
        self._pbr: dict[str, dict] = {}
        self._said: set[str] = set()

    def _note_once(self, key: str, text: str) -> None:
        if key not in self._said:
            self._said.add(key)
            self.notes.append(text)

    # data ------------------------------------------------------------------------------------
    def _accessors(self, mesh) -> dict | None:
        d = self._data.get(mesh.id)
        if d is not None or mesh.id in self._data:
            return d
        if mesh.vertex_count == 0 or len(mesh.indices) == 0:
            self._data[mesh.id] = None
            return None
        b = self.buffers
        attrs = {"POSITION": b.accessor(mesh.positions, bounds=True)}
        if mesh.normals is not None:
            attrs["NORMAL"] = b.accessor(_unit_normals(mesh.normals))
        if mesh.uvs is not None:
            uv = mesh.uvs.astype(np.float32).copy()
            uv[:, 1] = 1.0 - uv[:, 1]
            attrs["TEXCOORD_0"] = b.accessor(uv)
        tangents = getattr(mesh, "tangents", None)
        if tangents is not None and mesh.normals is not None:
            t = np.asarray(tangents, dtype=np.float32).copy()
            t[:, :3] = _unit_normals(t[:, :3])
            t[:, 3] = np.where(t[:, 3] < 0, -1.0, 1.0)
            attrs["TANGENT"] = b.accessor(t)
        idx = mesh.indices.reshape(-1)
        idx = idx.astype(np.uint16 if mesh.vertex_count < 65535 else np.uint32)
        d = self._data[mesh.id] = {"attributes": attrs, "indices": b.accessor(idx, ELEMENT_ARRAY_BUFFER),
                                   "mode": _MODES[mesh.mode]}
        return d

    def _color_accessor(self, mesh) -> int:
        a = self._colors.get(mesh.id)
        if a is None:
            a = self._colors[mesh.id] = self.buffers.accessor(
                np.clip(mesh.colors, 0.0, 1.0).astype(np.float32))
        return a

    # materials ---------------------------------------------------------------------------------
    def _base(self, mat, lit: bool) -> dict:
        key = mat.id if mat is not None else ""
        d = self._pbr.get(key)
        if d is None:
            from .pbr import material_to_gltf

            d = self._pbr[key] = material_to_gltf(mat if mat is not None else _GL_DEFAULT)
        if lit:  # (what the mapping approximates matters only where the material is lit)
            for n in d[1]:
                self._note_once(n, n)
        return d[0]

    def material(self, geometry, mat, tex, state: dict, colors: bool) -> int:
        """The glTF material index for ``geometry`` drawn with material node ``mat`` (or None),
        texture node ``tex`` (or None) and the resolved ``state``; ``colors``: it draws its
        vertex colours."""
        unlit = not state["lighting"]
        override = None
        if unlit or state["color_material"]:
            override = (1.0, 1.0, 1.0, geometry.color[3]) if colors else tuple(geometry.color)
        tindex, transform = None, None
        if tex is not None and tex.enabled and geometry.mesh.uvs is not None:
            tindex = self.textures.texture(tex)
            if tindex is not None:
                transform = self._texture_transform(tex)
                if tex.env_mode != "modulate":
                    self._note_once("env" + tex.id, f"texture {tex.name!r}: glTF modulates the base "
                                    f"colour by the texture (its {tex.env_mode} environment is not kept)")
                if tex.texgen_s != "off" or tex.texgen_t != "off":
                    self._note_once("gen" + tex.id, f"texture {tex.name!r}: glTF has no texture-"
                                    "coordinate generation (the mesh's own coordinates are written)")
        self._state_notes(geometry, state)
        mode, cutoff = "OPAQUE", None
        if state["blend"]:
            mode = "BLEND"
        elif state["alpha_test"] in ("gequal", "greater"):
            mode, cutoff = "MASK", float(state["alpha_ref"])
        elif state["alpha_test"] != "always":
            self._note_once("alpha" + state["alpha_test"], f"alpha test {state['alpha_test']} has no "
                            "glTF form (written opaque)")
        double = state["cull"] == "none"
        key = (mat.id if mat is not None else None, override, tindex, repr(transform), mode, cutoff,
               double, unlit)
        index = self._materials.get(key)
        if index is not None:
            return index
        base = self._base(mat, not unlit)
        out = {k: v for k, v in base.items() if k not in ("pbrMetallicRoughness", "extensions", "extras")}
        pbr = dict(base.get("pbrMetallicRoughness", {}))
        ext = dict(base.get("extensions", {}))
        extras = {"frustum": dict(base.get("extras", {}).get("frustum", {}))}
        if mat is not None:
            extras["frustum"]["id"] = mat.id
        else:
            extras["frustum"]["default"] = True  # OpenGL's default material: no node in scope
        if override is not None:
            pbr["baseColorFactor"] = [float(v) for v in np.clip(override, 0.0, 1.0)]
        if tindex is not None:
            info = {"index": tindex}
            if transform is not None:
                from .texmatrix import EXTENSION

                info["extensions"] = {EXTENSION: transform}
                self.used.add(EXTENSION)
            pbr["baseColorTexture"] = info
        if unlit:
            ext = {UNLIT: {}}  # (the specular and emissive extensions mean nothing unlit)
        for name in ext:
            self.used.add(name)
        out.update(name=mat.name if mat is not None else "OpenGL default", pbrMetallicRoughness=pbr,
                   alphaMode=mode, doubleSided=double, extras=extras)
        if cutoff is not None:
            out["alphaCutoff"] = cutoff
        if ext:
            out["extensions"] = ext
        self.doc.materials.append(out)
        index = self._materials[key] = len(self.doc.materials) - 1
        return index

    def _state_notes(self, geometry, state: dict) -> None:
        """Notes on the render state glTF's material cannot carry (one per distinct case)."""
        name = geometry.name
        func = (state["blend_src"], state["blend_dst"])
        if state["blend"] and func != ("src_alpha", "one_minus_src_alpha"):
            self._note_once(f"blend{func}", f"geometry {name!r}: blend function {func[0]}/"
                            f"{func[1]} is written as glTF's alpha BLEND (src_alpha/"
                            "one_minus_src_alpha)")
        if geometry.mesh.mode == "triangles" and state["polygon_mode"] != "fill":
            self._note_once("poly" + state["polygon_mode"], f"geometry {name!r}: polygon mode "
                            f"{state['polygon_mode']} is written as filled triangles (glTF has "
                            "no polygon mode)")
        if state["cull"] in ("front", "front_and_back"):
            self._note_once("cull" + state["cull"], f"geometry {name!r}: cull {state['cull']} is "
                            "written single-sided (glTF can only cull back faces)")

    def _texture_transform(self, tex):
        from .texmatrix import texture_transform_to_gltf

        if tex.animated:
            self._note_once("anim" + tex.id, f"texture {tex.name!r}: its scroll and spin are not "
                            "animated in glTF (the matrix at time 0 is written)")
        out, note = texture_transform_to_gltf(tex.texture_matrix)
        if note:
            self._note_once("tm" + tex.id, f"texture {tex.name!r}: {note}")
        return out

    # meshes -------------------------------------------------------------------------------------
    def mesh(self, geometry, mat, tex, state: dict, frustum: dict | None = None) -> int | None:
        """The glTF mesh index for ``geometry`` with this state in scope (None: nothing to draw);
        ``frustum`` (the geometry's ``extras.frustum``) goes on the mesh, so a geometry merged
        into its Transform's glTF node keeps its id and fields."""
        try:
            mesh = geometry.mesh
        except ValueError as exc:
            self._note_once("mesh" + geometry.id, f"geometry {geometry.name!r}: not written ({exc})")
            return None
        data = self._accessors(mesh)
        if data is None:
            return None
        colors = mesh.colors is not None and (not state["lighting"] or state["color_material"])
        material = self.material(geometry, mat, tex, state, colors)
        key = (geometry.id, mesh.id, material, colors)
        index = self._meshes.get(key)
        if index is None:
            attrs = dict(data["attributes"])
            if colors:
                attrs["COLOR_0"] = self._color_accessor(mesh)
            prim = g.Primitive(attributes=g.Attributes(**attrs), indices=data["indices"],
                               mode=data["mode"], material=material)
            self.doc.meshes.append(g.Mesh(primitives=[prim], name=geometry.name,
                                          extras={"frustum": frustum} if frustum else {}))
            index = self._meshes[key] = len(self.doc.meshes) - 1
        return index
