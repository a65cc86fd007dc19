"""Images for texture mapping: decoding (Pillow), built-in procedural images, mipmap chains.

No GL and no Qt here.  An ``Image`` holds ``pixels``, a read-only ``(height, width, channels)``
uint8 array in OpenGL's row order (row 0 is t = 0, the *bottom* row of the picture as a file
stores it), so the array goes to ``glTexImage2D`` unchanged; ``channels`` is 3 (RGB) or 4 (RGBA).

API (used by ``renderer.scene.texture``, ``renderer.gl`` and the texture panel):

* ``read_image_file(path) -> bytes``, ``decode_image(data, name) -> Image`` and
  ``load_image(path) -> Image``: raise ``ImageError`` (a ``ValueError``) with one line naming
  the file and the problem.  ``image_from_pil(im)`` converts a Pillow image of any mode.
* ``fit_max_size(image, max_size) -> Image``: scaled down to ``GL_MAX_TEXTURE_SIZE``, with a
  line in ``warnings``.
* ``builtin_image(name) -> Image``; ``BUILTIN_IMAGES`` maps each name to a description.
* ``placeholder() -> Image``: the magenta and black checker drawn where an image could not be used.
* ``mipmap_chain(pixels, filter="box") -> list[np.ndarray]``: every level down to 1x1; ``box``
  is exactly what ``gluBuild2DMipmaps`` makes (see ``mipmap``).  ``level_sizes(w, h)`` and
  ``glu_size(w, h)`` give the sizes, ``level_tint_colors(n)`` the debug colours per level.
"""

from .decode import FORMATS, decode_image, image_from_pil, load_image
from .image import (
                    MAX_FILE_BYTES,
                    MAX_PIXELS,
                    MAX_SIDE,
                    Image,
                    ImageError,
                    fit_max_size,
                    placeholder,
                    read_image_file,
)
from .mipmap import MIPMAP_FILTERS, glu_size, level_sizes, level_tint_colors, mipmap_chain
from .procedural import BUILTIN_IMAGES, builtin_image

__all__ = ["Image", "ImageError", "decode_image", "load_image", "placeholder", "read_image_file",
           "image_from_pil", "fit_max_size", "FORMATS", "MAX_FILE_BYTES", "MAX_SIDE",
           "MAX_PIXELS", "mipmap_chain", "level_sizes", "glu_size", "level_tint_colors",
           "MIPMAP_FILTERS", "BUILTIN_IMAGES", "builtin_image"]
