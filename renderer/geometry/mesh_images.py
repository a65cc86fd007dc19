"""The base-colour image a mesh file textures its mesh with, found in the file itself.

* OBJ: the ``map_Kd`` of the material trimesh applied (the file it read, relative to the OBJ's
  folder; when trimesh could not read it, the ``map_Kd`` of that material in the ``.mtl``, so
  that a missing or corrupt image is reported, not silently dropped);
* PLY: the ``comment TextureFile NAME`` of the header;
* glTF and GLB: ``materials[].pbrMetallicRoughness.baseColorTexture`` of the materials the
  mesh's primitives use, through ``textures[].source`` to ``images[]``: a file (``uri``), or
  bytes inside the file (a ``bufferView``, or a ``data:`` URI), which are kept as they are
  (a JPEG stays a JPEG) and named ``<mesh file>#image<N>``.

Every file is read under the same rules as the mesh's other references (``files``: a regular
file of an image type, bounded size, relative to the mesh's folder but, being an image, possibly
in another folder such as ``../textures/``).  Nothing here raises for a
problem with the image: ``base_color_image`` returns ``None`` with a one-line reason instead,
and the mesh loads untextured.

Texture coordinates need no conversion here: trimesh already gives them with OpenGL's origin
(bottom left, t up).  OBJ and PLY store them that way; glTF stores them from the top left and
trimesh's glTF reader flips v (``v = 1 - v``) on import.  ``renderer.imaging`` keeps image rows
bottom-up, so these coordinates index the image as OpenGL does.
"""

from __future__ import annotations

import base64
import binascii
import json
import os
import struct
import urllib.parse
from pathlib import Path
from typing import NamedTuple

from .files import _glb_json, check_readable, read_bytes

__all__ = ["MeshImage", "base_color_image"]


class MeshImage(NamedTuple):
    """``ref``: the image's absolute path, or ``<mesh>#image<N>`` for bytes inside the mesh
    file; ``data``: its (encoded) bytes; ``embedded``: True when they live inside the mesh."""

    ref: str
    data: bytes
    embedded: bool


def _file(folder: Path, name: str) -> MeshImage:
    real = check_readable(name, "image", within=folder, confine=False)  # (``../textures/``)
    return MeshImage(os.path.abspath(folder / name), read_bytes(real, label="image file"), False)


def _mtl_maps(folder: Path, data: bytes) -> dict[str, str]:
    """``material name -> map_Kd file`` from the material libraries the OBJ ``data`` names
    (the map's last word: options such as ``-s 1 1 1`` come before the file name)."""
    from .files import _obj_refs

    maps: dict[str, str] = {}
    for ref, _kind in _obj_refs(data):
        if not ref or not os.path.lexists(folder / ref):
            continue
        try:
            text = read_bytes(check_readable(ref, "material", within=folder), label="material file")
        except ValueError:
            continue
        current = None
        for line in text.decode("utf-8", "replace").splitlines():
            words = line.split()
            if len(words) >= 2 and words[0] == "newmtl":
                current = " ".join(words[1:])
            elif len(words) >= 2 and words[0].lower() == "map_kd" and current is not None:
                maps.setdefault(current, words[-1])
    return maps


def _obj_image(folder: Path, data: bytes, loaded):
    mat = getattr(loaded.visual, "material", None)
    img = getattr(mat, "image", None)
    name = getattr(img, "info", {}).get("file_path") if img is not None else None
    if not name:  # trimesh read no map_Kd image (its blank material image is not one): which?
        maps = _mtl_maps(folder, data)
        name = maps.get(getattr(mat, "name", None)) or (
            next(iter(maps.values())) if len(set(maps.values())) == 1 else None)
        if not name:
            return None, None
    return _file(folder, str(name)), None


def _ply_image(folder: Path, data: bytes):
    from .files import mesh_references

    for ref, _kind, _required in mesh_references("m.ply", data):
        if ref and os.path.lexists(folder / ref):
            return _file(folder, ref), None
    return None, None


def _glb_bin(data: bytes) -> bytes | None:
    (length,) = struct.unpack_from("<I", data, 12)
    at = 20 + length
    if len(data) < at + 8:
        return None
    blen, btype = struct.unpack_from("<II", data, at)
    return data[at + 8:at + 8 + blen] if btype == 0x004E4942 else None


def _data_uri(uri: str) -> bytes:
    head, _, body = uri.partition(",")
    if not head.endswith(";base64"):
        raise ValueError("a data: URI that is not base64")
    try:
        return base64.b64decode(body, validate=True)
    except (binascii.Error, ValueError):
        raise ValueError("a data: URI that is not valid base64") from None


def _buffer(tree: dict, index, data: bytes, folder: Path, glb: bool) -> bytes:
    buffers = tree.get("buffers")
    if not isinstance(buffers, list) or not isinstance(index, int) or not 0 <= index < len(buffers):
        raise ValueError(f"buffer {index!r} does not exist")
    uri = buffers[index].get("uri") if isinstance(buffers[index], dict) else None
    if uri is None:
        if glb and index == 0:
            got = _glb_bin(data)
            if got is not None:
                return got
        raise ValueError(f"buffer {index} has no data")
    if uri.startswith("data:"):
        return _data_uri(uri)
    real = check_readable(urllib.parse.unquote(uri), "buffer", within=folder)
    return read_bytes(real, label="buffer file")


def _gltf_image(here: Path, data: bytes, glb: bool):
    tree = _glb_json(data) if glb else json.loads(data)
    if not isinstance(tree, dict):
        return None, None

    def item(key, i):
        items = tree.get(key)
        ok = isinstance(items, list) and isinstance(i, int) and 0 <= i < len(items)
        return items[i] if ok and isinstance(items[i], dict) else None

    used = []
    for mesh in tree.get("meshes") or []:
        for prim in (mesh.get("primitives") or []) if isinstance(mesh, dict) else []:
            mat = item("materials", prim.get("material")) if isinstance(prim, dict) else None
            pbr = (mat or {}).get("pbrMetallicRoughness") or {}
            info = pbr.get("baseColorTexture") if isinstance(pbr, dict) else None
            tex = item("textures", info.get("index")) if isinstance(info, dict) else None
            src = tex.get("source") if tex else None
            if item("images", src) is not None and src not in used:
                used.append(src)
    if not used:
        return None, None
    note = None
    if len(used) > 1:
        note = (f"mesh file {here.name!r} uses {len(used)} base-colour images; a geometry has one "
                f"texture: image {used[0]} is used")
    n = used[0]
    image = item("images", n)
    uri = image.get("uri")
    if isinstance(uri, str) and not uri.startswith("data:"):
        return _file(here.parent, urllib.parse.unquote(uri)), note
    if isinstance(uri, str):
        raw = _data_uri(uri)
    else:
        view = item("bufferViews", image.get("bufferView"))
        if view is None:
            raise ValueError(f"image {n} has neither a uri nor a bufferView")
        buf = _buffer(tree, view.get("buffer"), data, here.parent, glb)
        start, length = view.get("byteOffset", 0), view.get("byteLength")
        if not (isinstance(start, int) and isinstance(length, int) and 0 <= start
                and 0 < length <= len(buf) - start):
            raise ValueError(f"image {n}'s bufferView lies outside its buffer")
        raw = buf[start:start + length]
    return MeshImage(f"{os.path.abspath(here)}#image{n}", bytes(raw), True), note


def base_color_image(here: Path, data: bytes, loaded) -> tuple[MeshImage | None, str | None]:
    """The base-colour image of the mesh file at ``here`` (contents ``data``; ``loaded`` is the
    ``trimesh.Trimesh`` made of it), and a one-line note (why there is none, or what was left
    out), either of them ``None``."""
    suffix = here.suffix.lower()
    try:
        if suffix == ".obj":
            return _obj_image(here.parent, data, loaded)
        if suffix == ".ply":
            return _ply_image(here.parent, data)
        if suffix in (".gltf", ".glb"):
            return _gltf_image(here, data, suffix == ".glb")
    except (ValueError, OSError, RecursionError, struct.error) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        return None, f"mesh file {here.name!r}: its texture image is not used: {reason}"
    return None, None
