"""Mesh import through trimesh: OBJ, STL (binary and ASCII), PLY, OFF, GLB/glTF, 3MF and DAE.

``load_mesh`` returns ``MeshData`` or raises ``ValueError`` with a one-line reason naming the file
(missing file, unknown format, corrupt data, no triangles); several meshes in one file are merged
with their scene transforms applied.  ``read_model`` also gives the mesh's base-colour image
(OBJ ``map_Kd``, glTF/GLB ``baseColorTexture``, PLY ``TextureFile``; see ``mesh_images``), when
the mesh has texture coordinates; ``renderer.scene.model.load_model`` makes it a ``Texture``.  Every format
in ``MESH_SUFFIXES`` (the import dialog's list) loads with the project's declared dependencies
(3MF needs networkx and lxml, DAE pycollada, non-UTF-8 text formats charset-normalizer).

What a mesh (and so a scene) may make Frustum read
--------------------------------------------------
A scene file is untrusted, so a mesh it names, and every file that mesh names, is checked before
anything opens it (``renderer.geometry.files``, limits in ``renderer.geometry.limits``):

* only **regular files** of a **known type** (mesh, image, ``.mtl`` material, ``.bin`` glTF
  buffer): a FIFO, device, socket or folder, or a symlink to one, is refused with a message that
  says which ("is a FIFO, not a regular file", "is a folder", "is a device, not a regular file",
  "does not exist", "unknown mesh type '.xyz'");
* no file larger than 512 MB ("is larger than the 512 MB limit"); a 3MF (a zip), or a DAE that
  is a zip (pycollada unpacks those), whose members declare more than 2 GB uncompressed is
  refused before extraction; DAE files declaring XML
  entities are refused; a file whose scene graph would flatten to more than 16 M triangles
  (one mesh instanced a million times) is refused before the copies are made;
* files a mesh references (OBJ ``mtllib`` and the ``map_*`` lines of its materials, glTF/GLB
  ``buffers[].uri`` and ``images[].uri``, PLY ``TextureFile``) resolve relative to the mesh's
  folder; materials and buffers must stay inside it, texture images may be in another folder
  (``../textures/``); URLs are never fetched.  A missing texture or material is skipped, and so
  is a refused texture image (with a one-line note from ``read_model``); a missing glTF buffer
  is an error;
* nothing blocks: files are ``stat``-ed before they are opened and opened with ``O_NONBLOCK``;
  the mesh is read by Frustum and handed to trimesh as bytes, with a resolver that applies the
  same checks to every file trimesh asks for.

The scene loader uses the same rule through ``renderer.geometry.files.check_readable``.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import NamedTuple

from .files import (
    MESH_SUFFIXES,
    GuardedResolver,
    check_archive,
    check_readable,
    check_references,
    read_bytes,
)
from .limits import MAX_MESH_TRIANGLES
from .mesh import MeshData

__all__ = ["load_mesh", "read_model", "ModelData", "MESH_SUFFIXES"]


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def _utf8_ply_header(data: bytes) -> bytes:
    """trimesh decodes a PLY header as strict UTF-8; re-encode one in another charset (a Latin-1
    comment, say) so it loads.  The body after ``end_header`` is untouched."""
    end = data.find(b"end_header")
    if end < 0:
        return data
    head = data[:end]
    try:
        head.decode("utf-8")
        return data
    except UnicodeDecodeError:
        pass
    try:
        from charset_normalizer import from_bytes

        best = from_bytes(head).best()
        text = str(best) if best is not None else head.decode("latin-1")
    except Exception:  # a guess that fails is no worse than Latin-1
        text = head.decode("latin-1")
    return text.encode("utf-8") + data[end:]


def _flattened_triangles(scene) -> int:
    """Triangles ``scene.to_mesh()`` would make: every instance of every geometry counts."""
    total = 0
    for node in scene.graph.nodes_geometry:
        faces = getattr(scene.geometry.get(scene.graph[node][1]), "faces", None)
        total += 0 if faces is None else len(faces)
    return total


class ModelData(NamedTuple):
    """What ``read_model`` read: the mesh, its base-colour image (``mesh_images.FoundImage``:
    ``ref``, ``data``, ``embedded``; or None) and one-line notes about what was left out.  The
    scene layer makes the image a Texture node (``renderer.scene.model.load_model``)."""

    mesh: MeshData
    image: object
    warnings: tuple[str, ...] = ()


def read_model(path, *, within=None) -> ModelData:
    """The mesh file ``path`` (see ``load_mesh``) with where its base-colour image is.

    The image's ``ref`` is the image file's absolute path; an image stored inside the mesh
    file (a GLB's ``bufferView``, a ``data:`` URI) is kept as its bytes (``embedded``) and
    named ``<mesh file>#image<N>``.  Raises ``ValueError`` as ``load_mesh``."""
    from .mesh_images import base_color_image

    mesh, here, data, loaded = _load(path, within)
    if mesh.uvs is None:
        return ModelData(mesh, None)
    found, note = base_color_image(here, data, loaded)
    return ModelData(mesh, found, (note,) if note else ())


def load_mesh(path, *, within=None) -> MeshData:
    """The triangles of the mesh file ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        The mesh file (a suffix from ``MESH_SUFFIXES``).
    within : str or os.PathLike, optional
        A folder the mesh must lie inside (passed to ``check_readable``; relative paths are
        relative to it).

    Raises
    ------
    ValueError
        One line naming the file: the reason it may not be read (see the module docstring),
        or why trimesh could not make triangles of it.
    """
    return _load(path, within)[0]


def _load(path, within):
    """``(MeshData, the mesh's absolute path, its bytes, the trimesh.Trimesh)``."""
    real = check_readable(path, "mesh", within=within)
    given = Path(os.fspath(path))
    name = given.name
    # the references resolve from the mesh's folder as the user names it (not a symlink's target)
    here = Path(os.path.abspath(given if within is None else Path(within) / given))
    suffix = given.suffix.lower()
    data = read_bytes(real, label="mesh file")
    if suffix in (".3mf", ".dae"):
        check_archive(data, name, must_be_zip=suffix == ".3mf")
    if suffix == ".dae" and b"<!entity" in data[:1 << 20].lower():
        raise ValueError(f"mesh file {name!r} declares XML entities, which Frustum does not read")
    check_references(here, data)
    if suffix == ".ply":
        data = _utf8_ply_header(data)

    import trimesh

    try:
        scene = trimesh.load(io.BytesIO(data), file_type=suffix[1:],
                             resolver=GuardedResolver(here), force="scene", process=True)
    except IndexError as exc:  # numpy's "index 8 is out of bounds for axis 0 with size 2"
        raise ValueError(f"cannot read mesh {name!r}: a face refers to a vertex the file does not "
                         f"have ({_one_line(exc)})") from None
    except Exception as exc:  # trimesh and its parsers raise many types for bad files
        raise ValueError(f"cannot read mesh {name!r}: {_one_line(exc)}") from None
    count = _flattened_triangles(scene)
    if count > MAX_MESH_TRIANGLES:
        raise ValueError(f"mesh file {name!r} makes {count:,} triangles, more than the limit of "
                         f"{MAX_MESH_TRIANGLES:,}")
    try:
        loaded = scene.to_mesh() if hasattr(scene, "to_mesh") else scene.dump(concatenate=True)
    except Exception as exc:
        raise ValueError(f"cannot read mesh {name!r}: {_one_line(exc)}") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ValueError(f"mesh file {name!r} contains no triangles")
    try:
        return MeshData.from_trimesh(loaded, name=given.stem), here, data, loaded
    except Exception as exc:  # corrupt normals, colours or uvs that trimesh let through
        raise ValueError(f"cannot read mesh {name!r}: {_one_line(exc)}") from None
