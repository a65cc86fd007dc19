"""Which files a scene may make Frustum read, and reading them without hanging or exploding.

The rule (see also ``renderer.geometry.load``):

* Only **regular files** are read: never a FIFO, a device, a socket or a folder, nor a symlink
  to one.  The file is ``os.stat``-ed before it is opened, and opened with ``O_NONBLOCK`` and
  ``fstat``-ed again, so a FIFO swapped in between cannot block either.
* Only files of the **types Frustum knows**, by suffix: meshes (``MESH_SUFFIXES``), images
  (``IMAGE_SUFFIXES``), OBJ materials (``.mtl``) and glTF buffers (``.bin``).
* No file over ``MAX_MESH_FILE_BYTES``; archive-based meshes (3MF) are opened as zips first and
  refused when their members declare more than ``MAX_DECOMPRESSED_BYTES`` in all; a mesh and the
  files it references may not come to more than ``MAX_DECOMPRESSED_BYTES`` either.
* Files **referenced by a mesh** (OBJ ``mtllib`` and ``map_*``, glTF/GLB ``buffers[].uri`` and
  ``images[].uri``, PLY ``TextureFile``) resolve relative to the mesh's folder; URLs are refused.
  Materials and buffers must stay inside that folder (after symlinks are resolved).  **Texture
  images may be anywhere** (exported models commonly put ``model/`` beside ``../textures/``, and
  a scene file may name an image anywhere too): they are still only regular image files within
  the size limit.  A reference that does not exist is skipped (the mesh loads without that
  texture or material), except a glTF buffer, without which there is no mesh; an image that is
  refused (a FIFO, a device, too large) is skipped as well -- the mesh imports untextured and
  ``mesh_images`` says why in one line.

``check_readable(path, kinds)`` applies the first three rules and returns the resolved absolute
path, or raises ``ValueError`` with one line such as ``mesh file 'a.obj' is a FIFO, not a regular
file``; the scene loader calls it for every file a scene names.  ``read_bytes`` reads a checked
file; ``mesh_references`` lists what a mesh file refers to; ``GuardedResolver`` is the trimesh
resolver that applies the same checks to every file trimesh itself asks for.
"""

from __future__ import annotations

import io
import json
import os
import re
import stat
import struct
import urllib.parse
import zipfile
from pathlib import Path

from ..scene.fileio import not_regular
from .limits import MAX_ARCHIVE_MEMBERS, MAX_DECOMPRESSED_BYTES, MAX_MESH_FILE_BYTES, MAX_REFERENCES, MB

__all__ = ["MESH_SUFFIXES", "IMAGE_SUFFIXES", "KINDS", "check_readable", "read_bytes",
           "check_archive", "mesh_references", "check_references", "GuardedResolver"]

#: the suffixes of mesh files (the import dialog's filter): an ASCII STL is a ``.stl`` too
#: (trimesh's "stl_ascii" is its exporter's name for it, no suffix a file has)
MESH_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf", ".3mf", ".dae")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".gif", ".tif", ".tiff", ".webp")

#: kind -> the suffixes a file of that kind may have
KINDS = {
    "mesh": MESH_SUFFIXES,
    "image": IMAGE_SUFFIXES,
    "material": (".mtl",),
    "buffer": (".bin",),
    "scene": (".json",),
}
REFERENCE_KINDS = ("image", "material", "buffer")


def _kinds(kinds) -> tuple[str, ...]:
    if kinds is None:
        return ()
    kinds = (kinds,) if isinstance(kinds, str) else tuple(kinds)
    for k in kinds:
        if k not in KINDS:
            raise ValueError(f"unknown file kind {k!r} (known: {', '.join(KINDS)})")
    return kinds


def _label(kinds) -> str:
    return f"{kinds[0]} file" if len(kinds) == 1 else "file"


def check_readable(path, kinds=("mesh",), *, within=None, max_bytes: int = MAX_MESH_FILE_BYTES,
                   shown: str | None = None, confine: bool = True) -> Path:
    """Check that ``path`` is a file Frustum may read and return its resolved absolute path.

    Parameters
    ----------
    path : str or os.PathLike
        The file, as the scene (or the user) names it.  Relative names are relative to ``within``
        when it is given, else to the working folder.
    kinds : str or sequence of str or None
        Kinds of file acceptable here (keys of ``KINDS``: mesh, image, material, buffer, scene);
        the suffix must be one of theirs.  ``None`` accepts any suffix.
    within : str or os.PathLike, optional
        The folder relative names resolve from (a mesh's references: the mesh's folder), which
        the resolved file must lie inside unless ``confine`` is false.
    confine : bool
        With ``within``: refuse a file outside that folder (materials and buffers); false for a
        mesh's texture images, which may be in a sibling folder (``../textures/``).
    max_bytes : int
        Largest size accepted.
    shown : str, optional
        The name the messages give the file (a scene's texture images: the bare file name, as
        the image decoder's messages have it); ``path`` as given when omitted.

    Raises
    ------
    ValueError
        One line naming the file and why: ``does not exist``, ``is a folder``, ``is a FIFO, not a
        regular file``, ``is a device, not a regular file``, ``is larger than the 512 MB limit``,
        ``unknown mesh type '.xyz'``, ``is outside the folder ...``.
    """
    kinds = _kinds(kinds)
    label = _label(kinds)
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"{label} name must be a string, got {path!r}")
    text = os.fspath(path)
    if not text.strip():
        raise ValueError(f"{label} name is empty")
    if "\0" in text:
        raise ValueError(f"{label} name {text!r} contains a NUL character")
    p = Path(text)
    if shown is not None:
        text = shown
    suffix = p.suffix.lower()
    allowed = tuple(s for k in kinds for s in KINDS[k])
    what = " or ".join(kinds)
    unknown = ValueError(f"{label} {text!r}: unknown {what} type {suffix or '(no suffix)'} "
                         f"(known: {', '.join(allowed)})") if kinds and suffix not in allowed else None
    if within is not None:
        root = Path(os.path.realpath(within))
        if len(urllib.parse.urlparse(os.fspath(path)).scheme) > 1:  # (one letter: a Windows drive)
            raise ValueError(f"{label} {text!r} is a URL; only file names are read")
        p = root / p
        real = Path(os.path.realpath(p))
        if confine and not real.is_relative_to(root):
            raise ValueError(f"{label} {text!r} is outside the folder {str(root)!r}")
    try:
        st = _stat(p, label, text)
    except ValueError:
        if unknown is not None:
            raise unknown from None
        raise
    _check_mode(st, label, text)  # a folder or FIFO says so, whatever its name
    if unknown is not None:
        raise unknown
    if st.st_size > max_bytes:
        raise ValueError(f"{label} {text!r} is larger than the {max_bytes // MB} MB limit "
                         f"({st.st_size / MB:,.0f} MB)")
    return Path(os.path.realpath(p))


def _stat(p, label: str, text: str):
    try:
        return os.stat(p)
    except FileNotFoundError:
        if os.path.lexists(p):
            raise ValueError(f"{label} {text!r} is a broken symlink") from None
        raise ValueError(f"{label} {text!r} does not exist") from None
    except NotADirectoryError:
        raise ValueError(f"{label} {text!r} does not exist") from None
    except PermissionError:
        raise ValueError(f"{label} {text!r} cannot be read (permission denied)") from None
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise ValueError(f"{label} {text!r} cannot be read ({reason})") from None


def _check_mode(st, label: str, text: str) -> None:
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"{label} {text!r} is {not_regular(st.st_mode)}")


def read_bytes(path, *, max_bytes: int = MAX_MESH_FILE_BYTES, label: str = "file") -> bytes:
    """The contents of a regular file, opened without blocking and never more than ``max_bytes``.

    Call ``check_readable`` first for its messages; this re-checks the opened file itself, so a
    file replaced by a FIFO or a device after the check is refused instead of blocking."""
    text = os.fspath(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(text, flags)
    except OSError as exc:
        raise ValueError(f"{label} {text!r} cannot be read ({exc.strerror or exc})") from None
    try:
        st = os.fstat(fd)
        _check_mode(st, label, text)
        if st.st_size > max_bytes:
            raise ValueError(f"{label} {text!r} is larger than the {max_bytes // MB} MB limit")
        chunks, total = [], 0
        while True:
            chunk = os.read(fd, min(1 << 24, max_bytes + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            if total > max_bytes:
                raise ValueError(f"{label} {text!r} is larger than the {max_bytes // MB} MB limit")
    except OSError as exc:
        raise ValueError(f"{label} {text!r} cannot be read ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    return b"".join(chunks)


def check_archive(data: bytes, name: str, *, max_total: int = MAX_DECOMPRESSED_BYTES,
                  must_be_zip: bool = True) -> None:
    """Refuse a zip-based mesh whose members declare too much, or (``must_be_zip``, for 3MF)
    that is not a zip.  A DAE is checked with ``must_be_zip=False``: pycollada unpacks any DAE
    that happens to be a zip (a ZAE), so a zip bomb named ``.dae`` is refused here too.

    Python's ``zipfile`` never inflates a member past its declared size, so checking the
    declarations before trimesh extracts anything bounds the memory extraction can take."""
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            infos = z.infolist()
    except (zipfile.BadZipFile, zipfile.LargeZipFile, OSError, ValueError, EOFError) as exc:
        if not must_be_zip:
            return
        raise ValueError(f"mesh file {name!r} is not a valid zip archive ({exc})") from None
    if len(infos) > MAX_ARCHIVE_MEMBERS:
        raise ValueError(f"mesh file {name!r} has {len(infos):,} archive members, more than the "
                         f"{MAX_ARCHIVE_MEMBERS:,} limit")
    total = sum(max(0, i.file_size) for i in infos)
    if total > max_total:
        raise ValueError(f"mesh file {name!r} expands to {total / MB:,.0f} MB, more than the "
                         f"{max_total // MB} MB decompressed limit")


# references -----------------------------------------------------------------------------------

def _decode(data: bytes) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


_MTLLIB = re.compile(rb"^[ \t]*mtllib[ \t]+([^\r\n]*)", re.MULTILINE)
_MAP = re.compile(rb"^[ \t]*(?:map_\w+|bump|disp|decal|norm|refl)[ \t]+([^\r\n]*)",
                  re.MULTILINE | re.IGNORECASE)


def _obj_refs(data: bytes) -> list[tuple[str, str]]:
    """An OBJ's material libraries; scanned as bytes (a 512 MB OBJ is never split into lines)."""
    refs = []
    first = data.find(b"mtllib")  # what trimesh reads: the rest of the line after the first 'mtllib'
    if first >= 0:
        end = min((k for k in (data.find(b"\n", first), data.find(b"\r", first)) if k >= 0),
                  default=len(data))
        refs.append((_decode(data[first + 6:end]).strip(), "material"))
    for m in _MTLLIB.finditer(data):
        refs += [(n, "material") for n in _decode(m.group(1)).split()]
    return refs


def _mtl_refs(data: bytes) -> list[tuple[str, str]]:
    """A material library's texture maps: the whole rest of the line (trimesh's reading) and
    its last word (the usual reading, after options such as ``-s 1 1 1``)."""
    refs = []
    for m in _MAP.finditer(data):
        rest = _decode(m.group(1)).strip()
        if rest:
            refs.append((rest, "image"))
            last = rest.split()[-1]
            if last != rest:
                refs.append((last, "image"))
    return refs


def _gltf_json_refs(tree) -> list[tuple[str, str, bool]]:
    refs = []
    if not isinstance(tree, dict):
        return refs
    for key, kind, required in (("buffers", "buffer", True), ("images", "image", False)):
        items = tree.get(key)
        if not isinstance(items, list):
            continue
        for item in items:
            uri = item.get("uri") if isinstance(item, dict) else None
            if isinstance(uri, str) and not uri.startswith("data:"):
                refs.append((urllib.parse.unquote(uri), kind, required))
                if uri != urllib.parse.unquote(uri):
                    refs.append((uri, kind, False))
    return refs


def _glb_json(data: bytes):
    if len(data) < 20 or data[:4] != b"glTF":
        return None
    length, ctype = struct.unpack_from("<II", data, 12)
    if ctype != 0x4E4F534A or length > len(data) - 20:
        return None
    try:
        return json.loads(data[20:20 + length])
    except (ValueError, RecursionError):
        return None


def mesh_references(name: str, data: bytes) -> list[tuple[str, str, bool]]:
    """``(reference, kind, required)`` for every file the mesh ``name`` with contents ``data`` names.

    Only what the file names directly: an OBJ's materials, a glTF's buffers and images, a PLY's
    texture.  Materials name images in turn (``check_references`` follows them)."""
    suffix = Path(name).suffix.lower()
    if suffix == ".obj":
        return [(r, k, False) for r, k in _obj_refs(data)]
    if suffix == ".gltf":
        try:
            tree = json.loads(data)
        except (ValueError, RecursionError):
            return []  # trimesh will say what is wrong with it
        return _gltf_json_refs(tree)
    if suffix == ".glb":
        return _gltf_json_refs(_glb_json(data))
    if suffix == ".ply":
        head = data[: data.find(b"end_header")] if b"end_header" in data else data[:65536]
        return [(m.group(1).strip(), "image", False)
                for m in re.finditer(r"texturefile([^\n]*)", _decode(head), re.IGNORECASE)]
    return []


def check_references(mesh_path: Path, data: bytes) -> list[Path]:
    """Check every file the mesh at ``mesh_path`` (contents ``data``) references; their paths.

    Raises ``ValueError`` naming the mesh and the reference for anything ``check_readable``
    refuses, or for a missing required reference; missing optional references are skipped."""
    root = Path(os.path.realpath(Path(os.path.abspath(mesh_path)).parent))
    todo = mesh_references(mesh_path.name, data)
    seen, found, total = set(), [], len(data)
    while todo:
        ref, kind, required = todo.pop(0)
        if not ref or (ref, kind) in seen:
            continue
        seen.add((ref, kind))
        if len(seen) > MAX_REFERENCES:
            raise ValueError(f"mesh file {mesh_path.name!r} references more than {MAX_REFERENCES} files")
        if not required and not os.path.lexists(root / ref):
            continue
        try:
            real = check_readable(ref, kind, within=root, confine=kind != "image")
        except ValueError as exc:
            if kind == "image":  # skipped: the mesh loads untextured (mesh_images says why)
                continue
            raise ValueError(f"mesh file {mesh_path.name!r}: {exc}") from None
        if real not in found:
            found.append(real)
            total += real.stat().st_size
            if total > MAX_DECOMPRESSED_BYTES:
                raise ValueError(f"mesh file {mesh_path.name!r} and the files it references come to "
                                 f"more than the {MAX_DECOMPRESSED_BYTES // MB} MB limit")
        if kind == "material":
            mtl = read_bytes(real, label="material file")
            todo += [(r, k, False) for r, k in _mtl_refs(mtl)]
    return found


def GuardedResolver(mesh_path):
    """A trimesh resolver rooted at the mesh's folder that reads only files ``check_readable``
    allows (kinds image, material, buffer; materials and buffers inside that folder, images
    anywhere), never blocking, never writing; a refused image is treated as missing."""
    from trimesh.resolvers import FilePathResolver

    class _Guarded(FilePathResolver):
        def __init__(self, source):
            super().__init__(source)
            self.root = Path(os.path.realpath(self.parent))
            self.total = 0  # bytes handed to trimesh: one buffer named 100 times counts 100 times

        def keys(self):
            return iter(())  # never walk the folder

        def namespaced(self, namespace):
            raise ValueError(f"mesh references into {namespace!r} are not supported")

        def get(self, name):
            name = str(name)
            for candidate in (name.strip(), name.strip().lstrip("/"), os.path.split(name)[-1]):
                if candidate and os.path.lexists(self.root / candidate):
                    image = Path(candidate).suffix.lower() in IMAGE_SUFFIXES
                    try:
                        real = check_readable(candidate, REFERENCE_KINDS, within=self.root,
                                              confine=not image)
                    except ValueError:
                        if image:  # as if it were missing: the mesh loads untextured
                            raise FileNotFoundError(name) from None
                        raise
                    data = read_bytes(real)
                    self.total += len(data)
                    if self.total > MAX_DECOMPRESSED_BYTES:
                        raise ValueError(f"the files the mesh references come to more than the "
                                         f"{MAX_DECOMPRESSED_BYTES // MB} MB limit")
                    return data
            raise FileNotFoundError(name)

        def write(self, name, data):
            raise ValueError("mesh import never writes files")

    return _Guarded(str(mesh_path))
