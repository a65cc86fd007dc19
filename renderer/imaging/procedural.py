"""Built-in procedural images (first version: the checkerboard)."""

from __future__ import annotations

import numpy as np

from .image import Image, ImageError, _frozen

__all__ = ["BUILTIN_IMAGES", "builtin_image"]

BUILTIN_IMAGES = {"checkerboard": "8x8 black and white squares, 64x64 texels"}


def builtin_image(name: str) -> Image:
    if name not in BUILTIN_IMAGES:
        raise ImageError(f"no built-in image {name!r} (known: {', '.join(BUILTIN_IMAGES)})")
    y, x = np.mgrid[0:64, 0:64]
    on = ((x // 8 + y // 8) % 2).astype(np.uint8) * 255
    return Image(_frozen(np.repeat(on[..., None], 3, axis=2)), name, "built in")
