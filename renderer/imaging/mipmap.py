"""Mipmap chains, and the sizes and debug colours of their levels.

``mipmap_chain(pixels, "box")`` is ``gluBuild2DMipmaps`` (Mesa's libGLU, ``src/libutil/mipmap.c``,
``GL_UNSIGNED_BYTE``) reproduced level for level, byte for byte:

1. Size.  Each side goes to GLU's "nearest" power of two, ``nearest_power``: keep halving the
   value until it is 1 or 3; 3 rounds *up*.  So 5 -> 4, 6 -> 8, 7 -> 8, 12 -> 16, 100 -> 128,
   60 -> 64, 1 -> 1: a side rounds up from 1.5 times a power of two.  GLU then asks a proxy
   texture whether level 1 fits and, while it does not, halves *both* sides; ``max_size``
   (``GL_MAX_TEXTURE_SIZE``) plays the proxy's part here.
2. Level 0.  An image already of that size is used as it is.  Otherwise it is resampled with
   GLU's ``scale_internal_ubyte`` (not ``gluScaleImage``, which ``gluBuild2DMipmaps`` does not
   call for bytes): an area-weighted box over the source, in single-precision floats, whose
   quotient is *truncated* to a byte.  This module does the same float32 operations in the
   same order, so the bytes agree exactly.  GLU has one quirk there: when a side is already a
   power of two but the other is not (100x64, say), its clamp of the row index makes the last
   row's box empty and that row comes out 0 (black, alpha 0).  ``exact=True`` (the default)
   keeps that, as the real function does; ``exact=False`` weighs the last row properly.
3. Each further level is GLU's ``halveImage_ubyte``: ``(a + b + c + d + 2) // 4`` over 2x2
   blocks, and, once one side is 1, ``(a + b) // 2`` over pairs along the other (truncating,
   with no +1).  Sizes halve, a side that reached 1 staying 1, down to 1x1.

The other filters (``bilinear``, ``bicubic``, ``lanczos``) size level 0 the same way and make
each level from the one before with Pillow's resampling (Pillow weights RGBA by alpha).
"""

from __future__ import annotations

import colorsys

import numpy as np

__all__ = ["mipmap_chain", "level_sizes", "glu_size", "nearest_power", "level_tint_colors",
           "MIPMAP_FILTERS"]

MIPMAP_FILTERS = ("box", "bilinear", "bicubic", "lanczos")
_F32 = np.float32


def nearest_power(n: int) -> int:
    """GLU's ``nearestPower``: the power of two ``n`` rounds to (3 * 2**k rounds up)."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"nearest_power: expected a positive integer, got {n!r:.40}")
    n, p = int(n), 1
    while n not in (1, 3):
        n >>= 1
        p *= 2
    return p if n == 1 else p * 4


def glu_size(width: int, height: int, max_size: int | None = None) -> tuple[int, int]:
    """The level-0 size ``gluBuild2DMipmaps`` gives a ``width`` x ``height`` image.

    Parameters
    ----------
    width, height : int
        At least 1.
    max_size : int, optional
        ``GL_MAX_TEXTURE_SIZE``.  While a side is over it, both sides halve (GLU's proxy loop).
    """
    w, h = nearest_power(width), nearest_power(height)
    if max_size is not None:
        if isinstance(max_size, bool) or not isinstance(max_size, int | np.integer) or max_size < 1:
            raise ValueError(f"glu_size: max_size must be a positive integer, got {max_size!r:.40}")
        while (w > 1 and w > max_size) or (h > 1 and h > max_size):
            w, h = max(w // 2, 1), max(h // 2, 1)
    return w, h


def level_sizes(width: int, height: int, max_size: int | None = None) -> list[tuple[int, int]]:
    """``(width, height)`` of every level ``gluBuild2DMipmaps`` makes, level 0 to 1x1."""
    w, h = glu_size(width, height, max_size)
    sizes = [(w, h)]
    while w > 1 or h > 1:
        w, h = max(w // 2, 1), max(h // 2, 1)
        sizes.append((w, h))
    return sizes


def _halve(a: np.ndarray) -> np.ndarray:
    """GLU's ``halveImage_ubyte`` (and ``halve1Dimage_ubyte`` when a side is 1)."""
    h, w = a.shape[:2]
    s = a.astype(np.uint16)
    if h == 1 or w == 1:
        s = s.reshape(-1, 2, a.shape[2])
        out = (s[:, 0] + s[:, 1]) // 2
        return out.astype(np.uint8).reshape(max(h // 2, 1), max(w // 2, 1), a.shape[2])
    out = (s[0::2, 0::2] + s[0::2, 1::2] + s[1::2, 0::2] + s[1::2, 1::2] + 2) // 4
    return out.astype(np.uint8)


def _steps(n_in: int, n_out: int, clamp: bool):
    """GLU's box edges along one axis: int and float parts of each output's low and high edge,
    stepped in float32 as ``scale_internal_ubyte`` steps them."""
    conv = _F32(_F32(n_in) / _F32(n_out))
    conv_int = int(np.floor(conv))
    conv_float = _F32(conv - _F32(conv_int))
    lo_i, lo_f, hi_i, hi_f = 0, _F32(0), conv_int, conv_float
    rows = []
    for _ in range(n_out):
        if clamp and hi_i >= n_in:  # GLU clamps the row index at the top of each row
            hi_i = n_in - 1
        rows.append((lo_i, lo_f, hi_i, hi_f))
        lo_i, lo_f = hi_i, hi_f
        hi_i += conv_int
        hi_f = _F32(hi_f + conv_float)
        if hi_f > 1:
            hi_f = _F32(hi_f - _F32(1))
            hi_i += 1
    lo_i, lo_f, hi_i, hi_f = (np.array(c) for c in zip(*rows, strict=True))
    return conv, lo_i.astype(np.int64), lo_f.astype(_F32), hi_i.astype(np.int64), hi_f.astype(_F32)


def _scale_ubyte(px: np.ndarray, wout: int, hout: int, exact: bool) -> np.ndarray:
    """GLU's ``scale_internal_ubyte``, vectorised; float32 operations in GLU's order.

    Which of GLU's four cases an output texel takes depends on its row (does the box span more
    than one source row?) and its column (more than one source column?) separately, so each
    case is worked out on its own block of rows x columns."""
    hin, win, c = px.shape
    if win == 2 * wout and hin == 2 * hout:
        return _halve(px)
    convy, ly, lyf, hy, hyf = _steps(hin, hout, clamp=exact)
    convx, lx, lxf, hx, hxf = _steps(win, wout, clamp=False)
    area = _F32(convx * convy)
    src = px.astype(_F32)
    out = np.empty((hout, wout, c), np.uint8)
    multi_x = hx > lx
    band = max(1, (1 << 21) // max(1, wout * c))
    for r0 in range(0, hout, band):
        rows = np.arange(r0, min(hout, r0 + band))
        multi_y = hy[rows] > ly[rows]
        for ry in (True, False):
            for cx in (True, False):
                rsel, csel = rows[multi_y == ry], np.nonzero(multi_x == cx)[0]
                if len(rsel) and len(csel):
                    box = _box(src, area, (ly[rsel], lyf[rsel], hy[rsel], hyf[rsel]),
                               (lx[csel], lxf[csel], hx[csel], hxf[csel]), ry, cx)
                    out[np.ix_(rsel, csel)] = box
    return out


def _box(src, area, ys, xs, multi_y: bool, multi_x: bool) -> np.ndarray:
    """One of ``scale_internal_ubyte``'s cases for a block of output rows x columns."""
    hin, win = src.shape[:2]
    ly, lyf, hy, hyf = (a[:, None] for a in ys)  # (rows, 1)
    lx, lxf, hx, hxf = (a[None, :] for a in xs)  # (1, cols)
    one = _F32(1)
    shape = (ly.shape[0], lx.shape[1])
    nx = int(max(0, (hx - lx - 1).max()))
    ny = int(max(0, (hy - ly - 1).max()))

    def v(r, k):  # source texels, indices clamped (out-of-range ones only ever weigh 0)
        rows = src.take(np.clip(r[:, 0], 0, hin - 1), axis=0)
        return rows.take(np.clip(k[0], 0, win - 1), axis=1)

    def w(a):  # a weight per output texel, over its channels
        return np.broadcast_to(a, shape)[..., None]

    tot = np.zeros(shape + (src.shape[2],), _F32)

    def add(term, mask=None):  # adding 0.0 where the mask is off leaves a float unchanged
        if mask is not None and not mask.all():
            term = np.where(np.broadcast_to(mask, shape)[..., None], term, _F32(0))
        np.add(tot, term, out=tot)

    if multi_y and multi_x:
        for row, yw in ((ly, one - lyf), (hy, hyf)):  # the first and the last row
            add(v(row, lx) * w(yw * (one - lxf)))
            for t in range(nx):
                add(v(row, lx + 1 + t) * w(yw), lx + 1 + t < hx)
            add(v(row, hx) * w(yw * hxf))
        for u in range(ny):  # the first and last column, row by row
            m = ly + 1 + u
            add(v(m, lx) * w(one - lxf) + v(m, hx) * w(hxf), m < hy)
    elif multi_y:
        xp = hxf - lxf
        add(v(ly, lx) * w((one - lyf) * xp))
        for u in range(ny):
            add(v(ly + 1 + u, lx) * w(xp), ly + 1 + u < hy)
        add(v(hy, lx) * w(xp * hyf))
    elif multi_x:
        yp = hyf - lyf
        add(v(ly, lx) * w((one - lxf) * yp))
        for t in range(nx):
            add(v(ly, lx + 1 + t) * w(yp), lx + 1 + t < hx)
        add(v(ly, hx) * w(yp * hxf))
    else:
        add(v(ly, lx) * w((hyf - lyf) * (hxf - lxf)))
    for u in range(ny):  # the body: texels wholly inside the box
        for t in range(nx):
            add(v(ly + 1 + u, lx + 1 + t), (ly + 1 + u < hy) & (lx + 1 + t < hx))
    return np.clip(np.trunc(tot / area), 0, 255).astype(np.uint8)


def _pillow_resize(a: np.ndarray, size: tuple[int, int], resample) -> np.ndarray:
    from PIL import Image as PILImage

    c = a.shape[2]
    im = PILImage.fromarray(np.ascontiguousarray(a[..., 0] if c == 1 else a))
    out = np.asarray(im.resize(size, resample))
    return out.reshape(size[1], size[0], c)


def mipmap_chain(pixels: np.ndarray, filter: str = "box", *, max_size: int | None = None,
                 exact: bool = True) -> list[np.ndarray]:
    """Every mipmap level of ``pixels``, from level 0 (a power-of-two size) down to 1x1.

    Parameters
    ----------
    pixels : numpy.ndarray
        ``(height, width, channels)`` uint8 with 1 to 4 channels, rows in GL order.
    filter : {"box", "bilinear", "bicubic", "lanczos"}
        ``box`` is ``gluBuild2DMipmaps`` exactly (see the module docstring); the others use
        Pillow's resampling per level.
    max_size : int, optional
        ``GL_MAX_TEXTURE_SIZE``: level 0 is halved (both sides) until it fits, as GLU does.
    exact : bool
        Keep GLU's zeroed last row (see the module docstring); only affects ``box``.

    Returns
    -------
    list of numpy.ndarray
        Read-only ``(h, w, channels)`` uint8 arrays, sizes as ``level_sizes`` gives.
    """
    if filter not in MIPMAP_FILTERS:
        raise ValueError(f"mipmap_chain: filter must be one of {', '.join(MIPMAP_FILTERS)}, "
                         f"got {filter!r:.40}")
    a = pixels
    if not isinstance(a, np.ndarray) or a.dtype != np.uint8 or a.ndim != 3 \
            or not 1 <= a.shape[2] <= 4 or a.shape[0] < 1 or a.shape[1] < 1:
        raise ValueError(f"mipmap_chain: pixels must be an (h, w, 1..4) uint8 array, got "
                         f"{type(a).__name__} {getattr(a, 'shape', '')} {getattr(a, 'dtype', '')}")
    h, w = a.shape[:2]
    sizes = level_sizes(w, h, max_size)
    a = np.ascontiguousarray(a)
    if filter == "box":
        level = a if (w, h) == sizes[0] else _scale_ubyte(a, *sizes[0], exact)
        levels = [level]
        for _ in sizes[1:]:
            levels.append(_halve(levels[-1]))
    else:
        from PIL import Image as PILImage

        resample = {"bilinear": PILImage.Resampling.BILINEAR,
                    "bicubic": PILImage.Resampling.BICUBIC,
                    "lanczos": PILImage.Resampling.LANCZOS}[filter]
        levels = [a if (w, h) == sizes[0] else _pillow_resize(a, sizes[0], resample)]
        for size in sizes[1:]:
            levels.append(_pillow_resize(levels[-1], size, resample))
    result = []
    for level in levels:
        if level.flags.writeable or level is pixels:
            level = np.array(level, dtype=np.uint8, order="C")
        level.flags.writeable = False
        result.append(level)
    return result


def level_tint_colors(n: int) -> np.ndarray:
    """``n`` distinct, fully saturated RGB colours, one per mip level, for a "which level is
    sampled" view: red, green, blue, yellow, magenta, cyan first, then hues in between,
    taken from opposite sides of the colour wheel in turn so that neighbouring levels (which
    meet on screen) never get neighbouring hues.

    Returns
    -------
    numpy.ndarray
        Read-only ``(n, 3)`` uint8.
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 0 <= n <= 64:
        raise ValueError(f"level_tint_colors: n must be an integer 0..64, got {n!r:.40}")
    hues = [0, 1 / 3, 2 / 3, 1 / 6, 5 / 6, 1 / 2]
    k = 2
    while len(hues) < n:  # halve the gaps between the hues used so far
        between = [(2 * i + 1) / (6 * k) for i in range(3 * k)]
        half = len(between) // 2
        hues += [h for pair in zip(between[:half], between[half:], strict=True) for h in pair]
        k *= 2
    out = np.array([[round(255 * ch) for ch in colorsys.hsv_to_rgb(hue, 1.0, 1.0)]
                    for hue in hues[:n]], dtype=np.uint8).reshape(n, 3)
    out.flags.writeable = False
    return out
