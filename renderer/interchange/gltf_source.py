"""Reading a glTF 2.0 / GLB file and its buffers under Frustum's file rules.

``open_gltf(path, within)`` checks the file as every mesh file is checked
(``renderer.geometry.files.check_readable``: a regular file of a known type, at most 512 MB,
read without blocking), parses it into pygltflib's object model (``gltf_model``) and loads
every buffer it names, so that the reader never meets a missing byte half-way through building
the subtree:

* a GLB's first buffer without ``uri`` is its BIN chunk;
* a ``data:`` URI is base64 only, and its decoded size is computed from its length *before*
  anything is decoded and refused over ``MAX_DATA_URI_BYTES`` ("buffers[0].uri: data URI of
  3.2 GB exceeds the 512 MB limit");
* any other ``uri`` is a ``.bin`` file inside the glTF's folder, checked as a mesh's buffer is
  (``check_readable(..., "buffer", within=folder)``); URLs are refused;
* all buffers together stay under ``MAX_DECOMPRESSED_BYTES``; a buffer shorter than its
  ``byteLength`` is an error;
* ``extensionsRequired`` naming an extension the reader does not implement is refused.

Every problem is a ``ValueError`` of one line, ``"<file>: <glTF object>: <what>"``
(``GltfSource.fail``), raised before any scene node exists.  Images are fetched on demand by
``image_bytes``: a missing or refused image is not an error (the mesh imports untextured), so it
returns ``(None, reason)``.
"""

from __future__ import annotations

import base64
import binascii
import json
import os
import struct
import urllib.parse
from pathlib import Path

from ..geometry.files import check_readable, read_bytes
from ..geometry.limits import MAX_DECOMPRESSED_BYTES, MAX_MESH_FILE_BYTES, MB

__all__ = ["GltfSource", "open_gltf", "SUPPORTED_EXTENSIONS", "MAX_DATA_URI_BYTES", "size_text"]

#: extensions the reader understands (an asset that requires any other is refused)
SUPPORTED_EXTENSIONS = frozenset(("KHR_lights_punctual", "KHR_texture_transform",
                                  "KHR_materials_emissive_strength", "KHR_materials_specular",
                                  "KHR_materials_unlit", "KHR_mesh_quantization"))
#: the largest buffer or image a ``data:`` URI may hold once decoded
MAX_DATA_URI_BYTES = MAX_MESH_FILE_BYTES


def size_text(n: int) -> str:
    """``3.2 GB`` or ``600 MB`` (or ``12 KB``, ``5 bytes``): a size for a message."""
    if n >= 1024 * MB:
        return f"{n / (1024 * MB):.1f} GB"
    if n >= MB:
        return f"{n / MB:.0f} MB"
    if n >= 1024:
        return f"{n / 1024:.0f} KB"
    return f"{n} bytes"


def _is_index(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


class GltfSource:
    """A parsed glTF (``gltf``: pygltflib's ``GLTF2``), its loaded buffers and where it lives."""

    def __init__(self, name: str, folder: Path, here: Path, gltf, buffers: list[bytes]):
        self.name = name  # the file name every message starts with
        self.folder = folder  # the folder relative references resolve from
        self.here = here  # the file's absolute path (embedded images are named after it)
        self.gltf = gltf
        self.buffers = buffers
        self._images: dict[int, tuple] = {}
        self.placements: dict[int, tuple] = {}  # node -> (t, q, s), checked (gltf_transforms)
        self.matrices: dict[int, object] = {}  # node -> its local 4x4

    def fail(self, where: str, what: str):
        """Raise the one-line ``ValueError`` ``"<file>: <where>: <what>"``."""
        raise ValueError(f"{self.name}: {where}: {what}")

    def index(self, value, key: str, where: str, *, optional: bool = False):
        """``value`` as an index into the top-level array ``key``; None when absent and
        ``optional``; else ``"nodes[3].mesh: 9 is out of range"``."""
        if value is None and optional:
            return None
        items = getattr(self.gltf, key) or []
        if not _is_index(value):
            self.fail(where, f"{value!r} is not an index into {key}")
        if not 0 <= value < len(items):
            self.fail(where, f"{value} is out of range")
        return value

    def image_bytes(self, n: int) -> tuple[bytes | None, str | None, bool]:
        """``(bytes, reason, embedded)`` of ``images[n]``: the file's bytes, or None and why
        it cannot be used; ``embedded`` is True for a ``bufferView`` or ``data:`` image.
        Each image is read once."""
        got = self._images.get(n)
        if got is None:
            got = self._images[n] = self._image_bytes(n)
        return got

    def _image_bytes(self, n: int) -> tuple[bytes | None, str | None, bool]:
        image = self.gltf.images[n]
        where = f"images[{n}]"
        uri = image.uri
        if isinstance(uri, str) and uri.startswith("data:"):
            try:
                return _data_uri(uri, f"{where}.uri"), None, True
            except ValueError as exc:
                return None, f"{self.name}: {exc}", True
        if isinstance(uri, str):
            ref = urllib.parse.unquote(uri)
            try:
                real = check_readable(ref, "image", within=self.folder, confine=False)
                return read_bytes(real, label="image file"), None, False
            except ValueError as exc:
                return None, f"{self.name}: {where}.uri: {exc}", False
        view = image.bufferView
        if view is None:
            return None, f"{self.name}: {where}: has neither a uri nor a bufferView", True
        try:
            self.index(view, "bufferViews", f"{where}.bufferView")
            data = self.view_bytes(view)
        except ValueError as exc:
            return None, str(exc), True
        return bytes(data), None, True

    def view_bytes(self, v: int) -> memoryview:
        """The bytes of ``bufferViews[v]`` (checked to lie inside its buffer)."""
        view = self.gltf.bufferViews[v]
        where = f"bufferViews[{v}]"
        b = self.index(view.buffer, "buffers", f"{where}.buffer")
        start = view.byteOffset or 0
        length = view.byteLength
        if not _is_index(start) or start < 0:
            self.fail(f"{where}.byteOffset", f"{start!r} is not a byte offset")
        if not _is_index(length) or length < 1:
            self.fail(f"{where}.byteLength", f"{length!r} is not a byte length")
        have = len(self.buffers[b])
        if start + length > have:
            self.fail(where, f"byteOffset {start} + byteLength {length} is past the end of "
                             f"buffers[{b}] ({have} bytes)")
        return memoryview(self.buffers[b])[start:start + length]


def _data_uri(uri: str, where: str) -> bytes:
    """The bytes of a base64 ``data:`` URI, its size checked before it is decoded."""
    head, comma, body = uri.partition(",")
    if not comma or not head.endswith(";base64"):
        raise ValueError(f"{where}: a data URI that is not base64")
    size = len(body) * 3 // 4
    if size > MAX_DATA_URI_BYTES:
        raise ValueError(f"{where}: data URI of {size_text(size)} exceeds the "
                         f"{size_text(MAX_DATA_URI_BYTES)} limit")
    try:
        return base64.b64decode(body, validate=True)
    except (binascii.Error, ValueError):
        raise ValueError(f"{where}: a data URI that is not valid base64") from None


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text[:200] or type(exc).__name__


def _parse(data: bytes, name: str, glb: bool):
    """pygltflib's ``GLTF2`` of the file's bytes (``gltf_model``: its classes, built directly)."""
    from .gltf_model import decode, split_glb

    def fail(where, what):
        raise ValueError(f"{name}: {where}: {what}")

    if glb and data[:4] != b"glTF":
        raise ValueError(f"{name}: not a GLB file (no 'glTF' header)")
    if glb and len(data) >= 12 and struct.unpack_from("<I", data, 8)[0] > len(data):
        raise ValueError(f"{name} is truncated: its header says "
                         f"{struct.unpack_from('<I', data, 8)[0]} bytes, the file has {len(data)}")
    binary = None
    if glb:
        tree, binary = split_glb(data, fail)
    else:
        try:
            tree = json.loads(data.decode("utf-8-sig"))
        except (ValueError, UnicodeDecodeError, RecursionError) as exc:
            raise ValueError(f"{name}: not a valid glTF file ({_one_line(exc)})") from None
    try:
        gltf = decode(tree, fail)
    except (TypeError, RecursionError) as exc:
        raise ValueError(f"{name}: not a valid glTF file ({_one_line(exc)})") from None
    if binary is not None:
        gltf.set_binary_blob(binary)
    return gltf


def _load_buffers(src: GltfSource, glb: bool) -> None:
    total, files = 0, {}
    for i, buf in enumerate(src.gltf.buffers or []):
        where = f"buffers[{i}]"
        uri, counted = buf.uri, False
        if uri is None:
            blob = src.gltf.binary_blob() if glb and i == 0 else None
            if blob is None:
                src.fail(where, "has no uri and is not a GLB's BIN chunk")
            data = bytes(blob)
        elif uri.startswith("data:"):
            try:
                data = _data_uri(uri, f"{where}.uri")
            except ValueError as exc:
                raise ValueError(f"{src.name}: {exc}") from None
        else:
            ref = urllib.parse.unquote(uri)
            try:
                real = check_readable(ref, "buffer", within=src.folder)
                size = os.stat(real).st_size
            except (ValueError, OSError) as exc:
                src.fail(f"{where}.uri", str(exc))
            if real in files:  # (one file named by several buffers is read once)
                data, counted = files[real], True
            else:
                if total + size > MAX_DECOMPRESSED_BYTES:  # (before reading it)
                    src.fail(where, f"the buffers come to more than the "
                                    f"{size_text(MAX_DECOMPRESSED_BYTES)} limit")
                try:
                    data = files[real] = read_bytes(real, label="buffer file")
                except ValueError as exc:
                    src.fail(f"{where}.uri", str(exc))
        length = buf.byteLength
        if not _is_index(length) or length < 1:
            src.fail(f"{where}.byteLength", f"{length!r} is not a byte length")
        if len(data) < length:
            src.fail(where, f"byteLength {length} but the data has {len(data)} bytes")
        total += 0 if counted else len(data)
        if total > MAX_DECOMPRESSED_BYTES:
            src.fail(where, f"the buffers come to more than the "
                            f"{size_text(MAX_DECOMPRESSED_BYTES)} limit")
        src.buffers.append(data)


def open_gltf(path, *, within=None) -> GltfSource:
    """Check, read and parse the glTF or GLB file ``path`` and load its buffers.

    Raises ``ValueError`` (one line naming the file) for a file that may not be read, is not
    glTF 2.0, requires an unsupported extension, or whose buffers are missing or too large."""
    given = Path(os.fspath(path))
    name = given.name
    real = check_readable(path, "mesh", within=within)
    suffix = given.suffix.lower()
    if suffix not in (".gltf", ".glb"):
        raise ValueError(f"{name}: not a glTF file (suffix {suffix or '(none)'})")
    here = Path(os.path.abspath(given if within is None else Path(within) / given))
    data = read_bytes(real, label="mesh file")
    gltf = _parse(data, name, suffix == ".glb" or data[:4] == b"glTF")
    src = GltfSource(name, here.parent, here, gltf, [])
    version = getattr(gltf.asset, "version", None) if gltf.asset is not None else None
    if not isinstance(version, str) or not version.startswith("2."):
        src.fail("asset.version", f"{version!r} is not glTF 2.x")
    for ext in gltf.extensionsRequired or []:
        if ext not in SUPPORTED_EXTENSIONS:
            src.fail("extensionsRequired", f"{ext} is not supported")
    _load_buffers(src, suffix == ".glb" or data[:4] == b"glTF")
    return src
