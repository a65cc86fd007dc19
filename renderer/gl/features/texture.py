"""Texture mapping as the course's section 3.2 and OpenGL 2.1 (sections 2.11.4, 3.8, 3.8.13)
define it, for one texture unit.

Key (changes the code): the image's base format (RGB or RGBA: the environment tables differ),
the environment mode and, in combine mode, its functions, sources and operands; the texgen
mode of each coordinate; whether the mesh has texture coordinates; whether the texture is a
geometry's own (its eye planes are then given at the geometry's own modelview, where
``p M^-1 . (M v) = p . v`` makes eye-linear generation equal to object-linear); the debug view.
Uniform-only (read from the node at ``bind``, cached by its version): the environment colour,
the combine scales, the planes, the texture matrix; the sampler state (wrap, filters, border
colour, anisotropy) is set on the texture object by the cache when it changes.

Batching: draw groups that differ only in their texture's pixels (same mesh, material, state,
lights and program; textures alike in image size and format and in every other field:
``signature``) are drawn as one group that samples a ``GL_TEXTURE_2D_ARRAY``, one layer per
texture, the layer a per-instance attribute (``TextureKey.array``).  llvmpipe pays for every
textured draw call; ten textures over 10,000 cubes are then one draw, not ten.  A later edit
that makes the textures unlike (one texture's wrap mode, an image of another size) makes the
group ``stale`` and the list is rebuilt; an image of the same size only re-uploads its layer.
Not batched: eye-linear textures (their planes depend on where each node sits) and a
projective q (``textureProj`` has no array form).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from OpenGL import GL

from ...scene.fields import fields_of
from ..textures import MIPMAPPED
from .base import Feature

__all__ = ["TEXTURE", "TextureKey", "DEBUG_VIEWS", "projective", "stale", "signature",
           "array_shape", "batchable", "MAX_LAYERS"]

DEBUG_VIEWS = ("off", "levels", "texel_ratio")
_ENV = {"modulate": 0, "decal": 1, "blend": 2, "replace": 3, "add": 4, "combine": 5}
_GEN = {"off": 0, "object_linear": 1, "eye_linear": 2, "sphere_map": 3}
_FUNC_RGB = {"replace": 0, "modulate": 1, "add": 2, "add_signed": 3, "interpolate": 4,
             "subtract": 5, "dot3_rgb": 6, "dot3_rgba": 7}
_SRC = {"texture": 0, "constant": 1, "primary_color": 2, "previous": 3}
_OP_RGB = {"src_color": 0, "one_minus_src_color": 1, "src_alpha": 2, "one_minus_src_alpha": 3}
_OP_ALPHA = {"src_alpha": 0, "one_minus_src_alpha": 1}


@dataclass(frozen=True)
class TextureKey:
    textured: bool = True
    format: str = "rgb"
    env_mode: str = "modulate"
    combine: tuple | None = None  # (rgb fn, alpha fn, rgb sources, rgb operands, alpha ...)
    texgen: tuple = ("off", "off", "off", "off")  # s, t, r, q
    has_uv: bool = False
    own: bool = False
    debug: str = "off"
    projective: bool = False  # q may differ from 1: q generated, or a raw matrix's last row
    clamp: tuple = (False, False)  # GL_CLAMP on s, t: coordinates clamped to [0, 1] here
    array: bool = False  # a batch: the images are the layers of a texture array

    @property
    def eye_linear(self) -> bool:
        return "eye_linear" in self.texgen and not self.own


def projective(t) -> bool:
    """Whether ``t``'s q coordinate can differ from 1 (then s and t are divided by it per
    fragment): q is generated, or the raw texture matrix's last row is not (0, 0, 0, 1)."""
    if t.texgen_q != "off":
        return True
    return t.matrix_mode == "matrix" and tuple(t.matrix[12:]) != (0.0, 0.0, 0.0, 1.0)


def clamps(t) -> tuple[bool, bool]:
    """GL_CLAMP on s and t (core OpenGL has none: the shader clamps the coordinate to [0, 1]
    and the sampler, clamp to border, mixes in the border colour at the edge)."""
    return (t.wrap_s == "clamp", t.wrap_t == "clamp")


def stale(group) -> bool:
    """True when the group's texture no longer fits its program: its image's base format
    (RGB, RGBA), whether q is projective or a wrap mode is GL_CLAMP changed through a
    uniform-only field (the image, the raw matrix, the wrap), so the list must be rebuilt; for
    a batch, also when its textures are no longer alike (``signature``)."""
    t, key = group.texture, group.program.part("texture")
    if t.resolve().format != key.format or projective(t) != key.projective or \
            clamps(t) != key.clamp:
        return True
    if not key.array:
        return False
    stamp = tuple(n.version for n in group.textures)
    if group.__dict__.get("_sig_stamp") == stamp:
        return False
    first = signature(group.textures[0])
    if any(signature(n) != first for n in group.textures[1:]):
        return True  # no longer alike
    if array_shape(first) != array_shape(group.signature):
        return True  # alike, but the array they were given is of another size or format
    group._sig_stamp = stamp  # (alike still: an edit made to all of them reads as uniforms)
    return False


MAX_LAYERS = 256  # GL_MAX_ARRAY_TEXTURE_LAYERS is at least 256 in OpenGL 3.3
_PIXEL_FIELDS = frozenset(("name", "image", "embed"))


def batchable(key: TextureKey) -> bool:
    """Whether draws with this key may share a texture array: not for a projective q
    (``textureProj`` has no array form).  The debug views batch as the textures do, so
    switching one on or off keeps the arrays and instance buffers."""
    return not key.projective


def signature(t) -> tuple:
    """What textures batched into one array must share: the array's shape (``array_shape``:
    the image's size and base format, whether it is mipmapped), and every field but the image
    (wrap, filters, environment, planes, matrix, animation)."""
    img = t.resolve()
    own = t._owner is not None
    return (img.width, img.height, img.channels, t.min_filter in MIPMAPPED, own) + \
        tuple(getattr(t, f) for f in fields_of(type(t)) if f not in _PIXEL_FIELDS)


def array_shape(sig: tuple) -> tuple:
    """The part of a ``signature`` that sizes a texture array: width, height, channels, mipmapped."""
    return sig[:4]


class Texturing(Feature):
    name = "texture"
    chunks = {"vertex_pars": "texture_pars.vert", "vertex_end": "texture.vert",
              "fragment_pars": "texture_pars.frag", "fragment_texture": "texture.frag"}
    DEFAULTS = {"TEXTURE": 0}
    OFF = TextureKey(textured=False)

    def key(self, ctx):
        t = ctx.texture
        if t is None or not t.enabled:
            return None
        debug = ctx.overrides.get("texture_debug", "off")
        combine = None
        if t.env_mode == "combine":
            combine = (t.combine_rgb, t.combine_alpha, t.rgb_sources, t.rgb_operands,
                       t.alpha_sources, t.alpha_operands)
        return TextureKey(format=t.resolve().format, env_mode=t.env_mode, combine=combine,
                          texgen=(t.texgen_s, t.texgen_t, t.texgen_r, t.texgen_q),
                          has_uv=ctx.mesh.uvs is not None, own=t._owner is not None,
                          debug=debug, projective=projective(t), clamp=clamps(t))

    def defines(self, key):
        s, t, r, q = key.texgen
        d = {"TEXTURE": 1, "TEX_RGBA": int(key.format == "rgba"), "ENV_MODE": _ENV[key.env_mode],
             "TEXGEN_S": _GEN[s], "TEXGEN_T": _GEN[t], "TEXGEN_R": _GEN[r], "TEXGEN_Q": _GEN[q],
             "TEX_HAS_UV": int(key.has_uv), "TEX_OWN": int(key.own),
             "TEX_DEBUG": DEBUG_VIEWS.index(key.debug), "TEX_PROJECTIVE": int(key.projective),
             "TEX_CLAMP_S": int(key.clamp[0]), "TEX_CLAMP_T": int(key.clamp[1]),
             "TEX_ARRAY": int(key.array)}
        d["TEX_EYE"] = int(key.eye_linear or "sphere_map" in key.texgen)
        if key.combine is not None:
            frgb, falpha, srgb, orgb, salpha, oalpha = key.combine
            d["COMBINE_RGB"] = _FUNC_RGB[frgb]
            d["COMBINE_ALPHA"] = _FUNC_RGB[falpha]
            for i in range(3):
                d[f"SRC{i}_RGB"] = _SRC[srgb[i]]
                d[f"OP{i}_RGB"] = _OP_RGB[orgb[i]]
                d[f"SRC{i}_ALPHA"] = _SRC[salpha[i]]
                d[f"OP{i}_ALPHA"] = _OP_ALPHA[oalpha[i]]
        return d

    def attributes(self, key):
        out = ()
        if key.has_uv and "off" in key.texgen[:2]:
            out += ("uv",)
        if "sphere_map" in key.texgen:
            out += ("normal",)
        return out

    def bind(self, prog, group, frame):
        node = group.texture
        key = group.program.part("texture")
        GL.glActiveTexture(GL.GL_TEXTURE0)
        if key.array:
            tex = frame.gpu.texture_array(group)
            GL.glBindTexture(GL.GL_TEXTURE_2D_ARRAY, tex.id)
        else:
            tex = frame.gpu.texture(node)
            GL.glBindTexture(GL.GL_TEXTURE_2D, tex.id)
        if key.debug == "levels":
            GL.glActiveTexture(GL.GL_TEXTURE1)
            tint = frame.gpu.level_tint(tex, key.array)
            GL.glBindTexture(tint.target, tint.id)
            GL.glActiveTexture(GL.GL_TEXTURE0)
        cached = group.__dict__.get("_tex_block")
        animated = node.animated
        stamp = (node.version, frame.number if key.eye_linear or animated else 0)
        if cached is None or cached[0] != stamp:
            eye = np.zeros((4, 4))
            planes = np.array([node.object_plane_s, node.object_plane_t, node.object_plane_r,
                               node.object_plane_q], dtype=np.float64)
            raw_eye = np.array([node.eye_plane_s, node.eye_plane_t, node.eye_plane_r,
                                node.eye_plane_q], dtype=np.float64)
            if key.eye_linear:  # p' = p (V W)^-1, W the world matrix where the node sits
                mv = frame.view @ frame.cache.world[group.texture_instance]
                try:
                    eye = raw_eye @ np.linalg.inv(mv)
                except np.linalg.LinAlgError:
                    eye = np.zeros((4, 4))  # a singular modelview: OpenGL's result is undefined
            else:
                eye = raw_eye
            cached = group._tex_block = (stamp, planes.astype(np.float32), eye.astype(np.float32),
                                         np.asarray(node.texture_matrix_at(frame.time), dtype=np.float32))
        if animated:
            frame.stats.animated = True
        _, planes, eye, tm = cached
        GL.glUniform1i(prog.loc("u_tex"), 0)
        GL.glUniform1i(prog.loc("u_tex_tint"), 1)
        GL.glUniform4f(prog.loc("u_env_color"), *node.env_color)
        GL.glUniform2f(prog.loc("u_combine_scale"), node.rgb_scale, node.alpha_scale)
        GL.glUniform4fv(prog.loc("u_object_plane"), 4, planes)
        GL.glUniform4fv(prog.loc("u_eye_plane"), 4, eye)
        GL.glUniformMatrix4fv(prog.loc("u_texture_matrix"), 1, GL.GL_TRUE, tm)
        GL.glUniform2f(prog.loc("u_tex_size"), tex.width, tex.height)
        if key.clamp != (False, False):
            GL.glUniform2f(prog.loc("u_clamp_nearest"), float(node.mag_filter == "nearest"),
                           float(node.min_filter.startswith("nearest")))


TEXTURE = Texturing()
