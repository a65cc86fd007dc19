"""``import_scene``: any file Frustum imports, as an ``ImportedScene``, chosen by its suffix.

======================  ===============================================  =====================
suffix                  reader                                           what it gives
======================  ===============================================  =====================
.gltf .glb              ``gltf_read.read_gltf``                          hierarchy, materials,
                                                                         lights, cameras
.obj                    ``obj_read.read_obj``                            one Geometry per o/g,
                                                                         MTL materials
.3mf .dae               ``trimesh_read.read_trimesh_scene``              trimesh's scene graph
.stl .ply .off          ``trimesh_read.read_single``                     one Geometry
======================  ===============================================  =====================

Readers are imported when first used (the glTF reader pulls in pygltflib).  Every reader
builds the whole subtree before it returns, so a failure (``ValueError``, one line naming the
file) or a cancel (``ImportCancelled``) leaves nothing half-made; the caller adds the result in
one undo step.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..geometry.files import MESH_SUFFIXES
from .result import ImportedScene

__all__ = ["import_scene", "IMPORT_SUFFIXES"]

#: what ``import_scene`` reads (the import dialog's filter)
IMPORT_SUFFIXES = MESH_SUFFIXES


def import_scene(path, *, within=None, progress=None, cancelled=None) -> ImportedScene:
    """Read the model file ``path`` as a subtree.

    Parameters
    ----------
    path : str or os.PathLike
        A file whose suffix is one of ``IMPORT_SUFFIXES``.
    within : str or os.PathLike, optional
        A folder the file must lie inside.
    progress : callable, optional
        Called with the fraction done (0 .. 1) as the reader goes.
    cancelled : callable, optional
        Asked between steps; True makes the reader raise ``ImportCancelled``.

    Raises
    ------
    ValueError
        One line naming the file: an unknown suffix, a file that may not be read, bad data.
    ImportCancelled
        ``cancelled()`` returned True; nothing was imported.
    """
    if isinstance(path, bytes) or not isinstance(path, str | os.PathLike):
        raise ValueError(f"model file name must be a string, got {path!r}")
    suffix = Path(os.fspath(path)).suffix.lower()
    kw = {"within": within, "progress": progress, "cancelled": cancelled}
    if suffix in (".gltf", ".glb"):
        from .gltf_read import read_gltf

        return read_gltf(path, **kw)
    if suffix == ".obj":
        from .obj_read import read_obj

        return read_obj(path, **kw)
    from . import trimesh_read

    if suffix in trimesh_read.SCENE_SUFFIXES:
        return trimesh_read.read_trimesh_scene(path, **kw)
    if suffix in trimesh_read.SINGLE_SUFFIXES:
        return trimesh_read.read_single(path, **kw)
    shown = Path(os.fspath(path)).name
    raise ValueError(f"model file {shown!r}: unknown type {suffix or '(no suffix)'} "
                     f"(known: {', '.join(IMPORT_SUFFIXES)})")
