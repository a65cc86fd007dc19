"""STL, PLY, OFF, 3MF and DAE import through trimesh, as subtrees.

* STL, PLY and OFF hold one mesh: the import root (a ``Group`` named after the file) holds one
  ``Geometry`` with the base-colour texture as its own (``renderer.scene.model.load_model``,
  as the flattening import did), keeping ``source`` so that a saved scene names the file.
* 3MF and DAE hold scenes: trimesh's scene graph becomes the subtree.  Each graph node is a
  ``Transform`` named after it (mode "matrix": the node's local matrix exactly) or, when its
  matrix is the identity, a ``Group``; the node's geometry is a ``Geometry`` below it.  A
  trimesh geometry placed by several nodes is ONE Geometry with several parents (a DAG
  instance), so a 3MF build item repeated ten times is one mesh drawn ten times.  A geometry's
  trimesh material becomes its own ``Material`` (``_material``: a DAE's effect by the glTF
  metallic-roughness rule of ``pbr``, which is how trimesh hands it over); vertex colours are
  kept.  Meshes are inline: saving writes them into the scene file.

The same file checks as ``renderer.geometry.load`` apply (regular files only, size limits, zip
bombs and XML entities refused, references resolved under the guarded resolver), and the
whole subtree is built before it is returned.
"""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np

from ..geometry.files import GuardedResolver, check_archive, check_readable, check_references, read_bytes
from ..geometry.limits import MAX_MESH_TRIANGLES
from ..geometry.mesh import MeshData
from ..scene import Geometry, Group, Material, Transform
from .counting import summarise
from .result import ImportCancelled, ImportedScene

__all__ = ["read_single", "read_trimesh_scene", "SINGLE_SUFFIXES", "SCENE_SUFFIXES"]

SINGLE_SUFFIXES = (".stl", ".ply", ".off")
SCENE_SUFFIXES = (".3mf", ".dae")


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def _here(path, within) -> Path:
    given = Path(os.fspath(path))
    return Path(os.path.abspath(given if within is None else Path(within) / given))


def read_single(path, *, within=None, progress=None, cancelled=None) -> ImportedScene:
    """An STL, PLY or OFF file: the root Group holding its one Geometry (see the module
    docstring).  Raises ``ValueError`` as ``renderer.geometry.load_mesh`` does."""
    from ..scene.model import load_model

    here = _here(path, within)
    model = load_model(path, within=within)
    if cancelled is not None and cancelled():
        raise ImportCancelled(here.name)
    root = Group(here.stem)
    root.add_child(Geometry(mesh=model.mesh, name=here.stem, source=str(here),
                            texture=model.texture))
    if progress is not None:
        progress(1.0)
    return ImportedScene(root, (), (), summarise(root), tuple(model.warnings))


def _load_scene(path, within):
    real = check_readable(path, "mesh", within=within)
    here = _here(path, within)
    suffix = here.suffix.lower()
    data = read_bytes(real, label="mesh file")
    check_archive(data, here.name, must_be_zip=suffix == ".3mf")
    if suffix == ".dae" and b"<!entity" in data[:1 << 20].lower():
        raise ValueError(f"mesh file {here.name!r} declares XML entities, which Frustum does not read")
    check_references(here, data)
    import trimesh

    try:
        scene = trimesh.load(io.BytesIO(data), file_type=suffix[1:], resolver=GuardedResolver(here),
                             force="scene", process=True)
    except Exception as exc:  # trimesh and its parsers raise many types for bad files
        raise ValueError(f"cannot read mesh {here.name!r}: {_one_line(exc)}") from None
    return here, scene


def _colour(value) -> tuple | None:
    if value is None:
        return None
    c = np.asarray(value, dtype=np.float64).reshape(-1)
    if c.size < 3 or not np.all(np.isfinite(c)):
        return None
    c = c / 255.0 if c.max() > 1.0 or np.asarray(value).dtype.kind in "iu" else c
    return (*map(float, c[:3]), float(c[3]) if c.size > 3 else 1.0)


def _material(geom, name: str) -> Material | None:
    """The trimesh material of ``geom`` as a Material (None when it has none).  trimesh reads
    a DAE's Phong effect as a metallic-roughness material (its shininess as the roughness
    ``sqrt(2 / (2 + shininess))``), which maps back by the glTF rule (``pbr``), so a DAE and a
    glTF with the same material look the same; a plain trimesh material (ambient, diffuse,
    specular, glossiness) maps directly, with OpenGL's default for what it does not give."""
    mat = getattr(getattr(geom, "visual", None), "material", None)
    if mat is None:
        return None
    label = getattr(mat, "name", None) or f"{name} material"
    if hasattr(mat, "baseColorFactor"):
        from .pbr import material_from_gltf

        pbr = {}
        base = _colour(mat.baseColorFactor)
        if base is not None:
            pbr["baseColorFactor"] = list(base)
        for key in ("metallicFactor", "roughnessFactor"):
            v = getattr(mat, key, None)
            if isinstance(v, int | float) and np.isfinite(v):
                pbr[key] = float(min(max(v, 0.0), 1.0))
        d = {"pbrMetallicRoughness": pbr}
        emissive = getattr(mat, "emissiveFactor", None)
        if emissive is not None and np.asarray(emissive).size == 3:
            d["emissiveFactor"] = [float(min(max(x, 0.0), 1.0)) for x in np.asarray(emissive, float)]
        try:
            return material_from_gltf(d, label, where=f"mesh {name!r} material")
        except ValueError:
            return None
    values = {}
    for key, attr in (("diffuse", "diffuse"), ("ambient", "ambient"), ("specular", "specular")):
        c = _colour(getattr(mat, attr, None))
        if c is not None:
            values[key] = c
    gloss = getattr(mat, "glossiness", None)
    if isinstance(gloss, int | float) and np.isfinite(gloss):
        values["shininess"] = float(min(max(gloss, 0.0), 128.0))
    if not values:
        return None
    base = Material.opengl_default(label)
    base.set_fields(**values)
    return base


def read_trimesh_scene(path, *, within=None, progress=None, cancelled=None) -> ImportedScene:
    """A 3MF or DAE file: its scene graph as a subtree (see the module docstring).

    Raises ``ValueError`` (one line naming the file) for a file that may not be read or that
    trimesh cannot read, and ``ImportCancelled`` when ``cancelled()`` says so."""
    import trimesh

    here, scene = _load_scene(path, within)
    if cancelled is not None and cancelled():
        raise ImportCancelled(here.name)
    graph = scene.graph
    forest = graph.transforms
    total = 0
    for node in graph.nodes_geometry:
        g = scene.geometry.get(graph[node][1])
        faces = getattr(g, "faces", None)
        total += 0 if faces is None else len(faces)
    if total > MAX_MESH_TRIANGLES:
        raise ValueError(f"mesh file {here.name!r} makes {total:,} triangles, more than the limit "
                         f"of {MAX_MESH_TRIANGLES:,}")
    shared: dict[str, Geometry] = {}
    uses: dict[str, list] = {}  # geometry name -> the graph nodes placing it
    for node in graph.nodes_geometry:
        uses.setdefault(graph[node][1], []).append(node)

    def geometry(key: str) -> Geometry | None:
        if key not in shared:
            g = scene.geometry.get(key)
            if not isinstance(g, trimesh.Trimesh) or len(g.faces) == 0:
                shared[key] = None
            else:
                try:
                    mesh = MeshData.from_trimesh(g, name=key)
                except Exception as exc:
                    raise ValueError(f"cannot read mesh {here.name!r}: {key}: {_one_line(exc)}") from None
                placed = uses.get(key, [])
                name = str(placed[0]) if len(placed) == 1 else key  # (Blender: the object's name)
                shared[key] = Geometry(mesh=mesh, name=name, material=_material(g, name))
                if progress is not None:
                    progress(min(0.95, len(shared) / max(1, len(scene.geometry))))
                if cancelled is not None and cancelled():
                    raise ImportCancelled(here.name)
        return shared[key]

    root = Group(here.stem)

    def build(parent_node, parent_frame, depth=0):
        if depth > 1000:
            raise ValueError(f"mesh file {here.name!r}: its scene graph is nested too deeply")
        for child in forest.children.get(parent_frame, ()):
            edge = forest.edge_data.get((parent_frame, child), {})
            matrix = np.asarray(edge.get("matrix", np.eye(4)), dtype=np.float64)
            key = edge.get("geometry") or forest.node_data.get(child, {}).get("geometry")
            kids = forest.children.get(child, ())
            geo = geometry(key) if key is not None else None
            if np.allclose(matrix, np.eye(4), atol=0.0, rtol=0.0) and not kids and geo is not None:
                parent_node.add_child(geo)  # nothing to place: the geometry itself
                continue
            try:
                node = Transform(matrix, name=str(child)) if not np.array_equal(matrix, np.eye(4)) \
                    else Group(str(child))
            except ValueError as exc:
                raise ValueError(f"mesh file {here.name!r}: node {child!r}: {_one_line(exc)}") from None
            parent_node.add_child(node)
            if geo is not None:
                node.add_child(geo)
            build(node, child, depth + 1)

    build(root, graph.base_frame)
    if not any(isinstance(n, Geometry) for n in root.walk()):
        raise ValueError(f"mesh file {here.name!r} contains no triangles")
    if progress is not None:
        progress(1.0)
    return ImportedScene(root, (), (), summarise(root), ())
