"""OBJ/MTL import as a subtree: one ``Geometry`` per object or group, one ``Material`` per
MTL material, shared by every part that uses it.

The subtree (``read_obj``)::

    <file stem>                 Group (the import root)
      <material>                Material, one per MTL material used (mtl.py has the mapping)
        [<material> blend]      RenderState, when the material is translucent or unlit
          [<material> texture]  Texture (map_Kd), over the parts that have texture coordinates
            <object or group>   Geometry, one per o/g part using that material
      <object or group>         Geometry, parts with no usemtl (OpenGL's default material)

As Blender's OBJ importer with "split by object" and "split by group": every ``o`` and every
``g`` statement starts a part named by it (``g`` with no name continues the object), and the
faces of one part with several ``usemtl`` become one Geometry per material, each under its
Material.  Parts and materials keep the order the file first names them in.

Parsing: trimesh's OBJ reader makes the meshes (faces, n-gons, uvs, normals, vertex colours),
but it can split by only one of object or material and loses the other, and names meshes by
joining names with "_".  So before trimesh sees the text, every ``o``/``g``/``usemtl`` line
is replaced by ``o P<k>``, ``k`` numbering the (part, material) pairs in file order; trimesh
then splits by object only, and each mesh it returns is named exactly ``P<k>``.  The MTL values
trimesh drops are read by ``mtl.parse_mtl``; trimesh never reads the libraries or images.

Files are read under ``renderer.geometry.files``' rules (regular files only, size limits, no
blocking, material libraries inside the OBJ's folder, images anywhere).  A missing library or
image is a warning, never an error; the whole subtree is built before it is returned, so a
failure imports nothing.
"""

from __future__ import annotations

import io
import os
import re
from pathlib import Path

from ..geometry.files import (
    GuardedResolver,
    _decode,
    _obj_refs,
    check_readable,
    check_references,
    read_bytes,
)
from ..geometry.limits import MAX_MESH_TRIANGLES
from ..geometry.mesh import MeshData
from ..scene import Geometry, Group, Material, RenderState, Texture
from .counting import summarise
from .mtl import MtlMaterial, parse_mtl, shininess_from_ns
from .result import ImportCancelled, ImportedScene

__all__ = ["read_obj", "obj_parts"]

# a statement line, found by the newline before it (a literal the regex engine scans for fast:
# five times quicker than a multi-line "^" on an 11 MB file)
_DIRECTIVE = re.compile(rb"\n[ \t]*(o|g|usemtl)(?=[ \t\r\n])([^\r\n]*)")


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def obj_parts(data: bytes) -> tuple[bytes, list[tuple[str | None, str | None]]]:
    """The OBJ text with its ``o``/``g``/``usemtl`` lines replaced by ``o P<k>``, and the
    ``(part name, material name)`` of each ``k`` (see the module docstring)."""
    keys: dict[tuple, int] = {}
    state = {"object": None, "part": None, "material": None}

    def key() -> bytes:
        k = keys.setdefault((state["part"], state["material"]), len(keys))
        return b"o P%d" % k

    def sub(m) -> bytes:
        what = m.group(1)
        value = _decode(m.group(2)).strip() or None
        if what == b"o":
            state["object"] = state["part"] = value
        elif what == b"g":
            state["part"] = value if value is not None else state["object"]
        else:
            state["material"] = value
        return b"\n" + key()

    first = key()  # (the faces before any statement: no part, no material)
    text = first + _DIRECTIVE.sub(sub, b"\n" + data + b"\n")
    parts = [None] * len(keys)
    for pair, k in keys.items():
        parts[k] = pair
    return text, parts


def _libraries(here: Path, data: bytes, warnings: list) -> dict[str, MtlMaterial]:
    """Every material of every ``mtllib`` the OBJ names (the first definition of a name wins)."""
    folder = here.parent
    materials: dict[str, MtlMaterial] = {}
    seen = set()
    for ref, _kind in _obj_refs(data):
        ref = ref.strip()
        if not ref or ref in seen:
            continue
        seen.add(ref)
        if not os.path.lexists(folder / ref):
            if not any(os.path.lexists(folder / w) for w in ref.split()):
                warnings.append(f"mesh file {here.name!r}: material library {ref!r} does not "
                                "exist; its materials get OpenGL's default")
            continue  # (a line naming several libraries: each word is tried on its own)
        try:
            real = check_readable(ref, "material", within=folder)
            text = _decode(read_bytes(real, label="material file"))
        except ValueError as exc:
            warnings.append(f"mesh file {here.name!r}: {_one_line(exc)}")
            continue
        for name, mat in parse_mtl(text, Path(real).parent).items():
            materials.setdefault(name, mat)
    return materials


def _texture(mat: MtlMaterial, here: Path, warnings: list) -> Texture | None:
    """The ``map_Kd`` image as a Texture, or None (with a warning) when it cannot be used."""
    names = mat.map_candidates()
    folders = [f for f in (mat.folder, here.parent) if f is not None]
    for name in names:
        for folder in folders:
            if not os.path.lexists(Path(folder) / name):
                continue
            tex = Texture(f"{mat.name} texture")
            try:
                real = check_readable(name, "image", within=folder, confine=False)
                tex.set_image(os.path.abspath(Path(folder) / name),
                              read_bytes(real, label="image file"))
            except ValueError as exc:
                warnings.append(f"material {mat.name!r}: its map_Kd image is not used: "
                                f"{_one_line(exc)}")
                return None
            return tex
    warnings.append(f"material {mat.name!r}: its map_Kd image {names[-1]!r} does not exist; "
                    "the parts using it are untextured")
    return None


def _material_node(mat: MtlMaterial, approximated: list) -> tuple[Material, dict]:
    """The Material for ``mat`` and the RenderState fields it needs (empty: none)."""
    alpha = mat.alpha
    illum = 2 if mat.illum is None else mat.illum
    spec = mat.colour("Ks") if illum >= 2 else (0.0, 0.0, 0.0)
    node = Material(mat.name, ambient=(*mat.colour("Ka"), 1.0), diffuse=(*mat.colour("Kd"), alpha),
                    specular=(*spec, 1.0), emission=(*mat.colour("Ke"), 1.0),
                    shininess=shininess_from_ns(mat.ns) if mat.ns is not None else 0.0)
    state = {}
    if alpha < 1.0:
        state.update(blend=True, blend_src="src_alpha", blend_dst="one_minus_src_alpha",
                     depth_write=False)
    if illum == 0:
        state["lighting"] = False
    elif illum > 2:
        approximated.append(f"material {mat.name!r}: illum {illum} is drawn as illum 2 "
                            "(Blinn-Phong highlight, no reflection or refraction)")
    approximated.extend(mat.notes)
    return node, state


def _meshes(here: Path, text: bytes, names: list, progress, cancelled) -> dict[int, MeshData]:
    import trimesh

    try:
        scene = trimesh.load(io.BytesIO(text), file_type="obj", resolver=GuardedResolver(here),
                             force="scene", split_objects=True, group_material=False,
                             skip_materials=True, process=True)
    except IndexError as exc:
        raise ValueError(f"cannot read mesh {here.name!r}: a face refers to a vertex the file "
                         f"does not have ({_one_line(exc)})") from None
    except Exception as exc:  # trimesh raises many types for bad files
        raise ValueError(f"cannot read mesh {here.name!r}: {_one_line(exc)}") from None
    if cancelled is not None and cancelled():
        raise ImportCancelled(here.name)
    geoms = {}
    for key, g in scene.geometry.items():
        if isinstance(g, trimesh.Trimesh) and re.fullmatch(r"P\d+", key) and len(g.faces):
            geoms[int(key[1:])] = g
    total = sum(len(g.faces) for g in geoms.values())
    if total > MAX_MESH_TRIANGLES:
        raise ValueError(f"mesh file {here.name!r} makes {total:,} triangles, more than the "
                         f"limit of {MAX_MESH_TRIANGLES:,}")
    if not geoms:
        raise ValueError(f"mesh file {here.name!r} contains no triangles")
    out = {}
    for i, k in enumerate(sorted(geoms)):
        part = names[k][0] or here.stem
        try:
            out[k] = MeshData.from_trimesh(geoms[k], name=part)
        except Exception as exc:  # corrupt normals, colours or uvs that trimesh let through
            raise ValueError(f"cannot read mesh {here.name!r}: {part}: {_one_line(exc)}") from None
        if progress is not None:
            progress(0.5 + 0.4 * (i + 1) / len(geoms))
        if cancelled is not None and cancelled():
            raise ImportCancelled(here.name)
    return out


def read_obj(path, *, within=None, progress=None, cancelled=None) -> ImportedScene:
    """The OBJ file ``path`` (and its MTL libraries and ``map_Kd`` images) as a subtree.

    Parameters
    ----------
    path : str or os.PathLike
        The ``.obj`` file.
    within : str or os.PathLike, optional
        A folder the file must lie inside (``check_readable``'s ``within``).
    progress : callable, optional
        Called with the fraction done, 0 .. 1.
    cancelled : callable, optional
        Asked between steps; when it returns True, ``ImportCancelled`` is raised.

    Raises
    ------
    ValueError
        One line naming the file: it may not be read, or trimesh cannot make triangles of it.
    ImportCancelled
        ``cancelled()`` said so; nothing was built.
    """
    real = check_readable(path, "mesh", within=within)
    given = Path(os.fspath(path))
    here = Path(os.path.abspath(given if within is None else Path(within) / given))
    data = read_bytes(real, label="mesh file")
    check_references(here, data)
    warnings: list[str] = []
    approximated: list[str] = []
    library = _libraries(here, data, warnings)
    text, names = obj_parts(data)
    if progress is not None:
        progress(0.1)
    meshes = _meshes(here, text, names, progress, cancelled)

    root = Group(here.stem)
    holders: dict[str, tuple] = {}  # material name -> (the node parts go under, Texture, values)
    for k in sorted(meshes):
        part, mat_name = names[k]
        mesh = meshes[k]
        geo = Geometry(mesh=mesh, name=part or here.stem)
        if mat_name is None:
            root.add_child(geo)
            continue
        if mat_name not in holders:
            mat = library.get(mat_name)
            if mat is None:
                warnings.append(f"mesh file {here.name!r}: material {mat_name!r} is not defined "
                                "in its material libraries; it gets OpenGL's default")
                mat = MtlMaterial(mat_name)
            node, state = _material_node(mat, approximated)
            holder = root.add_child(node)
            if state:
                holder = node.add_child(RenderState(f"{mat_name} state", **state))
            tex = _texture(mat, here, warnings) if mat.map_kd else None
            holders[mat_name] = (holder, tex, mat)
        holder, tex, mat = holders[mat_name]
        if mat.illum == 0:  # unlit: drawn in its colour, which is Kd
            geo.color = (*mat.colour("Kd"), mat.alpha)
        if tex is not None and mesh.uvs is not None:
            if tex not in holder.children:
                holder.add_child(tex)
            tex.add_child(geo)
        else:
            holder.add_child(geo)
    if progress is not None:
        progress(1.0)
    return ImportedScene(root, (), (), summarise(root, approximated), tuple(dict.fromkeys(warnings)))
