"""Autosave and crash recovery.

While a document has unsaved changes, it is written every ``interval`` seconds (30 by default,
the ``autosave/interval`` setting) to ``<data>/recovery/autosave-<pid>.json``.  The scene is
serialised on the GUI thread (fast, and the scene is not thread-safe) and the file is written
atomically on a worker thread.  A clean exit, or a save, removes the file; a file whose process
is gone means the app crashed or was killed, and the next start offers to restore it.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

from PySide6.QtCore import QObject, QRunnable, QStandardPaths, QThreadPool, QTimer

from renderer.scene import loads
from renderer.scene.fileio import atomic_write_text, clean_orphan_temps, read_bytes_bounded
from renderer.scene.limits import MAX_SCENE_FILE_BYTES
from renderer.scene.serialize import dict_to_text, scene_to_dict

__all__ = ["Recovery", "data_dir", "autosave_text", "read_autosave", "autosave_origin", "autosave_title"]

AUTOSAVE_OF = "autosave_of"  # top-level key of an autosave: the document's own file, if any


AUTOSAVE_TITLE = "autosave_title"  # ... and the name an unsaved document had ("Example 6")


def autosave_text(scene, document_path, title: str | None = None) -> str:
    """The autosave of ``scene``: a scene file whose mesh references are absolute (so it reopens
    from the recovery folder) and that remembers the document's own file and title."""
    d = scene_to_dict(scene, None)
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
    scene = loads(text, path.parent, str(path), warnings=warnings)
    try:
        orig = json.loads(text).get(AUTOSAVE_OF)
    except (ValueError, AttributeError):
        orig = None
    return scene, (Path(orig) if isinstance(orig, str) and orig else None)


def data_dir() -> Path:
    d = os.environ.get("FRUSTUM_DATA_DIR") or QStandardPaths.writableLocation(QStandardPaths.AppDataLocation)
    p = Path(d or Path.home() / ".frustum")
    p.mkdir(parents=True, exist_ok=True)
    return p


class _Writer(QRunnable):
    def __init__(self, path: Path, text: str):
        super().__init__()
        self.path, self.text = path, text

    def run(self):
        try:
            atomic_write_text(self.path, self.text)
        except OSError:
            pass  # best effort: the next tick tries again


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
        self.timer = QTimer(self)
        self.timer.timeout.connect(self.autosave)
        self.set_interval(interval_s)
        self._saved_index = None
        document.undo_stack.cleanChanged.connect(lambda clean: self.discard() if clean else None)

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
        text = autosave_text(self.doc.scene, self.doc.path, self.title())
        self._saved_index = (id(self.doc.scene), stack.index())
        if wait:
            atomic_write_text(self.path, text)
        else:
            QThreadPool.globalInstance().start(_Writer(self.path, text))
        return True

    def discard(self) -> None:
        QThreadPool.globalInstance().waitForDone(2000)
        self._saved_index = None
        self.path.unlink(missing_ok=True)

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
