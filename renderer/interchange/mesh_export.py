"""A scene or a subtree as one baked mesh file: OBJ (+ MTL and textures), STL or PLY.

Every geometry drawn below the exported node (hidden subtrees and a Switch's inactive children
are left out, as drawing leaves them out) is written once per path, with its world matrix baked
into the vertices: positions by the matrix, normals by its inverse transpose (renormalised), and
a mirroring matrix (negative determinant) reverses the triangles' winding so the faces still
face out.  What is written is what the renderer draws: ``Geometry.mesh``, with the normals
settings applied (a CSG node's evaluated result, a shape's triangles).

* OBJ: one ``o`` object per drawn geometry (named after it, or after its Transform when it is
  that named Transform's only child, as Blender names OBJ objects after objects, not meshes;
  ``#2`` ... for its further paths),
  ``v``/``vt``/``vn`` and ``f``, ``l`` for lines and ``p`` for points; ``usemtl`` with the
  material in scope (the geometry's own, else the nearest ``Material``, else OpenGL's default,
  as ``renderer.gl.renderlist`` resolves it).  The MTL beside it says, as the OBJ importer
  (``renderer.interchange.mtl``) reads it back: ``Ka``/``Kd``/``Ks``/``Ke``, ``Ns`` = shininess
  x 1000 / 128, ``d`` = the diffuse alpha, ``illum`` 0 where lighting is off (then ``Kd`` is the
  geometry's colour), 1 without a highlight, else 2; ``map_Kd`` names the texture in scope,
  whose picture is written beside the OBJ (as PNG or JPEG: ``gltf_textures.image_bytes``).
  Texture coordinates are OpenGL's (s, t), which is OBJ's convention too.
* STL (binary) and PLY (binary): the triangles only, as one mesh through the writer of
  ``frustum export-mesh`` (``csg_ops.export_mesh``: trimesh, vertices at the same place written
  once); points and lines are left out with a note.

OBJ and MTL split their lines on whitespace: the ``mtllib`` and image file names come from the
OBJ's stem with whitespace and control characters made ``_`` (``my model.obj`` names
``my_model.mtl``), and material and object names are their words joined by ``_`` with control
characters removed (``_token``), so no name can break or add a line.

Each file is written to a temporary file and renamed (``atomic_write_bytes``), the OBJ last.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

from ..scene.state import Material
from .gltf_textures import file_name, image_bytes
from .scope import enter, initial_scope

__all__ = ["MESH_SUFFIXES", "write_mesh", "drawn_instances"]

MESH_SUFFIXES = (".obj", ".stl", ".ply")
_GL_DEFAULT = Material.opengl_default()


_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f]")


def _token(name: str) -> str:
    """``name`` as one OBJ/MTL word: its words joined by ``_``, control characters removed."""
    return _CONTROL.sub("", "_".join(str(name).split()))


def _safe_stem(stem: str) -> str:
    """A file stem with whitespace and control characters made ``_`` (for ``mtllib``)."""
    return re.sub(r"[\s\x00-\x1f\x7f-\x9f]", "_", stem) or "_"


def drawn_instances(scene, node=None, parents: list | None = None) -> list:
    """``(geometry, world matrix, material, texture, state)`` for each path to a drawn geometry
    below ``node`` (default: the root), in drawing order.  ``parents``, when given, gets the
    node above each geometry on its path (None for ``node`` itself)."""
    top = scene.root if node is None else node
    if node is not None and node not in scene:
        raise ValueError(f"cannot export {getattr(node, 'name', node)!r}: it is not in the scene")
    scope, world = initial_scope(scene, top)
    out = []
    stack = [(top, world, scope, None)]
    while stack:
        n, parent_world, sc, up = stack.pop()
        if not n.visible:
            continue
        w = parent_world @ n.local_matrix if hasattr(n, "_slot") else parent_world
        if n.kind == "geometry":
            mat = n.material if n.material is not None else sc[0]
            tex = n.texture if n.texture is not None else sc[1]
            out.append((n, w, mat, tex, sc[2]))
            if parents is not None:
                parents.append(up)
            if getattr(n, "file_kind", None) == "csg":
                continue
        inner = enter(n, sc)
        for c in reversed(n.children_to_draw()):
            stack.append((c, w, inner, n))
    return out


def _baked(mesh, w: np.ndarray):
    """(positions, normals or None, indices) of ``mesh`` moved by ``w``."""
    p = mesh.positions.astype(np.float64) @ w[:3, :3].T + w[:3, 3]
    nrm = None
    if mesh.normals is not None:
        nm = np.linalg.inv(w[:3, :3]).T
        nrm = mesh.normals.astype(np.float64) @ nm.T
        length = np.linalg.norm(nrm, axis=1, keepdims=True)
        nrm = np.divide(nrm, length, out=np.zeros_like(nrm), where=length > 1e-12)
    idx = mesh.indices.astype(np.int64)
    if mesh.mode == "triangles" and np.linalg.det(w[:3, :3]) < 0:
        idx = idx[:, ::-1]
    return p, nrm, idx


def _fmt(a: np.ndarray, prefix: str) -> str:
    if not len(a):
        return ""
    cols = a.shape[1]
    line = prefix + " " + " ".join(["%.9g"] * cols) + "\n"
    return "".join(line % tuple(r) for r in a.tolist())


def _mtl_entry(name: str, mat, geometry, state) -> str:
    m = mat if mat is not None else _GL_DEFAULT
    lit = state["lighting"]
    kd = m.diffuse if lit and not state["color_material"] else geometry.color
    ka = m.ambient if lit and not state["color_material"] else geometry.color
    def three(c):
        return " ".join(f"{v:.6g}" for v in c[:3])

    lines = [f"newmtl {name}", f"Ka {three(ka)}", f"Kd {three(kd)}", f"Ks {three(m.specular)}",
             f"Ke {three(m.emission)}", f"Ns {m.shininess * 1000.0 / 128.0:.6g}", f"d {kd[3]:.6g}"]
    illum = 0 if not lit else (1 if not any(m.specular[:3]) else 2)
    lines.append(f"illum {illum}")
    return "\n".join(lines) + "\n"


def _object_of(geometry, parent):
    """The node an OBJ object is named after: a named Transform whose only child is the
    geometry, else the geometry."""
    if parent is not None and parent.kind == "transform" and parent.name != "Transform" \
            and len(parent.children) == 1:
        return parent
    return geometry


def _write_obj(instances, parents, path: Path, notes: list) -> None:
    from ..scene.fileio import atomic_write_bytes

    stem = _safe_stem(path.stem)
    materials: dict[tuple, str] = {}
    mtl_parts, images, taken, image_of = [], [], set(), {}
    obj = [f"# written by Frustum\nmtllib {stem}.mtl\n"]
    base = {"v": 1, "vt": 1, "vn": 1}
    seen: dict[str, int] = {}
    for (geometry, w, mat, tex, state), parent in zip(instances, parents, strict=True):
        mesh = geometry.mesh
        if mesh.vertex_count == 0 or len(mesh.indices) == 0:
            continue
        key = (mat.id if mat is not None else None, geometry.color if (not state["lighting"] or
               state["color_material"]) else None, tex.id if tex is not None and tex.enabled else None,
               state["lighting"])
        mname = materials.get(key)
        if mname is None:
            mname = materials[key] = _token(f"{mat.name if mat is not None else 'OpenGL default'}"
                                            f"_{len(materials)}")
            entry = _mtl_entry(mname, mat, geometry, state)
            if key[2] is not None and mesh.uvs is not None:
                if tex.id not in image_of:
                    found = image_bytes(tex)
                    if isinstance(found, str):
                        notes.append(f"texture {tex.name!r}: its image is not written ({found})")
                        image_of[tex.id] = None
                    else:
                        fname = file_name(stem, found[0], found[2], taken)
                        images.append((fname, found[1]))
                        image_of[tex.id] = fname
                if image_of[tex.id]:
                    entry += f"map_Kd {image_of[tex.id]}\n"
            mtl_parts.append(entry)
        p, nrm, idx = _baked(mesh, w)
        named = _object_of(geometry, parent)
        count = seen[named.id] = seen.get(named.id, 0) + 1
        label = named.name if count == 1 else f"{named.name}#{count}"
        obj.append(f"o {_token(label) or 'geometry'}\nusemtl {mname}\n")
        obj.append(_fmt(p, "v"))
        uv = mesh.uvs is not None
        if uv:
            obj.append(_fmt(mesh.uvs.astype(np.float64), "vt"))
        if nrm is not None:
            obj.append(_fmt(nrm, "vn"))
        v = idx + base["v"]
        if mesh.mode == "triangles":
            t = idx + base["vt"] if uv else None
            n = idx + base["vn"] if nrm is not None else None
            parts = [v.astype(str)]
            if t is not None or n is not None:
                parts.append(np.char.add("/", t.astype(str)) if t is not None else np.full(v.shape, "/"))
            if n is not None:
                parts.append(np.char.add("/", n.astype(str)))
            corner = parts[0]
            for extra in parts[1:]:
                corner = np.char.add(corner, extra)
            obj.append("".join("f " + " ".join(r) + "\n" for r in corner.tolist()))
        else:
            tag = "l" if mesh.mode == "lines" else "p"
            obj.append("".join(f"{tag} " + " ".join(map(str, r)) + "\n" for r in v.tolist()))
        base["v"] += mesh.vertex_count
        if uv:
            base["vt"] += mesh.vertex_count
        if nrm is not None:
            base["vn"] += mesh.vertex_count
    folder = path.parent
    for fname, data in images:
        atomic_write_bytes(folder / fname, data)
    atomic_write_bytes(folder / f"{stem}.mtl", ("# written by Frustum\n" + "\n".join(mtl_parts)).encode())
    atomic_write_bytes(path, "".join(obj).encode("utf-8"))


def _write_triangles(instances, path: Path, notes: list) -> None:
    """All drawn triangles, baked, as one mesh through ``frustum export-mesh``'s writer
    (``renderer.scene.csg_ops.export_mesh``: shared vertices once, trimesh, atomic)."""
    from ..geometry import MeshData
    from ..scene.csg_ops import export_mesh

    verts, faces, offset, skipped = [], [], 0, 0
    for geometry, w, *_ in instances:
        mesh = geometry.mesh
        if mesh.mode != "triangles":
            skipped += 1
            continue
        p, _n, idx = _baked(mesh, w)
        verts.append(p)
        faces.append(idx + offset)
        offset += len(p)
    if skipped:
        notes.append(f"{skipped} point or line geometr{'y' if skipped == 1 else 'ies'} left out "
                     f"({path.suffix[1:].upper()} holds triangles only)")
    if not faces or not sum(len(f) for f in faces):
        raise ValueError(f"cannot export to {str(path)!r}: nothing drawn there has triangles")
    export_mesh(MeshData(np.concatenate(verts), np.concatenate(faces), name=path.stem), path,
                what="the scene")


def _dropped(top, instances, fmt: str) -> list[str]:
    """Notes on what below ``top`` the mesh format ``fmt`` leaves out: lights and cameras
    (none of the three has them), materials and textures (STL and PLY)."""
    kinds: dict[str, int] = {}
    seen, stack = set(), [top]
    while stack:
        n = stack.pop()
        if n.id in seen:
            continue
        seen.add(n.id)
        kinds[n.kind] = kinds.get(n.kind, 0) + 1
        stack.extend(n.children)
    parts = [f"{k} {what}{'' if k == 1 else 's'}" for what, k in
             (("light", kinds.get("light", 0)), ("camera", kinds.get("camera", 0))) if k]
    notes = []
    if parts:
        verb = "is" if len(parts) == 1 and parts[0].startswith("1 ") else "are"
        notes.append(f"{' and '.join(parts)} {verb} not written ({fmt} has none)")
    if fmt != "OBJ" and any(mat is not None or (tex is not None and tex.enabled)
                            for _g, _w, mat, tex, _s in instances):
        notes.append(f"materials and textures are not written ({fmt} holds triangles only)")
    return notes


def write_mesh(scene, path, *, node=None) -> list[str]:
    """Write what is drawn of ``scene`` (or below ``node``) to ``path`` (.obj, .stl or .ply),
    world transforms baked.

    Returns
    -------
    list of str
        One-line notes (lights, cameras, and for STL/PLY materials and textures, that the
        format has no place for; left-out geometry; images that could not be written).

    Raises
    ------
    ValueError
        One line: another suffix, nothing to write, a node not in the scene, a file that cannot
        be written.
    """
    path = Path(os.fspath(path))
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise ValueError(f"cannot export to {str(path)!r}: a mesh file name ends in "
                         f"{', '.join(MESH_SUFFIXES)}")
    parents: list = []
    instances = drawn_instances(scene, node, parents)
    notes = _dropped(scene.root if node is None else node, instances, suffix[1:].upper())
    if suffix == ".obj":
        if not instances:
            raise ValueError(f"cannot export to {str(path)!r}: nothing is drawn there")
        _write_obj(instances, parents, path, notes)
    else:
        _write_triangles(instances, path, notes)
    return notes
