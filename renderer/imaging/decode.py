"""Decoding PNG, JPEG, BMP, TGA and GIF (first frame) with Pillow into an ``Image``.

Every pixel mode Pillow gives for those files becomes RGB, or RGBA when the image has an alpha
channel or transparency (a palette or colour-key ``tRNS``, a GIF transparent index):

* ``1`` and ``L`` are replicated to grey RGB, ``LA`` to grey RGBA; ``P``/``PA`` go through the
  palette (with its alpha, if any);
* 16-bit samples (``I;16*``; PNG's 16-bit RGB/RGBA/LA, which Pillow reads as 8-bit) keep their
  high byte, ``v >> 8``, the same rule for grey and colour (libpng's ``png_set_strip_16``);
  ``I`` (32-bit integers) is taken as 16-bit data and clipped to 0..65535 first;
* ``F`` (float) is in Pillow's 0..255 scale: rounded (half to even), clipped, NaN is 0;
* ``CMYK`` (JPEG, Adobe-inverted or not) and ``YCbCr`` use Pillow's conversions;
* a JPEG's EXIF orientation is applied.

The size the header claims is checked before anything is decoded: a PNG, GIF or BMP header is
read here directly, every format again after ``PIL.Image.open`` (which reads only the header),
against ``MAX_SIDE`` and ``MAX_PIXELS``.  Pillow's own decompression-bomb limit
(``Image.MAX_IMAGE_PIXELS``, larger than ours) is left as it is; its warning is turned into an
error with ``warnings.catch_warnings`` for the duration of ``open`` only (that context manager
changes the process's warning filters while it is active and is not thread-safe before Python
3.14: decode on one thread at a time, as the app does).

A truncated file is an error ("the file is truncated"), never a half-grey picture: Pillow's
``ImageFile.LOAD_TRUNCATED_IMAGES`` is left False (if other code sets it, truncated files load).
A file whose pixel data is complete but whose trailer is cut (a PNG without ``IEND``) loads.
"""

from __future__ import annotations

import io
import os
import struct
import warnings

import numpy as np

from .image import (
    MAX_FILE_BYTES,
    MAX_PIXELS,
    MAX_SIDE,
    Image,
    ImageError,
    _frozen,
    _one_line,
    label,
    read_image_file,
)

__all__ = ["decode_image", "load_image", "image_from_pil", "FORMATS"]

FORMATS = ("PNG", "JPEG", "BMP", "TGA", "GIF")

_MODE_TEXT = {"1": "1-bit (1)", "L": "greyscale (L)", "LA": "greyscale with alpha (LA)",
              "La": "greyscale with premultiplied alpha (La)", "P": "palette (P)",
              "PA": "palette with alpha (PA)", "I": "32-bit integer greyscale (I)",
              "F": "32-bit float greyscale (F)", "RGB": "RGB", "RGBA": "RGBA", "RGBX": "RGBX",
              "RGBa": "RGB with premultiplied alpha (RGBa)", "CMYK": "CMYK", "YCbCr": "YCbCr",
              "LAB": "CIE L*a*b* (LAB)", "HSV": "HSV"}


def _check_size(w: int, h: int, name: str) -> None:
    if w <= 0 or h <= 0:
        raise ImageError(f"image {name}: the image is {w}x{h}, it has no pixels")
    if w > MAX_SIDE or h > MAX_SIDE:
        raise ImageError(f"image {name}: the image is {w}x{h}, larger than the limit of "
                         f"{MAX_SIDE} pixels a side")
    if w * h > MAX_PIXELS:
        raise ImageError(f"image {name}: the image is {w}x{h} ({w * h / 2**20:,.0f} Mpixel), "
                         f"more than the {MAX_PIXELS // 2**20} Mpixel limit")


def _header_size(data: bytes):
    """(width, height) from a PNG, GIF or BMP header, or None (other formats, short data)."""
    if data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR" and len(data) >= 24:
        return struct.unpack(">II", data[16:24])
    if data[:6] in (b"GIF87a", b"GIF89a") and len(data) >= 10:
        return struct.unpack("<HH", data[6:10])
    if data[:2] == b"BM" and len(data) >= 26:
        if struct.unpack("<I", data[14:18])[0] == 12:
            return struct.unpack("<HH", data[18:22])
        w, h = struct.unpack("<ii", data[18:26])
        return abs(w), abs(h)
    return None


def _signature(data: bytes) -> str | None:
    """The format a file's first bytes announce (TGA has no signature), or None."""
    for magic, kind in ((b"\x89PNG\r\n\x1a\n", "PNG"), (b"\xff\xd8\xff", "JPEG"),
                        (b"GIF87a", "GIF"), (b"GIF89a", "GIF"), (b"BM", "BMP")):
        if data.startswith(magic):
            return kind
    return None


def _grey(g: np.ndarray, alpha=None) -> np.ndarray:
    planes = [g, g, g] + ([np.where(alpha, 255, 0).astype(np.uint8)] if alpha is not None else [])
    return np.stack(planes, axis=2)


def _describe(mode: str, rawmode, transparency, animated: bool, orientation: int) -> str:
    if mode.startswith("I;16"):
        text = f"16-bit greyscale ({mode})"
    elif isinstance(rawmode, str) and ";16" in rawmode:
        base = rawmode.split(";")[0]
        text = f"{_MODE_TEXT.get(base, base)}, 16 bits per channel"
    else:
        text = _MODE_TEXT.get(mode, mode)
    if transparency is not None and "A" not in mode:
        text += " with transparency"
    if animated:
        text += ", first frame of an animation"
    if orientation > 1:
        text += f", EXIF orientation {orientation} applied"
    return text


def _to_array(im, rawmode=None):
    """Top-down (h, w, 3|4) uint8 pixels of a loaded Pillow image, and warnings."""
    mode, notes = im.mode, []
    t = im.info.get("transparency")
    if mode == "1":
        return _grey(np.asarray(im.convert("L"))), notes
    if mode == "L":
        g = np.asarray(im)
        return _grey(g, g != t if isinstance(t, int) else None), notes
    if mode == "I" or mode.startswith("I;16"):
        v = np.asarray(im).astype(np.int64)
        g = (np.clip(v, 0, 65535) >> 8).astype(np.uint8)
        return _grey(g, v != t if isinstance(t, int) else None), notes
    if mode == "F":
        v = np.nan_to_num(np.asarray(im, dtype=np.float64), nan=0.0, posinf=255.0, neginf=0.0)
        return _grey(np.clip(np.rint(v), 0, 255).astype(np.uint8)), notes
    if mode in ("LA", "La"):
        a = np.asarray(im.convert("LA") if mode == "La" else im)
        return np.stack([a[..., 0]] * 3 + [a[..., 1]], axis=2), notes
    if mode in ("P", "PA"):
        alpha = mode == "PA" or t is not None or (im.palette is not None and "A" in im.palette.mode)
        return np.asarray(im.convert("RGBA" if alpha else "RGB")), notes
    if mode == "RGB":
        a = np.asarray(im)
        if isinstance(t, tuple) and len(t) == 3:
            key = np.array(t, dtype=np.int64)
            if isinstance(rawmode, str) and ";16" in rawmode:
                key >>= 8
                notes.append("16-bit colour key (tRNS) matched on the high byte of each channel")
            return np.concatenate([a, np.where(np.all(a == key, axis=2), 0, 255).astype(
                np.uint8)[..., None]], axis=2), notes
        return a, notes
    if mode == "RGBA":
        return np.asarray(im), notes
    if mode == "RGBX":
        return np.asarray(im)[..., :3], notes
    if mode == "RGBa":
        return np.asarray(im.convert("RGBA")), notes
    try:
        has_alpha = "A" in im.getbands() or "a" in im.getbands()
        return np.asarray(im.convert("RGBA" if has_alpha else "RGB")), notes
    except (ValueError, OSError) as exc:
        raise ImageError(f"pixel mode {mode} cannot be converted ({_one_line(exc)})") from None


def image_from_pil(im, name: str = "image", source_format: str | None = None) -> Image:
    """An ``Image`` from a Pillow image of any mode (flipped so that row 0 is the bottom).

    Parameters
    ----------
    im : PIL.Image.Image
    name : str
    source_format : str, optional
        Defaults to a description of ``im``'s size and mode.
    """
    name = label(name)
    _check_size(im.width, im.height, name)
    try:
        im.load()
        px, notes = _to_array(im)
    except ImageError as exc:
        raise ImageError(f"image {name}: {exc}") from None
    except Exception as exc:  # a lazily opened image whose data is bad
        raise _load_error(name, exc) from None
    if source_format is None:
        desc = _describe(im.mode, None, im.info.get("transparency"), False, 0)
        source_format = f"{im.width}x{im.height}, {desc}"
    return Image(_frozen(px[::-1]), name, source_format, tuple(notes))


def _rawmode(im):
    """The raw mode of the first tile ("RGB;16B" for a 16-bit PNG), or None."""
    try:
        args = im.tile[0][3]
    except (IndexError, TypeError):
        return None
    if isinstance(args, tuple) and args:
        args = args[0]
    return args if isinstance(args, str) else None


def _orientation(im) -> int:
    """The EXIF orientation (1..8) of a JPEG, 1 when there is none or it cannot be read."""
    try:
        value = int(im.getexif().get(0x0112, 1) or 1)
    except Exception:  # a damaged EXIF block does not spoil the pixels
        return 1
    return value if 1 <= value <= 8 else 1


def _load_error(name: str, exc: Exception) -> ImageError:
    text = _one_line(exc) or type(exc).__name__
    if "truncated" in text.lower() or isinstance(exc, EOFError):
        return ImageError(f"image {name}: the file is truncated ({text})")
    return ImageError(f"image {name}: the file is corrupt ({text})")


def decode_image(data, name: str = "image") -> Image:
    """Decode the bytes of a PNG, JPEG, BMP, TGA or GIF file.

    Parameters
    ----------
    data : bytes-like
        The whole file.
    name : str
        The file's name, for messages and ``Image.name``.

    Raises
    ------
    ImageError
        One line naming ``name`` and the problem: empty, too large, unknown format, 0x0,
        dimensions over ``MAX_SIDE``/``MAX_PIXELS`` (checked from the header, before decoding),
        a possible decompression bomb, truncated, or corrupt.
    """
    from PIL import Image as PILImage
    from PIL import ImageOps

    name = label(name)
    if not isinstance(data, bytes | bytearray | memoryview):
        raise ImageError(f"image {name}: expected the file's bytes, got {type(data).__name__}")
    data = bytes(data)
    if not data:
        raise ImageError(f"image {name}: the file is empty")
    if len(data) > MAX_FILE_BYTES:
        raise ImageError(f"image {name}: the file is {len(data) / 2**20:,.0f} MiB, larger than "
                         f"the {MAX_FILE_BYTES // 2**20} MiB limit")
    claimed = _header_size(data)
    if claimed is not None:
        _check_size(*claimed, name)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", PILImage.DecompressionBombWarning)
            im = PILImage.open(io.BytesIO(data), formats=FORMATS)
    except PILImage.UnidentifiedImageError:
        kind = _signature(data)
        if kind:
            raise ImageError(f"image {name}: a {kind} file whose header is truncated or "
                             f"damaged") from None
        raise ImageError(f"image {name}: not a PNG, JPEG, BMP, TGA or GIF file "
                         f"(unknown format)") from None
    except (PILImage.DecompressionBombError, PILImage.DecompressionBombWarning) as exc:
        raise ImageError(f"image {name}: refused as a possible decompression bomb "
                         f"({_one_line(exc)})") from None
    except Exception as exc:  # Pillow's plugins raise many kinds for a bad header
        raise _load_error(name, exc) from None
    with im:
        w, h = im.size
        _check_size(w, h, name)
        fmt, mode0 = im.format, im.mode
        rawmode = _rawmode(im)
        extra = []
        try:
            animated = bool(getattr(im, "is_animated", False))
        except Exception:  # a damaged second frame does not spoil the first
            animated = True
            extra.append("the data after the first frame is damaged or truncated")
        try:
            im.seek(0)
            im.load()
            orientation = _orientation(im) if fmt == "JPEG" else 1
            src = ImageOps.exif_transpose(im) if orientation > 1 else im
            px, notes = _to_array(src, rawmode)
        except ImageError as exc:
            raise ImageError(f"image {name}: {exc}") from None
        except MemoryError:
            raise ImageError(f"image {name}: not enough memory to decode {w}x{h}") from None
        except Exception as exc:  # truncated and corrupt data: OSError, SyntaxError, ...
            raise _load_error(name, exc) from None
        desc = _describe(mode0, rawmode, im.info.get("transparency"), animated, orientation)
    return Image(_frozen(px[::-1]), name, f"{fmt} {w}x{h}, {desc}", tuple(extra + notes))


def load_image(path) -> Image:
    """``decode_image`` of the file ``path`` (read with ``read_image_file``)."""
    text = os.fspath(path) if isinstance(path, (str, os.PathLike)) else str(path)
    return decode_image(read_image_file(path), os.path.basename(text) or text)
