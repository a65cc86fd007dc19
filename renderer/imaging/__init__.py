"""Images for texture mapping: decoding (Pillow), built-in procedural images, mipmap chains.

No GL and no Qt here.  An ``Image`` holds ``pixels``, a read-only ``(height, width, channels)``
uint8 array in OpenGL's row order (row 0 is t = 0, the *bottom* row of the picture as a file
stores it), so the array goes to ``glTexImage2D`` unchanged; ``channels`` is 3 (RGB) or 4 (RGBA).

API (used by ``renderer.scene.texture``, ``renderer.gl`` and the texture panel):

* ``decode_image(data, name) -> Image`` and ``load_image(path) -> Image``: raise ``ImageError``
  (a ``ValueError``) with one line naming the file and the problem.
* ``builtin_image(name) -> Image``; ``BUILTIN_IMAGES`` maps each name to a description.
* ``placeholder() -> Image``: the magenta checker drawn where an image could not be used.
* ``mipmap_chain(pixels, filter="box") -> list[np.ndarray]``: every level down to 1x1, as
  ``gluBuild2DMipmaps`` makes them.
"""

from .image import Image, ImageError, decode_image, load_image, placeholder, read_image_file
from .mipmap import mipmap_chain
from .procedural import BUILTIN_IMAGES, builtin_image

__all__ = ["Image", "ImageError", "decode_image", "load_image", "placeholder", "read_image_file",
           "mipmap_chain", "BUILTIN_IMAGES", "builtin_image"]
