"""Mipmap chains (first version: box filter on power-of-two sizes)."""

from __future__ import annotations

import numpy as np

__all__ = ["mipmap_chain"]


def mipmap_chain(pixels: np.ndarray, filter: str = "box") -> list[np.ndarray]:
    levels = [np.asarray(pixels, dtype=np.uint8)]
    while levels[-1].shape[0] > 1 or levels[-1].shape[1] > 1:
        a = levels[-1].astype(np.float64)
        h, w = a.shape[:2]
        if h > 1:
            a = (a[0::2] + a[1::2]) / 2
        if w > 1:
            a = (a[:, 0::2] + a[:, 1::2]) / 2
        levels.append(np.floor(a + 0.5).astype(np.uint8))
    return levels
