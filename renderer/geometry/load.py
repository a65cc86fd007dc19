"""Mesh import through trimesh: any format it reads (OBJ, STL, PLY, OFF, GLB/glTF, 3MF, ...).

``load_mesh`` returns ``MeshData`` or raises ``ValueError`` with a one-line reason (missing file,
unknown format, corrupt data, no triangles); several meshes in one file are merged with their
scene transforms applied.
"""

from __future__ import annotations

from pathlib import Path

from .mesh import MeshData

__all__ = ["load_mesh", "MESH_SUFFIXES"]

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf", ".3mf", ".dae", ".stl_ascii")


def load_mesh(path) -> MeshData:
    import trimesh

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"mesh file {str(path)!r} does not exist")
    try:
        loaded = trimesh.load(str(path), force="mesh", process=True)
    except Exception as exc:  # trimesh raises many types for bad files
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ValueError(f"cannot read mesh {path.name!r}: {reason}") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ValueError(f"mesh file {path.name!r} contains no triangles")
    return MeshData.from_trimesh(loaded, name=path.stem)
