"""Textures in the scene file (format version 2): how a ``Texture`` is written and read back.

A ``texture`` node is written like any node (every field, one key each); a geometry's own
texture is written inline under the geometry's ``"texture"`` key, as its own material is.  The
``image`` is written

* as is when it is a built-in image (``builtin:checkerboard``);
* as a path relative to the folder of the scene file, exactly as a mesh ``file`` is (absolute
  when no relative path exists, another drive on Windows); read back relative to the scene
  file's folder and kept absolute in memory;
* with the image file's bytes as base64 under ``"data"`` when ``embed`` is true, or when the
  image cannot be read back from a file of its own: an image inside a GLB
  (``model.glb#image0``), or an image file that is gone (or is no longer a readable regular
  file) while the texture still holds its bytes -- unticking ``embed`` must not throw the
  picture away; ``texture_dict`` reports those textures (``kept``) and ``save_scene`` says so
  in one warning line each.
  ``data`` is decoded strictly (``validate=True``) and may not exceed
  ``MAX_EMBEDDED_IMAGE_BYTES``; a bad ``data`` refuses the file like any bad field.  (An
  autosave, ``app.recovery``, keeps large bytes in side files instead: its reader hands them
  over as ``bytes``, which no JSON file can give.)

What saves, loads: ``MAX_EMBEDDED_IMAGE_BYTES`` is the largest image whose base64 (4/3 of it)
fits the scene-file limit (``MAX_SCENE_FILE_BYTES``, 256 MiB: 192 MiB of image), and
``save_scene`` refuses, before anything is written, an embedded image over it
(``check_embedded_sizes``) or a file text over the scene-file limit.

A missing or corrupt image does not refuse the file: the scene loads, the texture resolves to
the placeholder, and the loader reports one warning line per broken texture
(``check_images``).  Image files a scene names are checked as mesh files are
(``renderer.geometry.files.check_readable``: regular files of an image type, bounded in size,
never a FIFO or a device) and read once by the loader, which hands the bytes to the texture
(``Texture.attach_data``), so nothing later opens a file the check refused.
"""

from __future__ import annotations

import base64
import binascii
import os
import stat
from pathlib import Path

from .fields import fields_of, quote
from .limits import MAX_SCENE_FILE_BYTES
from .texture import BUILTIN_PREFIX, Texture

__all__ = ["MAX_EMBEDDED_IMAGE_BYTES", "texture_dict", "texture_values", "attach_embedded",
           "check_images", "embeds_data", "check_embedded_sizes", "kept_warnings"]

MB = 1024 * 1024
#: the decoded bytes of one embedded image: the most whose base64 fits a scene file
MAX_EMBEDDED_IMAGE_BYTES = MAX_SCENE_FILE_BYTES // 4 * 3


def _relative(ref: str, base_dir: Path | None) -> str:
    if ref.startswith(BUILTIN_PREFIX):
        return ref
    src = Path(ref)
    if base_dir is not None and src.is_absolute():
        try:
            src = Path(os.path.relpath(src, base_dir))
        except ValueError:  # another drive
            pass
    return src.as_posix()


def _readable_as_file(ref: str) -> bool:
    """True when the image can be read back from its own file (not ``model.glb#image0``)."""
    from ..geometry.files import IMAGE_SUFFIXES

    return Path(ref).suffix.lower() in IMAGE_SUFFIXES


def _file_usable(ref: str) -> bool:
    """True when the image file ``ref`` is there to be read back: a readable regular file."""
    try:
        st = os.stat(ref)
    except (OSError, ValueError):
        return False
    return stat.S_ISREG(st.st_mode) and os.access(ref, os.R_OK)


def embeds_data(tex: Texture) -> str | None:
    """Why ``tex``'s bytes go into the scene file: ``"embed"`` (asked for), ``"inside"`` (an
    image inside another file, ``model.glb#image0``), ``"gone"`` (the image file is missing or
    not a readable regular file, and the bytes are all that is left), or None (not written)."""
    ref = tex.image
    if tex.data is None or ref.startswith(BUILTIN_PREFIX):
        return None
    if tex.embed:
        return "embed"
    if not _readable_as_file(ref):
        return "inside"
    if not _file_usable(ref):
        return "gone"
    return None


def _size(n: int) -> str:
    return f"{n / MB:,.1f} MB" if n >= MB // 10 else f"{n:,} bytes"


def _textures(nodes):
    """The textures of ``nodes``: texture nodes and geometries' own textures."""
    from .geometry import Geometry

    for n in nodes:
        if isinstance(n, Texture):
            yield n
        elif isinstance(n, Geometry) and n.texture is not None:
            yield n.texture


def check_embedded_sizes(nodes) -> None:
    """``ValueError`` (one line naming the texture, the image's size and the limit) for the
    first texture of ``nodes`` whose bytes would be embedded and are over
    ``MAX_EMBEDDED_IMAGE_BYTES``: a file holding it could never be opened again."""
    limit = MAX_EMBEDDED_IMAGE_BYTES
    for tex in _textures(nodes):
        why = embeds_data(tex)
        if why is not None and len(tex.data) > limit:
            hint = ("; untick 'embed' to refer to the image file instead" if why == "embed" else
                    " (it has no image file of its own to refer to)")
            raise ValueError(
                f"texture {quote(tex.name, 60)}: its image ({os.path.basename(tex.image) or tex.image}) is "
                f"{_size(len(tex.data))}, larger than the {_size(limit)} limit for an image embedded "
                f"in a scene file{hint}")


def kept_warnings(file_name: str, kept) -> list[str]:
    """One line for each texture of ``kept`` (see ``texture_dict``) saved into ``file_name``."""
    return [f"{file_name}: texture {quote(tex.name, 60)}: its image file "
            f"{quote(os.path.basename(tex.image) or tex.image, 80)} is gone, so its image is "
            "kept in the scene file although 'embed' is off" for tex in kept]


def texture_dict(tex: Texture, base_dir: Path | None, *, with_name: bool = True,
                 kept: list | None = None, side=None) -> dict:
    """Every field of ``tex`` (``name`` and ``visible`` too when ``with_name``), the image
    relative to ``base_dir``, and ``data`` when the bytes must travel with the file
    (``embeds_data``); a texture whose bytes are kept only because its image file is gone is
    appended to ``kept`` (if given).

    ``side`` (the autosave's hook, never a scene file's) is called with such a texture and
    returns the name of a file of its own that will hold its bytes, written as ``data_file``
    instead of ``data``, or None to embed them as usual."""
    own = tex.__dict__
    out = {}
    for k, f in fields_of(Texture).items():
        if not with_name and k in ("name", "visible"):
            continue
        v = own.get(f.attr, f.default)
        out[k] = list(v) if type(v) is tuple else v
    ref = out["image"]
    out["image"] = _relative(ref, base_dir)
    why = embeds_data(tex)
    if why is not None:
        name = side(tex) if side is not None else None
        if name is not None:
            out["data_file"] = name
        else:
            out["data"] = base64.b64encode(tex.data).decode("ascii")
        if why == "gone" and kept is not None:
            kept.append(tex)
    return out


def texture_values(d: dict, base_dir: Path | None) -> dict:
    """``d``'s values with a relative ``image`` made absolute against ``base_dir`` (the field's
    own check then validates it); ``data`` is left for ``attach_embedded``."""
    values = {k: v for k, v in d.items() if k != "data"}
    ref = values.get("image")
    if isinstance(ref, str) and ref and "\0" not in ref and not ref.startswith(BUILTIN_PREFIX):
        p = Path(ref)
        if not p.is_absolute() and base_dir is not None:
            p = base_dir / p
        values["image"] = os.path.abspath(p)
    return values


def attach_embedded(tex: Texture, d: dict, where) -> None:
    """Give ``tex`` the bytes under ``d["data"]`` (if any); ``ValueError`` naming ``where``
    when they are not strict base64 or too large."""
    if "data" not in d:
        return
    text = d["data"]
    if isinstance(text, bytes):  # an autosave's side file, put in by its reader (JSON has no bytes)
        if tex.image.startswith(BUILTIN_PREFIX) or not text:
            raise ValueError(f"{where}: texture image bytes given for {quote(tex.image)} are "
                             "empty or for a built-in image")
        tex.attach_data(text)
        return
    if not isinstance(text, str):
        raise ValueError(f"{where}: texture 'data' must be a base64 string, got {quote(text)}")
    limit = MAX_EMBEDDED_IMAGE_BYTES
    too_large = ValueError(f"{where}: texture 'data' is larger than the {_size(limit)} limit "
                           "for an embedded image")
    if len(text) > (limit + 2) // 3 * 4:
        raise too_large
    if tex.image.startswith(BUILTIN_PREFIX):
        raise ValueError(f"{where}: texture 'data' given for the built-in image {quote(tex.image)}")
    try:
        raw = base64.b64decode(text.encode("ascii"), validate=True)
    except (binascii.Error, ValueError, UnicodeEncodeError):
        raise ValueError(f"{where}: texture 'data' is not valid base64") from None
    if not raw:
        raise ValueError(f"{where}: texture 'data' is empty")
    if len(raw) > limit:  # (the text's length bounds the bytes only to a multiple of 3)
        raise too_large
    tex.attach_data(raw)


def check_images(textures, origin: str, base_dir: Path | None = None) -> list[str]:
    """Read and decode the image of each ``(where, texture)``; one warning line for each one
    that cannot be used (the texture then resolves to the placeholder).  A file is named as
    the scene file refers to it (relative to ``base_dir``), so the line says which folder."""
    from ..geometry.files import check_readable, read_bytes

    warnings, cache = [], {}
    for where, tex in textures:
        ref = tex.image
        if ref.startswith(BUILTIN_PREFIX):
            continue
        problem = None
        if tex.data is None:
            try:
                data = cache.get(ref)
                if data is None:
                    # as the file names it ("img/brick.png"): it may hold several "brick.png"
                    real = check_readable(ref, "image", shown=_relative(ref, base_dir))
                    data = cache[ref] = read_bytes(real, label="image file")
                tex.attach_data(data)
            except ValueError as exc:
                problem = str(exc)
        if problem is None:
            problem = tex.error
        else:
            tex.mark_unusable(problem)  # never open the refused file
        if problem:
            line = " ".join(problem.split())
            warnings.append(f"{origin}: {where}: {line[:300]} (the texture shows the placeholder)")
    return warnings

