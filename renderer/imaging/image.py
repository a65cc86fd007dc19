"""``Image`` and decoding (first version: the helper that owns this module extends it)."""

from __future__ import annotations

import io
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Image", "ImageError", "decode_image", "load_image", "placeholder", "read_image_file"]


class ImageError(ValueError):
    pass


@dataclass(frozen=True)
class Image:
    pixels: np.ndarray  # (h, w, 3|4) uint8, row 0 = bottom
    name: str = "image"
    source_format: str = ""  # e.g. "PNG, palette (P)"
    warnings: tuple[str, ...] = field(default=())

    @property
    def width(self) -> int:
        return int(self.pixels.shape[1])

    @property
    def height(self) -> int:
        return int(self.pixels.shape[0])

    @property
    def channels(self) -> int:
        return int(self.pixels.shape[2])

    @property
    def format(self) -> str:
        return "rgba" if self.channels == 4 else "rgb"


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=np.uint8)
    a.flags.writeable = False
    return a


def decode_image(data: bytes, name: str = "image") -> Image:
    from PIL import Image as PILImage

    try:
        im = PILImage.open(io.BytesIO(data))
        im.load()
    except Exception as exc:
        raise ImageError(f"image {name}: cannot be read ({exc})") from None
    src = f"{im.format}, {im.mode}"
    im = im.convert("RGBA" if "A" in im.getbands() or "transparency" in im.info else "RGB")
    px = np.asarray(im)[::-1]
    return Image(_frozen(px), name, src)


def read_image_file(path) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as exc:
        raise ImageError(f"image {path}: {exc.strerror or exc}") from None


def load_image(path) -> Image:
    return decode_image(read_image_file(path), str(path))


def placeholder() -> Image:
    y, x = np.mgrid[0:64, 0:64]
    on = ((x // 8 + y // 8) % 2).astype(bool)
    px = np.zeros((64, 64, 3), np.uint8)
    px[on] = (255, 0, 255)
    px[~on] = (40, 0, 40)
    return Image(_frozen(px), "placeholder", "built in")
