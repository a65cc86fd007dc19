"""Built-in procedural images (``builtin:NAME`` in a Texture), including the course's test
patterns (section 3.2, figures 3.2 to 3.5).

Every image is deterministic, power-of-two sized, and made once and cached (its pixels are
read-only).  Pixel rows are in GL order (row 0 is t = 0), so "up" in a description is +t.
Pictures with text (``uv_grid``) are drawn top-down with Pillow's ``ImageDraw`` and its
default font, then flipped.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from .image import Image, ImageError, _frozen

__all__ = ["BUILTIN_IMAGES", "builtin_image"]

BUILTIN_IMAGES = {
    "checkerboard": "8x8 black and white squares, 64x64 texels",
    "bricks": "running-bond red bricks in pale mortar, tiling, 128x128",
    "uv_grid": "8x8 labelled cells A1..H8 (A..H along +s, 1..8 along +t) with +s and +t "
               "arrows in each cell, 256x256",
    "gradient": "s to red, t to green: texel (s, t) is (s, t, 0), 256x256",
    "mip_test": "figure 3.5 (a): 16x16 with detail at every scale (quadrants, 4-texel checker, "
                "2-texel dots, 1-texel dither), so each mip level looks different",
    "fine_checker": "figure 3.5 (b, c): a 1-texel black and white checker, 256x256, that "
                    "shimmers when minified without mipmaps",
    "zone_plate": "cos(pi r^2 / 256) rings up to the Nyquist frequency at the edges, 256x256 "
                  "(aliasing shows as moire)",
    "decal": "RGBA 128x128: a yellow star with a black outline in a half-transparent blue "
             "ring on a transparent background, for decal, blend and replace on RGBA",
}


def _checkerboard() -> np.ndarray:
    y, x = np.mgrid[0:64, 0:64]
    on = ((x // 8 + y // 8) % 2).astype(np.uint8) * 255
    return np.repeat(on[..., None], 3, axis=2)


def _bricks() -> np.ndarray:
    n, bw, bh, mortar = 128, 32, 16, 2
    y, x = np.mgrid[0:n, 0:n]
    row = y // bh
    xs = (x + (row % 2) * (bw // 2)) % n
    col = xs // bw
    in_mortar = ((y % bh) < mortar) | ((xs % bw) < mortar)
    brick_id = row * (n // bw) + col
    shade = ((brick_id * 2654435761) >> 7) % 41 - 20  # a fixed hash: each brick its own shade
    px = np.empty((n, n, 3), np.int64)
    px[..., 0], px[..., 1], px[..., 2] = 170 + shade, 62 + shade // 2, 40 + shade // 3
    px[in_mortar] = (205, 200, 188)
    return np.clip(px, 0, 255).astype(np.uint8)


def _uv_grid() -> np.ndarray:
    from PIL import Image as PILImage
    from PIL import ImageDraw, ImageFont

    n, cells = 256, 8
    c = n // cells
    im = PILImage.new("RGB", (n, n))
    draw = ImageDraw.Draw(im)
    font = ImageFont.load_default()
    for ci in range(cells):
        for ri in range(cells):
            x0, y0 = ci * c, (cells - 1 - ri) * c  # picture coordinates: row 1 at the bottom
            fill = (235, 235, 228) if (ci + ri) % 2 == 0 else (170, 196, 232)
            draw.rectangle((x0, y0, x0 + c - 1, y0 + c - 1), fill=fill)
            text = f"{'ABCDEFGH'[ci]}{ri + 1}"
            draw.text((x0 + c / 2 + 2, y0 + c / 2 - 2), text, fill=(0, 0, 0), font=font,
                      anchor="mm")
            yb, xl = y0 + c - 4, x0 + 3  # the +s arrow along the bottom, +t up the left side
            draw.line((xl, yb, x0 + c - 5, yb), fill=(220, 0, 0))
            draw.polygon(((x0 + c - 3, yb), (x0 + c - 7, yb - 3), (x0 + c - 7, yb + 3)),
                         fill=(220, 0, 0))
            draw.line((xl, yb, xl, y0 + 4), fill=(0, 150, 0))
            draw.polygon(((xl, y0 + 2), (xl - 3, y0 + 6), (xl + 3, y0 + 6)), fill=(0, 150, 0))
    return np.asarray(im)[::-1]


def _gradient() -> np.ndarray:
    t, s = np.mgrid[0:256, 0:256]
    return np.stack([s, t, np.zeros_like(s)], axis=2).astype(np.uint8)


def _mip_test() -> np.ndarray:
    y, x = np.mgrid[0:16, 0:16]
    quad = np.array([[(220, 40, 40), (40, 170, 40)], [(40, 70, 220), (230, 200, 30)]], float)
    px = quad[y // 8, x // 8]
    px *= np.where((x // 4 + y // 4) % 2 == 0, 1.0, 0.55)[..., None]
    dots = np.isin(x % 8, (3, 4)) & np.isin(y % 8, (3, 4))
    px[dots] = (255, 255, 255)
    dither = ((x + y) % 2 == 0) & ~dots
    px[dither] = px[dither] * 0.5 + 127.5
    return np.rint(px).astype(np.uint8)


def _fine_checker() -> np.ndarray:
    y, x = np.mgrid[0:256, 0:256]
    on = ((x + y) % 2).astype(np.uint8) * 255
    return np.repeat(on[..., None], 3, axis=2)


def _zone_plate() -> np.ndarray:
    y, x = np.mgrid[0:256, 0:256] - 127.5
    g = np.rint(127.5 + 127.5 * np.cos(np.pi * (x * x + y * y) / 256.0)).astype(np.uint8)
    return np.repeat(g[..., None], 3, axis=2)


def _decal() -> np.ndarray:
    n = 128
    y, x = (np.mgrid[0:n, 0:n] + 0.5 - n / 2) / (n / 2)
    r, a = np.hypot(x, y), np.arctan2(y, x) - np.pi / 2
    # a five-pointed star: radius between inner and outer, by angle
    k = np.abs(((a * 5 / (2 * np.pi)) % 1.0) - 0.5) * 2  # 1 at a point, 0 between points
    edge = 0.3 + 0.38 * k
    px = np.zeros((n, n, 4), np.uint8)
    ring = (r > 0.8) & (r < 0.96)
    px[ring] = (40, 90, 230, 128)
    outline = r < edge + 0.06
    px[outline] = (0, 0, 0, 255)
    px[r < edge] = (250, 215, 30, 255)
    return px


_MAKERS = {"checkerboard": _checkerboard, "bricks": _bricks, "uv_grid": _uv_grid,
           "gradient": _gradient, "mip_test": _mip_test, "fine_checker": _fine_checker,
           "zone_plate": _zone_plate, "decal": _decal}


@cache
def _make(name: str) -> Image:
    return Image(_frozen(_MAKERS[name]()), name, "built in")


def builtin_image(name: str) -> Image:
    """The built-in image ``name`` (a key of ``BUILTIN_IMAGES``).

    Raises
    ------
    ImageError
        ``name`` is not a built-in image.
    """
    if not isinstance(name, str) or name not in BUILTIN_IMAGES:
        raise ImageError(f"no built-in image {name!r:.40} (known: {', '.join(BUILTIN_IMAGES)})")
    return _make(name)
