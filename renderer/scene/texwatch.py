"""Texture image files watched on disk: an image that appears, or changes, is loaded again.

A texture whose image file was missing shows the placeholder; when the file comes back (or an
image editor saves over it) the app should show it without the user reloading the scene, as
Blender's auto-reload does.  ``ImageWatch.refresh(scene)`` is cheap enough to call on every
frame or from a timer: it does its work at most once per ``interval`` (1 s), and then makes
one ``os.stat`` per distinct image path.  A texture is loaded again when

* its file's signature (modification time, size, inode, mode) differs from the one seen last
  time, and the file is there (a file that goes away keeps the image in memory, as a save then
  keeps its bytes: see ``texfile.embeds_data``);
* or the file is there and the texture holds other bytes than the ones seen last time (an undo
  put back the bytes of before a reload);
* or, the first time the texture is seen, the file is there and the texture already showed
  the placeholder (the file was missing when the scene loaded).

Loading goes through the loader's own checks (``geometry.files.check_readable``: a regular
image file of bounded size, never a FIFO or a device) and ``Texture.reload``, which bumps the
texture so the renderer uploads it again; a file that cannot be used shows the placeholder with
``error`` saying why.  Built-in images, embedded images (``embed``: the scene file's bytes are
the image, whatever is on disk) and images inside other files (``model.glb#image0``) are not
watched.  No Qt here: the viewport calls ``refresh`` from a timer.
"""

from __future__ import annotations

import math
import os
import time

from .. import imaging
from .texfile import _readable_as_file, _textures
from .texture import BUILTIN_PREFIX, Texture

__all__ = ["ImageWatch", "INTERVAL"]

INTERVAL = 1.0  # seconds between two looks at the files


def _signature(ref: str):
    """What changes when the file is replaced or rewritten; None when there is no file."""
    try:
        st = os.stat(ref)
    except (OSError, ValueError):
        return None
    return (st.st_mtime_ns, st.st_size, st.st_ino, st.st_dev, st.st_mode)


def _watched(tex: Texture) -> bool:
    ref = tex.image
    return not ref.startswith(BUILTIN_PREFIX) and not tex.embed and _readable_as_file(ref)


def _read(ref: str):
    """``(bytes, image, None)`` of image file ``ref``, or ``(None, None, why)``."""
    from ..geometry.files import check_readable, read_bytes

    shown = os.path.basename(ref) or ref
    try:
        real = check_readable(ref, "image", shown=shown)
        data = read_bytes(real, label="image file")
        return data, imaging.decode_image(data, shown), None
    except (ValueError, OSError) as exc:
        return None, None, str(exc) or type(exc).__name__


class ImageWatch:
    """Notices image files of a scene's textures that appeared or changed, and reloads them.

    Parameters
    ----------
    interval : float
        Seconds between two looks at the files; calls in between return at once.
    clock : callable
        Monotonic seconds (tests pass their own).
    """

    def __init__(self, interval: float = INTERVAL, clock=time.monotonic):
        self.interval = float(interval)
        self.clock = clock
        self._next = -math.inf
        self._seen: dict[str, tuple] = {}  # texture id -> (image path, signature, bytes held)
        self._list_key = None
        self._list: list[Texture] = []
        self.stats = 0  # os.stat calls made (for tests: unchanged files cost one per interval)
        self.reloads = 0

    def _watched_textures(self, scene) -> list[Texture]:
        key = (id(scene), scene.topology_version, scene.state_version, scene.uniform_version)
        if key != self._list_key:  # the scene changed: walk it again (at most once per interval)
            self._list = [t for t in _textures(scene.root.walk()) if _watched(t)]
            self._list_key = key
        return self._list

    def refresh(self, scene, now: float | None = None) -> list[Texture]:
        """Look at the image files of ``scene``'s textures if ``interval`` has passed since the
        last look, and reload those that appeared or changed; the textures reloaded."""
        now = self.clock() if now is None else now
        if scene is None or now < self._next:
            return []
        self._next = now + self.interval
        sigs: dict[str, object] = {}
        reads: dict[str, tuple] = {}
        reloaded = []
        seen = {}
        for tex in self._watched_textures(scene):
            ref = tex.image
            if ref not in sigs:
                sigs[ref] = _signature(ref)
                self.stats += 1
            sig = sigs[ref]
            prev = self._seen.get(tex.id)
            if sig is None:
                stale = False
            elif prev is not None and prev[0] == ref:
                stale = sig != prev[1] or tex.data is not prev[2]
            else:
                stale = tex.resolved_error() is not None
            if stale:
                if ref not in reads:
                    reads[ref] = _read(ref)
                data, img, error = reads[ref]
                tex.reload(data, img, error)
                reloaded.append(tex)
                self.reloads += 1
            seen[tex.id] = (ref, sig, tex.data)
        self._seen = seen
        return reloaded
