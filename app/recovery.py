"""Autosave and crash recovery.

While a document has unsaved changes, it is written every ``interval`` seconds (30 by default,
the ``autosave/interval`` setting) to ``<data>/recovery/autosave-<pid>.json``.  The scene is
serialised on the GUI thread (fast, and the scene is not thread-safe) and the file is written
atomically on a worker thread.  A clean exit, or a save, removes the file; a file whose process
is gone means the app crashed or was killed, and the next start offers to restore it.

Everything Frustum autosaves, it restores: an image whose bytes travel with the scene (``embed``,
or an image file that is gone) is kept, when it is large, in a file of its own next to the
autosave (``autosave-<pid>.image-<n>.img``, raw bytes, named under the texture's ``data_file``)
instead of as base64 in the JSON.  A scene file limits an embedded image to 192 MiB (its base64
must fit the 256 MiB a scene file may be), but an image that large, or a few smaller ones, got
into the document from an image file and must not make its autosave unreadable.  Side files
rather than a looser limit for autosaves: the JSON stays small (read, parsed and written in
moments, under the scene-file limit whatever the images), the bytes are not base64-encoded on
the GUI thread each time, and an image file is written once, not at every autosave, while the
texture holds the same bytes.  The reader takes only plain side-file names of the autosave's
own folder.  A side file goes when its autosave goes (``remove_autosave``), or when the
autosave no longer uses it.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

from PySide6.QtCore import QObject, QRunnable, QStandardPaths, QThreadPool, QTimer

from renderer.scene import loads
from renderer.scene.fileio import (
    atomic_write_bytes,
    atomic_write_text,
    clean_orphan_temps,
    read_bytes_bounded,
)
from renderer.scene.limits import MAX_SCENE_FILE_BYTES
from renderer.scene.serialize import dict_to_text, scene_to_dict

__all__ = ["Recovery", "data_dir", "autosave_text", "read_autosave", "autosave_origin", "autosave_title",
           "remove_autosave", "INLINE_IMAGE_BYTES"]

#: image bytes up to this size stay in the autosave's JSON (as base64); larger ones, or any over
#: the scene file's embedded-image limit, go to a side file
INLINE_IMAGE_BYTES = 1024 * 1024
DATA_FILE = "data_file"  # a texture's key in an autosave: its bytes are in this side file
_SIDE_NAME = re.compile(r"autosave-[0-9]+\.image-[0-9]+\.img")

AUTOSAVE_OF = "autosave_of"  # top-level key of an autosave: the document's own file, if any


AUTOSAVE_TITLE = "autosave_title"  # ... and the name an unsaved document had ("Example 6")


def inline_limit() -> int:
    """The most image bytes an autosave keeps in its JSON."""
    from renderer.scene import texfile

    return min(INLINE_IMAGE_BYTES, texfile.MAX_EMBEDDED_IMAGE_BYTES)


def autosave_text(scene, document_path, title: str | None = None, *, side=None) -> str:
    """The autosave of ``scene``: a scene file whose mesh references are absolute (so it reopens
    from the recovery folder) and that remembers the document's own file and title.  ``side``
    (called with a texture whose bytes travel with the file, if they are over ``inline_limit``)
    returns the side file that will hold them; without it they are embedded as base64."""
    hook = None
    if side is not None:
        limit = inline_limit()

        def hook(tex):
            return side(tex) if len(tex.data) > limit else None
    d = scene_to_dict(scene, None, side=hook)
    d[AUTOSAVE_OF] = str(Path(document_path).absolute()) if document_path else None
    d[AUTOSAVE_TITLE] = title
    return dict_to_text(d)


def _head_string(path, key: str) -> str | None:
    """A string the autosave writes on its first line, read without loading the scene."""
    try:
        with open(path, "rb") as f:
            head = f.read(65536).decode("utf-8", "replace")
    except OSError:
        return None
    m = re.search(rf'"{key}": ("(?:[^"\\]|\\.)*")', head.split("\n", 1)[0])
    if not m:
        return None
    try:
        return json.loads(m.group(1))
    except ValueError:
        return None


def autosave_origin(path) -> Path | None:
    """The document an autosave was made of; None for an unsaved document."""
    p = _head_string(path, AUTOSAVE_OF)
    return Path(p) if p else None


def autosave_title(path) -> str | None:
    """The title an unsaved document had when it was autosaved ("Example 6"), if any."""
    return _head_string(path, AUTOSAVE_TITLE) or None


def read_autosave(path, *, warnings: list | None = None) -> tuple:
    """``(scene, document_path or None)`` from an autosave; ValueError (one line) if it fails.
    ``warnings``, if given, gets one line for each texture whose image cannot be used (the
    scene is restored all the same; those textures show the placeholder)."""
    path = Path(path)
    text = read_bytes_bounded(path, MAX_SCENE_FILE_BYTES, "autosave").decode("utf-8", "replace")
    scene = loads(text, path.parent, str(path), warnings=warnings,
                  prepare=lambda data: _read_side_files(data, path.parent))
    try:
        orig = json.loads(text).get(AUTOSAVE_OF)
    except (ValueError, AttributeError):
        orig = None
    return scene, (Path(orig) if isinstance(orig, str) and orig else None)


def _side_limit() -> int:
    """The largest side file read back: the most image bytes a texture can hold."""
    from renderer import imaging
    from renderer.geometry.limits import MAX_MESH_FILE_BYTES

    return max(imaging.MAX_FILE_BYTES, MAX_MESH_FILE_BYTES)


def _read_side_files(data, folder: Path) -> None:
    """Each texture's ``data_file`` (a side file in ``folder``) replaced by ``data``: its bytes."""
    nodes = data.get("nodes") if isinstance(data, dict) else None
    for i, d in enumerate(nodes if isinstance(nodes, list) else ()):
        if not isinstance(d, dict):
            continue
        for t in (d, d.get("texture")):
            if not isinstance(t, dict) or DATA_FILE not in t:
                continue
            name = t.pop(DATA_FILE)
            if not isinstance(name, str) or not _SIDE_NAME.fullmatch(name) or "data" in t:
                raise ValueError(f"nodes[{i}]: texture {DATA_FILE!r} must name an image file of "
                                 f"the autosave's own, got {json.dumps(name)[:80]}")
            t["data"] = read_bytes_bounded(folder / name, _side_limit(), "autosaved image")


def _side_files(autosave: Path) -> list[Path]:
    return list(autosave.parent.glob(f"{autosave.stem}.image-*.img"))


def _clean_orphan_side_files(folder: Path) -> None:
    """Side image files of processes that are gone whose autosave is gone too (killed between
    writing its images and its text, or removed by hand)."""
    for f in folder.glob("autosave-*.image-*.img"):
        stem = f.name.split(".", 1)[0]
        try:
            pid = int(stem.split("-", 1)[1])
        except ValueError:
            continue
        if pid != os.getpid() and not _alive(pid) and not (folder / f"{stem}.json").exists():
            f.unlink(missing_ok=True)


def remove_autosave(path) -> None:
    """Delete the autosave ``path`` and its side image files."""
    path = Path(path)
    for f in _side_files(path):
        f.unlink(missing_ok=True)
    path.unlink(missing_ok=True)


def data_dir() -> Path:
    d = os.environ.get("FRUSTUM_DATA_DIR") or QStandardPaths.writableLocation(QStandardPaths.AppDataLocation)
    p = Path(d or Path.home() / ".frustum")
    p.mkdir(parents=True, exist_ok=True)
    return p


class _Writer(QRunnable):
    """Writes the side files not yet written, then the autosave, then drops unused side files."""

    def __init__(self, path: Path, text: str, side: dict | None = None, written: dict | None = None):
        super().__init__()
        self.path, self.text = path, text
        self.side = side or {}  # side file name -> bytes this autosave refers to
        self.written = written if written is not None else {}  # name -> bytes already on disk

    def run(self):
        try:
            write_autosave(self.path, self.text, self.side, self.written)
        except OSError:
            pass  # best effort: the next tick tries again


def write_autosave(path: Path, text: str, side: dict, written: dict) -> None:
    """Write ``side``'s files that ``written`` does not have (the very same bytes), then the
    autosave ``text`` (so it never names a missing file), then remove the side files of this
    autosave that it does not use."""
    for name, data in side.items():
        if written.get(name) is not data:
            written.pop(name, None)
            atomic_write_bytes(path.parent / name, data)
            written[name] = data
    atomic_write_text(path, text)
    for f in _side_files(path):
        if f.name not in side:
            written.pop(f.name, None)
            f.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class Recovery(QObject):
    def __init__(self, document, interval_s: float = 30.0, parent=None):
        super().__init__(parent)
        self.doc = document
        self.folder = data_dir() / "recovery"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.path = self.folder / f"autosave-{os.getpid()}.json"
        clean_orphan_temps(self.folder)  # temporary files of autosaves cut short by a kill
        _clean_orphan_side_files(self.folder)
        self.timer = QTimer(self)
        self.timer.timeout.connect(self.autosave)
        self.set_interval(interval_s)
        self._saved_index = None
        self._side_names: dict[int, tuple[bytes, str]] = {}  # id(bytes) -> (bytes, side file)
        self._side_count = 0  # side file names are never reused: an old autosave keeps its own
        self._written: dict[str, bytes] = {}  # side files on disk -> their bytes
        self._pool = QThreadPool(self)  # one writer at a time (they share what was written)
        self._pool.setMaxThreadCount(1)
        # a slot of this object, not a lambda: Qt disconnects it when this object is deleted
        # (with its window), so a document that outlives it never calls into a deleted pool
        document.undo_stack.cleanChanged.connect(self._clean_changed)

    def _clean_changed(self, clean: bool) -> None:
        if clean:
            self.discard()

    def title(self) -> str | None:
        """The document's title while it has no file (the window sets this; None: untitled)."""
        return None

    def set_interval(self, seconds: float) -> None:
        if seconds <= 0:
            self.timer.stop()
        else:
            self.timer.start(int(seconds * 1000))

    def autosave(self, wait: bool = False) -> bool:
        """Write the document if it has unsaved changes that were not autosaved yet."""
        stack = self.doc.undo_stack
        if not self.doc.modified or self._saved_index == (id(self.doc.scene), stack.index()):
            return False
        side: dict[str, bytes] = {}
        text = autosave_text(self.doc.scene, self.doc.path, self.title(),
                             side=lambda tex: self._side_name(tex.data, side))
        self._saved_index = (id(self.doc.scene), stack.index())
        self._side_names = {k: v for k, v in self._side_names.items() if v[1] in side}
        if wait:
            self._pool.waitForDone()
            write_autosave(self.path, text, side, self._written)
        else:
            self._pool.start(_Writer(self.path, text, side, self._written))
        return True

    def _side_name(self, data: bytes, side: dict) -> str:
        """The side file for ``data`` (the same name while the very same bytes are autosaved)."""
        known = self._side_names.get(id(data))
        if known is None or known[0] is not data:
            known = self._side_names[id(data)] = (data, f"{self.path.stem}.image-{self._side_count}.img")
            self._side_count += 1
        side[known[1]] = data
        return known[1]

    def discard(self) -> None:
        self._pool.waitForDone(2000)
        self._saved_index = None
        self._side_names.clear()
        self._written.clear()
        remove_autosave(self.path)

    def orphans(self) -> list[Path]:
        """Autosaves left by processes that are gone (crashed or killed), newest first."""
        out = []
        for f in self.folder.glob("autosave-*.json"):
            try:
                pid = int(f.stem.split("-", 1)[1])
            except ValueError:
                continue
            if pid != os.getpid() and not _alive(pid):
                out.append(f)
        return sorted(out, key=lambda f: f.stat().st_mtime, reverse=True)
