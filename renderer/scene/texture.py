"""``Texture``: a 2-D texture and its texture environment, scoped to its subtree like a material.

The fields are OpenGL's texture state for one texture unit, named as the course's section 3.2
names them: the image (a file, or a built-in procedural image ``builtin:NAME``), the wrap modes
and border colour, the magnification and minification filters (mipmapped or not) and the
anisotropy, the texture environment (``glTexEnv``: modulate, decal, blend, replace, add, combine
with its functions, sources, operands and scales), texture-coordinate generation per coordinate
(``glTexGen``: object linear, eye linear, sphere map, with the plane coefficients) and the
texture matrix (``GL_TEXTURE`` matrix mode: offset, rotation, scale, or a raw matrix).

A ``Texture`` node textures the geometry below it that has no texture of its own (the nearest
one wins); ``Geometry.texture`` is a geometry's own.  A node holds both what OpenGL keeps in the
texture object (image, wrap, filters) and what it keeps in the texture unit (environment,
texgen, the texture matrix): a nearer Texture replaces all of it, so a geometry's own texture
made in the app starts as a copy of the one in scope.  Eye
planes are given in the coordinates where the node sits (the modelview current at its place
in the graph, as ``glTexGen(GL_EYE_PLANE)`` transforms by the modelview current when it is
called), and the texture matrix is applied after generation, as OpenGL does.

Fields are of two kinds (``uniform_field``): uniform-only values, which a renderer updates
without rebuilding anything, and feature switches, which change the shader program.

The image is decoded on first use (``resolve``).  One that cannot be used (missing, corrupt,
too large) resolves to ``renderer.imaging.placeholder()`` and ``error`` says why in one line,
so a scene with a broken texture still opens; ``set_image`` instead refuses a bad image with
``ValueError`` and changes nothing.  ``embed`` asks the scene file to carry the image's bytes.
"""

from __future__ import annotations

import math
import os

import numpy as np

from .. import imaging
from .fields import Field, boolean, choice, number, rgba, vec
from .node import Node

__all__ = ["Texture", "WRAP_MODES", "MIN_FILTERS", "MAG_FILTERS", "ENV_MODES", "COMBINE_RGB",
           "COMBINE_ALPHA", "COMBINE_SOURCES", "RGB_OPERANDS", "ALPHA_OPERANDS", "TEXGEN_MODES",
           "TEXGEN_PRESETS", "texture_matrix"]

# "clamp" is the course's GL_CLAMP: coordinates clamped to [0, 1], so a linear filter at the
# edge mixes in the border colour (gone from core OpenGL; the renderer clamps in the shader)
WRAP_MODES = ("repeat", "clamp", "clamp_to_edge", "clamp_to_border", "mirrored_repeat")
MAG_FILTERS = ("nearest", "linear")
MIN_FILTERS = ("nearest", "linear", "nearest_mipmap_nearest", "linear_mipmap_nearest",
               "nearest_mipmap_linear", "linear_mipmap_linear")
ENV_MODES = ("modulate", "decal", "blend", "replace", "add", "combine")
COMBINE_RGB = ("replace", "modulate", "add", "add_signed", "interpolate", "subtract", "dot3_rgb",
               "dot3_rgba")
COMBINE_ALPHA = ("replace", "modulate", "add", "add_signed", "interpolate", "subtract")
COMBINE_SOURCES = ("texture", "constant", "primary_color", "previous")
RGB_OPERANDS = ("src_color", "one_minus_src_color", "src_alpha", "one_minus_src_alpha")
ALPHA_OPERANDS = ("src_alpha", "one_minus_src_alpha")
TEXGEN_MODES = ("off", "object_linear", "eye_linear", "sphere_map")
BUILTIN_PREFIX = "builtin:"

# The course's figure 3.3 plane coefficients (and Example 7's), as (s plane, t plane).
TEXGEN_PRESETS = {
    "Example 7": ((0.25, 0.0, 0.0, 0.0), (0.0, 0.5, 0.0, 0.0)),
    "Figure 3.3 (a)": ((0.25, 0.0, 0.0, 0.0), (0.0, 0.25, 0.0, 0.0)),
    "Figure 3.3 (b)": ((0.125, 0.0, 0.0, 0.0), (0.0, 0.125, 0.0, 0.0)),
    "Figure 3.3 (c)": ((0.125, 0.125, 0.0, 0.0), (0.0, 0.125, 0.125, 0.0)),
    "OpenGL default": ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0)),
}


def _image_ref(value, label):
    if not isinstance(value, str) or not value.strip() or "\x00" in value:
        raise ValueError(f"{label}: expected a file path or builtin:NAME, got {value!r:.60}")
    if value.startswith(BUILTIN_PREFIX):
        name = value[len(BUILTIN_PREFIX):]
        if name not in imaging.BUILTIN_IMAGES:
            raise ValueError(f"{label}: no built-in image {name!r:.40} "
                             f"(known: {', '.join(imaging.BUILTIN_IMAGES)})")
        return value
    return os.path.abspath(value)


_image_ref.kind, _image_ref.info = "image", {}


def _triple(options):
    def check(value, label):
        if not isinstance(value, list | tuple) or len(value) != 3 or \
                any(not isinstance(v, str) or v not in options for v in value):
            raise ValueError(f"{label}: expected 3 of {', '.join(options)}, got {value!r:.60}")
        return tuple(value)
    check.kind, check.info = "choices", {"options": options, "n": 3}
    return check


def _scale(value, label):
    v = number(1.0, 4.0)(value, label)
    if v not in (1.0, 2.0, 4.0):
        raise ValueError(f"{label}: scale must be 1, 2 or 4, got {v:g}")
    return v


_scale.kind, _scale.info = "choice", {"options": (1.0, 2.0, 4.0)}


def _matrix16(value, label):
    v = vec(16)(value, label)
    return v


_matrix16.kind, _matrix16.info = "matrix", {}


def _plane(default):
    return Field(default, vec(4), "plane coefficients (p1, p2, p3, p4)")


class Texture(Node):
    """One texture unit's texture, parameters, environment, texgen and texture matrix."""

    kind = "texture"
    enabled = Field(True, boolean, "glEnable(GL_TEXTURE_2D)")
    image = Field(BUILTIN_PREFIX + "checkerboard", _image_ref, "an image file, or builtin:NAME")
    embed = Field(False, boolean, "save the image's bytes inside the scene file")
    wrap_s = Field("repeat", choice(*WRAP_MODES), "GL_TEXTURE_WRAP_S")
    wrap_t = Field("repeat", choice(*WRAP_MODES), "GL_TEXTURE_WRAP_T")
    border_color = Field((0.0, 0.0, 0.0, 0.0), rgba, "GL_TEXTURE_BORDER_COLOR")
    mag_filter = Field("linear", choice(*MAG_FILTERS), "GL_TEXTURE_MAG_FILTER")
    min_filter = Field("nearest_mipmap_linear", choice(*MIN_FILTERS), "GL_TEXTURE_MIN_FILTER")
    anisotropy = Field(1.0, number(1.0, 16.0), "GL_TEXTURE_MAX_ANISOTROPY (1 is off)")
    mipmap_filter = Field("box", choice("box", "bilinear", "bicubic", "lanczos"),
                          "how the mipmap levels are made (box is gluBuild2DMipmaps)")
    env_mode = Field("modulate", choice(*ENV_MODES), "GL_TEXTURE_ENV_MODE")
    env_color = Field((0.0, 0.0, 0.0, 0.0), rgba, "GL_TEXTURE_ENV_COLOR")
    combine_rgb = Field("modulate", choice(*COMBINE_RGB), "GL_COMBINE_RGB")
    combine_alpha = Field("modulate", choice(*COMBINE_ALPHA), "GL_COMBINE_ALPHA")
    rgb_sources = Field(("texture", "previous", "constant"), _triple(COMBINE_SOURCES),
                        "GL_SRC0_RGB, GL_SRC1_RGB, GL_SRC2_RGB")
    rgb_operands = Field(("src_color", "src_color", "src_alpha"), _triple(RGB_OPERANDS),
                         "GL_OPERAND0_RGB .. GL_OPERAND2_RGB")
    alpha_sources = Field(("texture", "previous", "constant"), _triple(COMBINE_SOURCES),
                          "GL_SRC0_ALPHA .. GL_SRC2_ALPHA")
    alpha_operands = Field(("src_alpha", "src_alpha", "src_alpha"), _triple(ALPHA_OPERANDS),
                           "GL_OPERAND0_ALPHA .. GL_OPERAND2_ALPHA")
    rgb_scale = Field(1.0, _scale, "GL_RGB_SCALE")
    alpha_scale = Field(1.0, _scale, "GL_ALPHA_SCALE")
    texgen_s = Field("off", choice(*TEXGEN_MODES), "GL_TEXTURE_GEN_MODE for s (off: per vertex)")
    texgen_t = Field("off", choice(*TEXGEN_MODES), "GL_TEXTURE_GEN_MODE for t")
    texgen_r = Field("off", choice("off", "object_linear", "eye_linear"), "for r")
    texgen_q = Field("off", choice("off", "object_linear", "eye_linear"), "for q")
    object_plane_s = _plane((1.0, 0.0, 0.0, 0.0))
    object_plane_t = _plane((0.0, 1.0, 0.0, 0.0))
    object_plane_r = _plane((0.0, 0.0, 0.0, 0.0))
    object_plane_q = _plane((0.0, 0.0, 0.0, 0.0))
    eye_plane_s = _plane((1.0, 0.0, 0.0, 0.0))
    eye_plane_t = _plane((0.0, 1.0, 0.0, 0.0))
    eye_plane_r = _plane((0.0, 0.0, 0.0, 0.0))
    eye_plane_q = _plane((0.0, 0.0, 0.0, 0.0))
    matrix_mode = Field("components", choice("components", "matrix"),
                        "the texture matrix from offset/rotation/scale, or raw")
    offset = Field((0.0, 0.0), vec(2), "glTranslate of the texture matrix (s, t)")
    rotation = Field(0.0, number(-36000.0, 36000.0), "glRotate about r, degrees")
    scale = Field((1.0, 1.0), vec(2), "glScale of the texture matrix (s, t)")
    matrix = Field(tuple(np.eye(4).reshape(-1)), _matrix16, "raw texture matrix, row-major")
    scroll = Field((0.0, 0.0), vec(2), "animation: offset change per second")
    spin = Field(0.0, number(-3600.0, 3600.0), "animation: rotation change, degrees per second")

    # fields that change the shader program (or what is drawn); all others are uniforms.  The
    # image is a uniform too: a renderer re-uploads it, and rebuilds only if its base format
    # (RGB or RGBA) changed, which it sees in the texture's key.
    FEATURE_FIELDS = frozenset(("enabled", "env_mode", "combine_rgb", "combine_alpha",
                                "rgb_sources", "rgb_operands", "alpha_sources", "alpha_operands",
                                "texgen_s", "texgen_t", "texgen_r", "texgen_q", "visible"))

    _owner = None  # the Geometry whose own texture this is, if any

    def __init__(self, name: str | None = None, **kw):
        self._data: bytes | None = None  # the image file's bytes, when embedded or set
        self._resolved = None  # (key, Image, error)
        super().__init__(name, **kw)

    def _init_bare(self, node_id: str) -> None:
        super()._init_bare(node_id)
        self._data = None
        self._resolved = None

    @classmethod
    def uniform_field(cls, field: str) -> bool:
        return field not in cls.FEATURE_FIELDS

    _keep_data = False  # set while set_image / restore_image put bytes with their image

    def _changed(self, what: str) -> None:
        if what == "image":
            self._resolved = None
            if not self._keep_data:  # a new file name: the old file's bytes are not its bytes
                self._data = None
        super()._changed(what)
        if self._owner is not None:
            self._owner._changed("texture." + what)

    # the image ---------------------------------------------------------------------------------
    @property
    def data(self) -> bytes | None:
        """The image file's bytes held in memory (embedded in a loaded file, or read by
        ``set_image``), or None when the image is read from ``image`` on use."""
        return self._data

    def set_image(self, ref: str, data: bytes | None = None) -> None:
        """Use the image file (or ``builtin:NAME``) ``ref``; ``data`` are its bytes if already
        read.  The image is decoded first: a bad one raises ``ValueError`` and nothing changes."""
        checked = _image_ref(ref, f"Texture {self.name!r:.40} image")
        if checked.startswith(BUILTIN_PREFIX):
            img, data = imaging.builtin_image(checked[len(BUILTIN_PREFIX):]), None
        else:
            if data is None:
                data = imaging.read_image_file(checked)
            img = imaging.decode_image(data, os.path.basename(checked))
        old = (self.image, self._data, self._resolved)
        self._data = data
        self._keep_data = True
        try:
            if self.image == checked:
                self._changed("image")
            else:
                self.image = checked
        except ValueError:
            self.__dict__["_f_image"], self._data, self._resolved = old
            raise
        finally:
            self._keep_data = False
        self._resolved = (self._key(), img, None)

    def restore_image(self, data: bytes | None, resolved) -> None:
        """Undo's hook: the image bytes and what they resolved to exactly as captured (the
        same bytes object, so nothing is read or decoded again); says so when they changed."""
        changed = data is not self._data
        self._data = data
        if changed:
            self._keep_data = True
            try:
                self._changed("image")
            finally:
                self._keep_data = False
        self._resolved = resolved

    def attach_data(self, data: bytes) -> None:
        """The loader's hook: the embedded bytes of the image (decoded on first use)."""
        self._data = bytes(data)
        self._resolved = None

    _reloads = 0  # how often ``reload`` replaced the image from its file (part of the key)

    def _key(self):
        return (self.image, id(self._data), self._reloads)

    def reload(self, data: bytes | None, img=None, error: str | None = None) -> None:
        """The file watcher's hook (``texwatch``): the image file changed on disk (it appeared,
        or was rewritten).  ``data`` are its new bytes and ``img`` what they decode to, or
        ``error`` (one line) says why they cannot be used and the placeholder is drawn.  The
        image field stays; the texture says its image changed, so a renderer uploads it again."""
        self._reloads += 1
        self._data = data
        self._keep_data = True
        try:
            self._changed("image")
        finally:
            self._keep_data = False
        if error is not None:
            self._resolved = (self._key(), imaging.placeholder(), " ".join(str(error).split()))
        elif img is not None:
            self._resolved = (self._key(), img, None)

    def resolved_error(self) -> str | None:
        """``error`` if the image was already resolved, else None: nothing is read or decoded."""
        r = self._resolved
        return r[2] if r is not None and r[0] == self._key() else None

    def mark_unusable(self, reason: str) -> None:
        """Use the placeholder for the current image, with ``reason`` (one line) as ``error``,
        without opening or decoding anything: for an image file that was refused (a FIFO, a
        device, too large), which nothing may then open.  Lasts until the image or its bytes
        change (``set_image``, ``attach_data``, a new ``image``)."""
        line = " ".join(str(reason).split()) or "the image cannot be used"
        self._resolved = (self._key(), imaging.placeholder(), line)

    def resolve(self) -> imaging.Image:
        """The decoded image, or the placeholder when it cannot be used (``error`` says why)."""
        r = self._resolved
        if r is not None and r[0] == self._key():
            return r[1]
        ref, err = self.image, None
        try:
            if ref.startswith(BUILTIN_PREFIX):
                img = imaging.builtin_image(ref[len(BUILTIN_PREFIX):])
            elif self._data is not None:
                img = imaging.decode_image(self._data, os.path.basename(ref))
            else:
                img = imaging.load_image(ref)
        except (ValueError, OSError) as exc:
            img, err = imaging.placeholder(), str(exc).splitlines()[0] if str(exc) else repr(exc)
        self._resolved = (self._key(), img, err)
        return img

    @property
    def error(self) -> str | None:
        """Why the image could not be used (the placeholder is drawn), or None."""
        self.resolve()
        return self._resolved[2]

    # texture matrix and animation --------------------------------------------------------------
    @property
    def texture_matrix(self) -> np.ndarray:
        """The ``GL_TEXTURE`` matrix (4x4, column-vector convention, read-only) at time 0."""
        return self.texture_matrix_at(0.0)

    @property
    def animated(self) -> bool:
        """True when ``scroll`` or ``spin`` move the texture matrix with time."""
        return self.matrix_mode == "components" and (self.scroll != (0.0, 0.0) or self.spin != 0.0)

    def texture_matrix_at(self, t: float) -> np.ndarray:
        """The texture matrix ``t`` seconds into an animation: the offset moved by ``scroll * t``
        and the rotation turned by ``spin * t`` (the stored fields never change by themselves,
        so the file saved is the file loaded)."""
        if self.matrix_mode == "matrix":
            m = np.array(self.matrix, dtype=np.float64).reshape(4, 4)
        else:
            (ox, oy), (sx, sy) = self.offset, self.scroll
            m = texture_matrix((ox + sx * t, oy + sy * t), self.rotation + self.spin * t, self.scale)
        m.flags.writeable = False
        return m


def texture_matrix(offset=(0.0, 0.0), rotation: float = 0.0, scale=(1.0, 1.0)) -> np.ndarray:
    """``glTranslatef(s, t, 0); glRotatef(rotation, 0, 0, 1); glScalef(su, sv, 1)`` on identity."""
    c, s = math.cos(math.radians(rotation)), math.sin(math.radians(rotation))
    m = np.eye(4)
    m[:2, :2] = [[c * scale[0], -s * scale[1]], [s * scale[0], c * scale[1]]]
    m[:2, 3] = offset
    return m
