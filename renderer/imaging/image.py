"""``Image`` (pixels for ``glTexImage2D``), reading image files safely, and fitting to a size.

Reading a file (``read_image_file``) never blocks and never reads without bound: the path is
``stat``-ed first and only a regular file no larger than ``MAX_FILE_BYTES`` is opened, with
``O_NONBLOCK`` and a second ``fstat`` on the open descriptor (so a FIFO or a device swapped in
between is refused, not waited on).  This is the same rule as ``renderer.scene.fileio``, written
again here because ``imaging`` sits below ``scene`` and must not import it.

Decoding (``decode.py``) checks the size an image's header claims before any pixel is decoded.
Every failure is an ``ImageError``: a ``ValueError`` whose message is one line,
``"image NAME: what is wrong"``.
"""

from __future__ import annotations

import errno
import os
import stat
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Image", "ImageError", "read_image_file", "placeholder", "fit_max_size", "label",
           "MAX_FILE_BYTES", "MAX_SIDE", "MAX_PIXELS"]

MAX_FILE_BYTES = 256 * 2**20
"""Largest image file read or decoded (256 MiB)."""
MAX_SIDE = 16384
"""Largest width or height accepted (llvmpipe's ``GL_MAX_TEXTURE_SIZE``)."""
MAX_PIXELS = 64 * 2**20
"""Largest width x height accepted (64 Mpixel, 256 MiB as RGBA)."""


class ImageError(ValueError):
    """An image that cannot be used; the message is one line naming the image and the problem."""


def label(name) -> str:
    """``name`` made safe for a one-line message (control characters escaped, length capped)."""
    s = str(name)
    if not s.isprintable():
        s = s.encode("unicode_escape", "backslashreplace").decode("ascii")
    return s if len(s) <= 200 else s[:97] + "..." + s[-100:]


def _one_line(text) -> str:
    s = " ".join(str(text).split())
    return s if len(s) <= 160 else s[:157] + "..."


@dataclass(frozen=True)
class Image:
    """A decoded image, ready for ``glTexImage2D``.

    Attributes
    ----------
    pixels : numpy.ndarray
        ``(height, width, channels)`` uint8, read-only; row 0 is the *bottom* row of the
        picture (t = 0), OpenGL's order.  ``channels`` is 3 (RGB) or 4 (RGBA).
    name : str
        What the image is called in messages (a file name, or a built-in image's name).
    source_format : str
        What the original was, e.g. ``"PNG 640x480, palette (P) with transparency"``.
    warnings : tuple of str
        Things a user should know (the image was scaled down, a colour key was approximated).
    """

    pixels: np.ndarray
    name: str = "image"
    source_format: str = ""
    warnings: tuple[str, ...] = field(default=())

    def __post_init__(self):
        px = self.pixels
        if not isinstance(px, np.ndarray) or px.dtype != np.uint8 or px.ndim != 3 \
                or px.shape[2] not in (3, 4) or px.shape[0] < 1 or px.shape[1] < 1:
            shape = getattr(px, "shape", None)
            raise ValueError(f"Image {label(self.name)}: pixels must be an (h, w, 3|4) uint8 "
                             f"array, got {type(px).__name__} {shape} {getattr(px, 'dtype', '')}")
        if px.flags.writeable or not px.flags.c_contiguous:
            px = np.array(px, dtype=np.uint8, order="C")
            px.flags.writeable = False
            object.__setattr__(self, "pixels", px)
        object.__setattr__(self, "warnings", tuple(str(w) for w in self.warnings))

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
        """``"rgb"`` or ``"rgba"``."""
        return "rgba" if self.channels == 4 else "rgb"


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=np.uint8, order="C")
    a.flags.writeable = False
    return a


_REASONS = {errno.ENOENT: "the file does not exist", errno.ENOTDIR: "a part of the path is not a folder",
            errno.EACCES: "permission denied", errno.EPERM: "permission denied",
            errno.EISDIR: "it is a folder", errno.ENAMETOOLONG: "the name is too long",
            errno.ELOOP: "too many levels of symbolic links", errno.ENXIO: "no such device"}


def _os_reason(exc: OSError) -> str:
    return _REASONS.get(exc.errno, exc.strerror or type(exc).__name__)


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder, not an image file"
    if stat.S_ISFIFO(mode):
        return "a FIFO, not a regular file"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device, not a regular file"
    if stat.S_ISSOCK(mode):
        return "a socket, not a regular file"
    return "not a regular file"


def read_image_file(path) -> bytes:
    """The bytes of the image file ``path``.

    Raises
    ------
    ImageError
        The file is missing, unreadable, not a regular file (a folder, FIFO, device or socket:
        refused at once, never waited on), or larger than ``MAX_FILE_BYTES``.
    """
    # the bare file name, as ``decode_image``'s messages have it (the full path is in the field)
    name = label((os.path.basename(os.fspath(path)) or os.fspath(path))
                 if isinstance(path, (str, os.PathLike)) else path)
    try:
        st = os.stat(path)
    except (OSError, ValueError, TypeError) as exc:
        why = _os_reason(exc) if isinstance(exc, OSError) else f"not a valid path ({_one_line(exc)})"
        raise ImageError(f"image {name}: {why}") from None
    if not stat.S_ISREG(st.st_mode):
        raise ImageError(f"image {name}: the file is {_kind(st.st_mode)}")
    if st.st_size > MAX_FILE_BYTES:
        raise ImageError(f"image {name}: the file is {st.st_size / 2**20:,.0f} MiB, larger than "
                         f"the {MAX_FILE_BYTES // 2**20} MiB limit")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        raise ImageError(f"image {name}: cannot open the file ({_os_reason(exc)})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):  # swapped for something else after the stat above
            raise ImageError(f"image {name}: the file is {_kind(st.st_mode)}")
        chunks, size = [], 0
        while True:
            b = os.read(fd, 1 << 20)
            if not b:
                break
            size += len(b)
            if size > MAX_FILE_BYTES:
                raise ImageError(f"image {name}: the file is larger than the "
                                 f"{MAX_FILE_BYTES // 2**20} MiB limit")
            chunks.append(b)
    except OSError as exc:
        raise ImageError(f"image {name}: cannot read the file ({_os_reason(exc)})") from None
    finally:
        os.close(fd)
    return b"".join(chunks)


_PLACEHOLDER = None


def placeholder() -> Image:
    """The image drawn where an image could not be used: a 64x64 magenta and black checker
    of 8x8-texel squares."""
    global _PLACEHOLDER
    if _PLACEHOLDER is None:
        y, x = np.mgrid[0:64, 0:64]
        on = ((x // 8 + y // 8) % 2).astype(bool)
        px = np.zeros((64, 64, 3), np.uint8)
        px[on] = (255, 0, 255)
        _PLACEHOLDER = Image(_frozen(px), "placeholder", "built in (placeholder)")
    return _PLACEHOLDER


def fit_max_size(image: Image, max_size: int) -> Image:
    """``image`` scaled down (keeping its aspect ratio) so neither side exceeds ``max_size``.

    Parameters
    ----------
    image : Image
    max_size : int
        Usually ``GL_MAX_TEXTURE_SIZE``.

    Returns
    -------
    Image
        ``image`` itself when it fits; otherwise a Lanczos-filtered copy whose ``warnings``
        gain one line saying what was done.
    """
    if isinstance(max_size, bool) or not isinstance(max_size, int | np.integer) or max_size < 1:
        raise ValueError(f"fit_max_size: max_size must be a positive integer, got {max_size!r:.40}")
    w, h = image.width, image.height
    if max(w, h) <= max_size:
        return image
    from PIL import Image as PILImage

    f = max_size / max(w, h)
    nw, nh = min(max_size, max(1, round(w * f))), min(max_size, max(1, round(h * f)))
    im = PILImage.fromarray(np.ascontiguousarray(image.pixels))  # RGB or RGBA from the shape
    px = np.asarray(im.resize((nw, nh), PILImage.Resampling.LANCZOS))
    note = (f"{w}x{h} is larger than the maximum texture size {int(max_size)}; "
            f"scaled down to {nw}x{nh}")
    return Image(_frozen(px), image.name, image.source_format, image.warnings + (note,))
