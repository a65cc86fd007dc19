"""OpenGL's texturing equations in numpy, to check the fixed-function reference against.

``sample`` is one level's texel lookup (GL 2.1 section 3.8.8, with the integer wrap of the 4.x
specification's table 8.20, which says the same for GL_MIRRORED_REPEAT more plainly): nearest
or bilinear, every wrap mode, the border colour.  ``env_expected`` is table 3.22 (the texture
functions), ``combiner_expected`` section 3.8.13 (GL_COMBINE: tables 3.23-3.25 for one unit,
where GL_PREVIOUS is the primary colour).  Colours are RGBA floats in [0, 1]; an RGB texel has
alpha 1.  Image arrays are ``(h, w, 3|4)`` uint8, row 0 the bottom (t = 0), as
``renderer.imaging`` holds them.
"""

from __future__ import annotations

import numpy as np

__all__ = ["sample", "clear_of_edges", "env_expected", "combiner_expected"]


def _mirror(a):
    return np.where(a >= 0, a, -(1 + a))


def _wrap(i, size, mode):
    """Integer texel index wrap (GL 4.5 table 8.20); -1 means the border."""
    if mode == "repeat":
        return np.mod(i, size)
    if mode == "clamp_to_edge":
        return np.clip(i, 0, size - 1)
    if mode == "clamp_to_border":
        return np.where((i < 0) | (i >= size), -1, i)
    return (size - 1) - _mirror(np.mod(i, 2 * size) - size)


def clear_of_edges(img, s, t, eps=1e-3):
    """Where nearest sampling of ``img`` at (s, t) is not within ``eps`` texels of a texel edge
    (there a rounding either way is right)."""
    h, w = img.shape[:2]
    fu, fv = np.mod(s * w, 1.0), np.mod(t * h, 1.0)
    return (np.minimum(fu, 1 - fu) > eps) & (np.minimum(fv, 1 - fv) > eps)


def _fetch(img, i, j, border):
    """Texels [j, i] as floats 0..1 (RGBA, alpha 1 for RGB), the border colour where -1."""
    a = img.astype(np.float64) / 255.0
    if a.shape[2] == 3:
        a = np.dstack([a, np.ones(a.shape[:2])])
    out = a[np.clip(j, 0, None), np.clip(i, 0, None)]
    out[(i < 0) | (j < 0)] = border
    return out


def sample(img, s, t, filt="nearest", wrap=("repeat", "repeat"), border=(0, 0, 0, 0)):
    """OpenGL's texture lookup of one level at (s, t): RGBA floats 0..1."""
    h, w = img.shape[:2]
    u, v = s * w, t * h
    border = np.asarray(border, float)
    if filt == "nearest":
        return _fetch(img, _wrap(np.floor(u).astype(int), w, wrap[0]),
                      _wrap(np.floor(v).astype(int), h, wrap[1]), border)
    i0, j0 = np.floor(u - 0.5).astype(int), np.floor(v - 0.5).astype(int)
    a, b = (u - 0.5 - i0)[..., None], (v - 0.5 - j0)[..., None]
    i1, j1 = _wrap(i0 + 1, w, wrap[0]), _wrap(j0 + 1, h, wrap[1])
    i0, j0 = _wrap(i0, w, wrap[0]), _wrap(j0, h, wrap[1])
    return ((1 - a) * (1 - b) * _fetch(img, i0, j0, border) + a * (1 - b) * _fetch(img, i1, j0, border)
            + (1 - a) * b * _fetch(img, i0, j1, border) + a * b * _fetch(img, i1, j1, border))


def env_expected(mode, tex, rgb_image: bool, fragment, env_color):
    """GL 2.1 table 3.22: the texture function ``mode`` (not combine) of the texels ``tex``
    (RGBA, alpha 1 for an RGB image) and the ``fragment`` colour, RGBA floats, clamped."""
    ct, at = tex[..., :3], tex[..., 3:]
    fragment, env_color = np.asarray(fragment, float), np.asarray(env_color, float)
    cf, af = fragment[..., :3], fragment[..., 3:]
    if mode == "replace":
        c, a = ct, (np.broadcast_to(af, at.shape) if rgb_image else at)
    elif mode == "modulate":
        c, a = cf * ct, af * at
    elif mode == "decal":
        c, a = cf * (1 - at) + ct * at, np.broadcast_to(af, at.shape)
    elif mode == "blend":
        c, a = cf * (1 - ct) + env_color[:3] * ct, af * at
    elif mode == "add":
        c, a = cf + ct, af * at
    return np.clip(np.concatenate([c, a], axis=-1), 0, 1)


def _operand(x, op):
    rgb, a = x[..., :3], x[..., 3:]
    return {"src_color": rgb, "one_minus_src_color": 1 - rgb, "src_alpha": np.broadcast_to(a, rgb.shape),
            "one_minus_src_alpha": np.broadcast_to(1 - a, rgb.shape)}[op]


def _dot3(a0, a1):
    d = 4 * np.sum((a0 - 0.5) * (a1 - 0.5), axis=-1, keepdims=True)
    return np.broadcast_to(d, a0.shape)


def _combine(fn, a0, a1, a2):
    if fn in ("dot3_rgb", "dot3_rgba"):
        return _dot3(a0, a1)
    if fn == "replace":
        return a0
    if fn == "modulate":
        return a0 * a1
    if fn == "add":
        return a0 + a1
    if fn == "add_signed":
        return a0 + a1 - 0.5
    if fn == "interpolate":
        return a0 * a2 + a1 * (1 - a2)
    assert fn == "subtract", fn
    return a0 - a1


def combiner_expected(tex, cf, t):
    """GL 2.1 section 3.8.13 (tables 3.23-3.25) for one texture unit (PREVIOUS is the primary
    colour): RGBA floats, scaled and clamped."""
    src = {"texture": tex, "constant": np.broadcast_to(np.array(t.env_color), tex.shape),
           "primary_color": cf, "previous": cf}
    rgb = [_operand(src[s], o) for s, o in zip(t.rgb_sources, t.rgb_operands, strict=True)]
    alpha = [_operand(src[s], o)[..., :1] for s, o in zip(t.alpha_sources, t.alpha_operands, strict=True)]
    c = _combine(t.combine_rgb, *rgb)
    # DOT3_RGBA puts the dot product in alpha too, and COMBINE_ALPHA is ignored
    a = c[..., :1] if t.combine_rgb == "dot3_rgba" else _combine(t.combine_alpha, *alpha)
    return np.concatenate([np.clip(c * t.rgb_scale, 0, 1), np.clip(a * t.alpha_scale, 0, 1)], axis=-1)
