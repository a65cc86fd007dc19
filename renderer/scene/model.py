"""``load_model``: a mesh file with its base-colour texture, as scene data.

``renderer.geometry.load.read_model`` finds the mesh and where its image is (below the scene
layer, it knows no nodes); here the image becomes the ``Texture`` a ``Geometry`` takes as its
own.  A texture image that cannot be used is not an error: the mesh loads without it and
``warnings`` says why.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import NamedTuple

from ..geometry.load import read_model
from ..geometry.mesh import MeshData
from .texture import Texture

__all__ = ["LoadedModel", "load_model"]


class LoadedModel(NamedTuple):
    """The mesh, its texture (for ``Geometry.texture``, or None) and one-line notes."""

    mesh: MeshData
    texture: Texture | None
    warnings: tuple[str, ...] = ()


def load_model(path, *, within=None) -> LoadedModel:
    """The mesh file ``path`` (see ``renderer.geometry.load_mesh``) with its base-colour texture:
    ``image`` is the image file's absolute path, or ``<mesh file>#image<N>`` with the bytes kept
    and ``embed`` set for an image stored inside the mesh file.  Raises ``ValueError`` as
    ``load_mesh`` does."""
    data = read_model(path, within=within)
    notes = list(data.warnings)
    tex = None
    found = data.image
    if found is not None:
        tex = Texture(f"{Path(os.fspath(path)).stem} texture")
        try:
            tex.set_image(found.ref, found.data)
        except ValueError as exc:
            tex = None
            notes.append(f"mesh file {Path(os.fspath(path)).name!r}: its texture image is not used: "
                         f"{' '.join(str(exc).split())}")
        else:
            tex.embed = found.embedded
    return LoadedModel(data.mesh, tex, tuple(notes))
