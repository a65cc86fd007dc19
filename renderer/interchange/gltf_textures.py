"""Frustum ``Texture`` nodes as glTF textures, samplers and images.

One glTF texture per ``Texture`` node, one sampler per distinct (wrap, filter) combination, one
image per distinct picture.  Wrap modes map as OpenGL names them (``repeat`` 10497,
``clamp_to_edge`` 33071, ``mirrored_repeat`` 33648); the course's ``clamp`` and
``clamp_to_border`` have no glTF form and are written as ``clamp_to_edge`` with a note.  Filters
are OpenGL's enums (9728 nearest ... 9987 linear_mipmap_linear).

Images are written as they are when they are PNG or JPEG files (the bytes the texture holds or
its file's bytes, unchanged); any other format, and the built-in procedural images
(``builtin:NAME``), are encoded as PNG with Pillow from the decoded pixels (flipped: Frustum keeps
OpenGL's bottom-up rows, a PNG stores the top row first).  In a .glb they go into the binary
chunk; beside a .gltf they are files named after the output and the image.  A texture whose image
cannot be used (missing, corrupt) is left out with a note, and its geometry exported untextured,
as the renderer would draw the placeholder instead.
"""

from __future__ import annotations

import io
import os
import re
from urllib.parse import quote

import numpy as np
import pygltflib as g

from ..scene.texture import BUILTIN_PREFIX
from .gltf_buffers import BufferBuilder

__all__ = ["TextureWriter", "image_bytes", "file_name", "WRAP", "MAG", "MIN"]

WRAP = {"repeat": 10497, "clamp_to_edge": 33071, "mirrored_repeat": 33648, "clamp": 33071,
        "clamp_to_border": 33071}
MAG = {"nearest": 9728, "linear": 9729}
MIN = {"nearest": 9728, "linear": 9729, "nearest_mipmap_nearest": 9984, "linear_mipmap_nearest": 9985,
       "nearest_mipmap_linear": 9986, "linear_mipmap_linear": 9987}


def _mime(data: bytes) -> str | None:
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return "image/png"
    if data[:3] == b"\xff\xd8\xff":
        return "image/jpeg"
    return None


def _png(image) -> bytes:
    from PIL import Image as PILImage

    px = np.ascontiguousarray(np.flipud(image.pixels))
    im = PILImage.fromarray(px, "RGBA" if px.shape[2] == 4 else "RGB")
    out = io.BytesIO()
    im.save(out, format="PNG")
    return out.getvalue()


def image_bytes(tex):
    """``(name, bytes, mime type)`` of the picture ``tex`` shows, as PNG or JPEG (see the
    module docstring), or a one-line reason why it cannot be written."""
    ref = tex.image
    if ref.startswith(BUILTIN_PREFIX):
        return ref[len(BUILTIN_PREFIX):], _png(tex.resolve()), "image/png"
    err = tex.error
    if err:
        return err
    name = os.path.splitext(os.path.basename(ref.split("#")[0]))[0] or "image"
    data = tex.data
    if data is None:
        from ..imaging import read_image_file

        try:
            data = read_image_file(ref)
        except (ValueError, OSError) as exc:
            return " ".join(str(exc).split())
    mime = _mime(data)
    if mime is None:  # BMP, TGA, ...: glTF takes PNG and JPEG only
        data, mime = _png(tex.resolve()), "image/png"
    return name, data, mime


def file_name(stem: str, name: str, mime: str, taken: set) -> str:
    """A file name ``STEM_NAME.png`` (or .jpg) for an image beside an exported file, safe in a
    URI and not in ``taken`` (which gets it)."""
    safe = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or "image"
    ext = ".png" if mime == "image/png" else ".jpg"
    base = f"{stem}_{safe}"
    candidate, n = base + ext, 1
    while candidate in taken:
        n += 1
        candidate = f"{base}_{n}{ext}"
    taken.add(candidate)
    return candidate


class TextureWriter:
    """Adds textures to ``doc``; ``files`` (for a .gltf) collects ``(file name, bytes)``."""

    def __init__(self, doc: g.GLTF2, buffers: BufferBuilder, notes: list, *, stem: str | None):
        self.doc, self.buffers, self.notes = doc, buffers, notes
        self.stem = stem  # None: images go into the buffer (.glb)
        self.files: list[tuple[str, bytes]] = []
        self._textures: dict[str, int | None] = {}
        self._samplers: dict[tuple, int] = {}
        self._images: dict[tuple, int] = {}
        self._names: set[str] = set()

    def texture(self, tex) -> int | None:
        """The glTF texture index for the ``Texture`` node ``tex`` (None: it cannot be written)."""
        if tex.id in self._textures:
            return self._textures[tex.id]
        image = self._image(tex)
        index = None
        if image is not None:
            for mode in (tex.wrap_s, tex.wrap_t):
                if mode in ("clamp", "clamp_to_border"):
                    self.notes.append(f"texture {tex.name!r}: wrap mode {mode} has no glTF form "
                                      "(written as clamp_to_edge)")
                    break
            key = (WRAP[tex.wrap_s], WRAP[tex.wrap_t], MAG[tex.mag_filter], MIN[tex.min_filter])
            sampler = self._samplers.get(key)
            if sampler is None:
                self.doc.samplers.append(g.Sampler(wrapS=key[0], wrapT=key[1], magFilter=key[2],
                                                   minFilter=key[3]))
                sampler = self._samplers[key] = len(self.doc.samplers) - 1
            self.doc.textures.append(g.Texture(sampler=sampler, source=image, name=tex.name))
            index = len(self.doc.textures) - 1
        self._textures[tex.id] = index
        return index

    def _image(self, tex) -> int | None:
        key = (tex.image, id(tex.data))
        if key in self._images:
            return self._images[key]
        found = image_bytes(tex)
        if isinstance(found, str):
            self.notes.append(f"texture {tex.name!r}: its image is not written ({found})")
            self._images[key] = None
            return None
        name, data, mime = found
        if self.stem is None:
            view = self.buffers.view(data)
            self.doc.images.append(g.Image(bufferView=view, mimeType=mime, name=name))
        else:
            fname = file_name(self.stem, name, mime, self._names)
            self.doc.images.append(g.Image(uri=quote(fname), name=name))
            self.files.append((fname, data))
        index = self._images[key] = len(self.doc.images) - 1
        return index
