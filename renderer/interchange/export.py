"""``export_file``: a scene or a subtree to glTF 2.0, OBJ/MTL, STL or PLY, chosen by the suffix.

``.glb`` and ``.gltf`` go to ``gltf_write.write_gltf`` (the scene graph: hierarchy, shared
meshes, materials, textures, lights, cameras); ``.obj``, ``.stl`` and ``.ply`` to
``mesh_export.write_mesh`` (what is drawn, world transforms baked).  The output is checked
before anything is built (a folder, a device, a missing or read-only folder are refused in one
line) and every file is written to a temporary file and renamed, so a failed export leaves
what was there before.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from .gltf_write import GLTF_SUFFIXES, write_gltf
from .mesh_export import MESH_SUFFIXES, write_mesh

__all__ = ["EXPORT_SUFFIXES", "export_file", "check_target"]

EXPORT_SUFFIXES = GLTF_SUFFIXES + MESH_SUFFIXES


def check_target(path) -> Path:
    """``path`` as a Path when an export can be written there, else a one-line ValueError."""
    text = os.fspath(path)
    if not str(text).strip():
        raise ValueError("cannot export: no file name given")
    if "\0" in str(text):
        raise ValueError(f"cannot export to {text!r}: the name contains a NUL character")
    out = Path(text)
    if out.suffix.lower() not in EXPORT_SUFFIXES:
        raise ValueError(f"cannot export to {str(out)!r}: the file name must end in "
                         f"{', '.join(EXPORT_SUFFIXES)}")
    if str(text).endswith(("/", os.sep)) or out.is_dir():
        raise ValueError(f"cannot export to {str(out)!r}: it is a folder")
    try:
        st = os.stat(out)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise ValueError(f"cannot export to {str(out)!r}: {exc.strerror or exc}") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise ValueError(f"cannot export to {str(out)!r}: it is not a regular file")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise ValueError(f"cannot export to {str(out)!r}: the folder {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK) or (st is not None and not os.access(out, os.W_OK)):
        raise ValueError(f"cannot export to {str(out)!r}: permission denied")
    return out


def export_file(scene, path, *, node=None) -> list[str]:
    """Export ``scene`` (or the subtree at ``node``) to ``path`` by its suffix.

    Parameters
    ----------
    scene : renderer.scene.Scene
    path : str or os.PathLike
        Ends in .glb, .gltf, .obj, .stl or .ply (any case).
    node : renderer.scene.Node, optional
        Only this node and what is below it.

    Returns
    -------
    list of str
        One-line notes on what the format could not carry.

    Raises
    ------
    ValueError
        One line naming the file: an unknown suffix, an output that cannot be written, nothing
        to write.
    """
    out = check_target(path)
    if out.suffix.lower() in GLTF_SUFFIXES:
        return write_gltf(scene, out, node=node)
    return write_mesh(scene, out, node=node)
