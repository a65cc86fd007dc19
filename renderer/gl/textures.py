"""Texture objects (made only by ``GpuCache``): a Texture node's image and mipmap levels on the
GPU, with its sampler state; and the level-tint texture of the "which mip level" debug view.

The image goes up as ``glTexImage2D`` would take it from the course's code: RGB8 or RGBA8,
rows bottom first, unpack alignment 1.  With a mipmapped minification filter every level of
``renderer.imaging.mipmap_chain`` is uploaded (level 0 is then the image resized to a power
of two as ``gluBuild2DMipmaps`` does, byte for byte, less GLU's bug that blanks the top row
when only one side is a power of two); otherwise only the image itself, with
``GL_TEXTURE_MAX_LEVEL`` 0 so the texture is complete.  An image larger than
``GL_MAX_TEXTURE_SIZE`` is scaled down first (``imaging.fit_max_size``, which records the
warning on the image).

``TextureArray`` holds several Texture nodes' images as the layers of one
``GL_TEXTURE_2D_ARRAY``, for a draw group that batches textures alike in everything but their
pixels (``renderer.gl.features.texture.signature``): each layer is filled exactly as its node's
own texture object would be, and sampled with the same parameters, so the pixels drawn are the
same as with one texture object per node, in one draw call instead of one per texture.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL

from .. import imaging

__all__ = ["TextureObject", "TextureArray", "LevelTint", "MIPMAPPED"]

MIPMAPPED = frozenset(("nearest_mipmap_nearest", "linear_mipmap_nearest", "nearest_mipmap_linear",
                       "linear_mipmap_linear"))
_WRAP = {"repeat": GL.GL_REPEAT, "clamp_to_edge": GL.GL_CLAMP_TO_EDGE,
         "clamp_to_border": GL.GL_CLAMP_TO_BORDER, "mirrored_repeat": GL.GL_MIRRORED_REPEAT}
_FILTER = {"nearest": GL.GL_NEAREST, "linear": GL.GL_LINEAR,
           "nearest_mipmap_nearest": GL.GL_NEAREST_MIPMAP_NEAREST,
           "linear_mipmap_nearest": GL.GL_LINEAR_MIPMAP_NEAREST,
           "nearest_mipmap_linear": GL.GL_NEAREST_MIPMAP_LINEAR,
           "linear_mipmap_linear": GL.GL_LINEAR_MIPMAP_LINEAR}
_MAX_ANISOTROPY = 0x84FE  # GL_TEXTURE_MAX_ANISOTROPY (4.6 core / EXT_texture_filter_anisotropic)
_MAX_ANISOTROPY_LIMIT = 0x84FF
_anisotropy_limit: float | None = None


def anisotropy_limit() -> float:
    """The driver's largest anisotropy, or 1.0 when it offers no anisotropic filtering."""
    global _anisotropy_limit
    if _anisotropy_limit is None:
        n = int(GL.glGetIntegerv(GL.GL_NUM_EXTENSIONS))
        names = {GL.glGetStringi(GL.GL_EXTENSIONS, i) for i in range(n)}
        names = {x.decode() if isinstance(x, bytes) else x for x in names}
        if names & {"GL_EXT_texture_filter_anisotropic", "GL_ARB_texture_filter_anisotropic"}:
            _anisotropy_limit = float(GL.glGetFloatv(_MAX_ANISOTROPY_LIMIT))
        else:
            _anisotropy_limit = 1.0
    return _anisotropy_limit


def _wrap(mode: str, mag: str, min_: str) -> int:
    """The sampler's wrap mode.  GL_CLAMP samples as clamp to border (a linear filter at the
    edge puts half its weight on the border colour, as OpenGL 2.1 says); the shader clamps the
    coordinate, to [0, 1] for linear filtering and to the edge texels' centres for nearest
    filtering (which never reaches the border at a coordinate in [0, 1])."""
    return GL.GL_CLAMP_TO_BORDER if mode == "clamp" else _WRAP[mode]


class _Sampled:
    target = GL.GL_TEXTURE_2D

    def __init__(self):
        self.id = int(GL.glGenTextures(1))
        self.params = None

    def set_params(self, params) -> None:
        if params == self.params:
            return
        wrap_s, wrap_t, border, mag, min_, aniso = params
        tgt = self.target
        GL.glBindTexture(tgt, self.id)
        GL.glTexParameteri(tgt, GL.GL_TEXTURE_WRAP_S, _wrap(wrap_s, mag, min_))
        GL.glTexParameteri(tgt, GL.GL_TEXTURE_WRAP_T, _wrap(wrap_t, mag, min_))
        GL.glTexParameterfv(tgt, GL.GL_TEXTURE_BORDER_COLOR, np.asarray(border, np.float32))
        GL.glTexParameteri(tgt, GL.GL_TEXTURE_MAG_FILTER, _FILTER[mag])
        GL.glTexParameteri(tgt, GL.GL_TEXTURE_MIN_FILTER, _FILTER[min_])
        limit = anisotropy_limit()
        if limit > 1.0:
            GL.glTexParameterf(tgt, _MAX_ANISOTROPY, min(float(aniso), limit))
        self.params = params

    def names(self) -> list[int]:
        return [self.id] if self.id else []


def _data_key(node):
    """What a node's uploaded levels are made from: its image (and bytes), whether it is
    mipmapped, and how the levels are made."""
    mip = node.min_filter in MIPMAPPED
    return (node._key(), mip, node.mipmap_filter if mip else None)


def _params(node) -> tuple:
    return (node.wrap_s, node.wrap_t, node.border_color, node.mag_filter, node.min_filter,
            node.anisotropy)


def _levels(node, max_size: int):
    """``(image, levels, warnings)``: the node's image fitted to ``max_size`` and the levels
    to upload (every level of the mipmap chain when the minification filter is mipmapped)."""
    img = imaging.fit_max_size(node.resolve(), max_size)
    # (exact=False: GLU's own rounding and sizes, without its bug that blanks the top row
    # of level 0 when only one side is a power of two)
    if node.min_filter in MIPMAPPED:
        levels = imaging.mipmap_chain(img.pixels, node.mipmap_filter, max_size=max_size, exact=False)
    else:
        levels = [img.pixels]
    levels = [np.ascontiguousarray(px, dtype=np.uint8) for px in levels]
    return img, levels, [f"texture {node.name!r:.40}: {w}" for w in img.warnings]


def _formats(channels: int):
    return (GL.GL_RGBA, GL.GL_RGBA8) if channels == 4 else (GL.GL_RGB, GL.GL_RGB8)


class TextureObject(_Sampled):
    """The GPU copy of one Texture node."""

    def __init__(self):
        super().__init__()
        self.data_key = None
        self.width = self.height = 0
        self.levels = 0
        self.uploads = 0
        self.image = None  # the imaging.Image uploaded (after fitting the size limit)
        self.warnings: list[str] = []  # what the last upload had to do (a size cut), once

    def refresh(self, node, max_size: int) -> None:
        key = _data_key(node)
        if key != self.data_key:
            img, levels, self.warnings = _levels(node, max_size)
            self._upload(img, levels)
            self.data_key = key
        self.set_params(_params(node))

    def _upload(self, img, levels) -> None:
        fmt, internal = _formats(img.channels)
        GL.glBindTexture(GL.GL_TEXTURE_2D, self.id)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
        for i, px in enumerate(levels):
            GL.glTexImage2D(GL.GL_TEXTURE_2D, i, internal, px.shape[1], px.shape[0], 0, fmt,
                            GL.GL_UNSIGNED_BYTE, px)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_BASE_LEVEL, 0)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAX_LEVEL, len(levels) - 1)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 4)
        self.width, self.height = int(levels[0].shape[1]), int(levels[0].shape[0])
        self.levels = len(levels)
        self.image = img
        self.uploads += 1


class TextureArray(_Sampled):
    """Texture nodes alike in size, format, levels and parameters as the layers of one
    ``GL_TEXTURE_2D_ARRAY`` (layer i is node i's image); a layer is re-uploaded when its
    node's image changes, the others stay."""

    target = GL.GL_TEXTURE_2D_ARRAY

    def __init__(self, count: int):
        super().__init__()
        self.count = count
        self.layer_keys: list = [None] * count
        self.shape = None  # (width, height, levels, channels) allocated
        self.width = self.height = 0
        self.levels = 0
        self.uploads = 0  # layers uploaded
        self.warnings: list[str] = []

    def refresh(self, nodes, max_size: int) -> None:
        for layer, node in enumerate(nodes):
            key = _data_key(node)
            if key == self.layer_keys[layer]:
                continue
            img, levels, warnings = _levels(node, max_size)
            shape = (levels[0].shape[1], levels[0].shape[0], len(levels), img.channels)
            if shape != self.shape:
                if self.shape is not None:  # the batch is stale: the renderer rebuilds it
                    continue               # before drawing (features.texture.stale)
                self._allocate(shape, levels)
            self._upload(layer, img.channels, levels)
            self.layer_keys[layer] = key
            self.warnings += warnings
        self.set_params(_params(nodes[0]))

    def _allocate(self, shape, levels) -> None:
        w, h, n, channels = shape
        fmt, internal = _formats(channels)
        GL.glBindTexture(GL.GL_TEXTURE_2D_ARRAY, self.id)
        for i, px in enumerate(levels):
            GL.glTexImage3D(GL.GL_TEXTURE_2D_ARRAY, i, internal, px.shape[1], px.shape[0],
                            self.count, 0, fmt, GL.GL_UNSIGNED_BYTE, None)
        GL.glTexParameteri(GL.GL_TEXTURE_2D_ARRAY, GL.GL_TEXTURE_BASE_LEVEL, 0)
        GL.glTexParameteri(GL.GL_TEXTURE_2D_ARRAY, GL.GL_TEXTURE_MAX_LEVEL, n - 1)
        self.shape = shape
        self.width, self.height, self.levels = w, h, n

    def _upload(self, layer: int, channels: int, levels) -> None:
        fmt, _ = _formats(channels)
        GL.glBindTexture(GL.GL_TEXTURE_2D_ARRAY, self.id)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
        for i, px in enumerate(levels):
            GL.glTexSubImage3D(GL.GL_TEXTURE_2D_ARRAY, i, 0, 0, layer, px.shape[1], px.shape[0],
                               1, fmt, GL.GL_UNSIGNED_BYTE, px)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 4)
        self.uploads += 1


def tint_colors(n: int) -> np.ndarray:
    """``n`` distinct saturated colours (uint8 RGB), level 0 first."""
    return np.asarray(imaging.level_tint_colors(n), dtype=np.uint8).reshape(n, 3)


class LevelTint(_Sampled):
    """Same level sizes as a texture, each level one solid colour: sampled with the texture's
    coordinates and filters it shows which level OpenGL picks where (the debug view).  For a
    texture array (``array``) it is an array of one layer, which every layer's lookup reads
    (the layer coordinate is clamped to the layers there are)."""

    def __init__(self, width: int, height: int, levels: int, array: bool = False):
        super().__init__()
        self.width, self.height, self.levels = width, height, levels
        self.target = GL.GL_TEXTURE_2D_ARRAY if array else GL.GL_TEXTURE_2D
        colors = tint_colors(levels)
        GL.glBindTexture(self.target, self.id)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
        w, h = width, height
        for i in range(levels):
            px = np.empty((h, w, 3), np.uint8)
            px[:] = colors[i]
            if array:
                GL.glTexImage3D(self.target, i, GL.GL_RGB8, w, h, 1, 0, GL.GL_RGB, GL.GL_UNSIGNED_BYTE, px)
            else:
                GL.glTexImage2D(self.target, i, GL.GL_RGB8, w, h, 0, GL.GL_RGB, GL.GL_UNSIGNED_BYTE, px)
            w, h = max(1, w // 2), max(1, h // 2)
        GL.glTexParameteri(self.target, GL.GL_TEXTURE_MAX_LEVEL, levels - 1)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 4)

    def copy_sampler(self, tex) -> None:
        self.set_params(tex.params)
