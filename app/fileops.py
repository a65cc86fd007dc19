"""File operations of the main window: new, open, save, recent files, screenshot, drop
(import and export: ``app.import_export``).

Every failure is shown as a one-line message (a dialog plus the status bar) and leaves the open
document as it was.  Warnings about a file that opened all the same (a texture image that is
missing or corrupt, a mesh's texture left out) are shown by ``show_warnings``: one line each, in
the status bar and a window that does not block, and kept in ``last_warnings``.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QSettings, Qt
from PySide6.QtWidgets import QFileDialog, QInputDialog, QMessageBox

from renderer.interchange.importers import IMPORT_SUFFIXES
from widgets.image_drop import accept_copy

from .import_export import ImportExportMixin
from .new_scene import new_scene

__all__ = ["FileOpsMixin", "MAX_RECENT", "example_tip"]

MAX_RECENT = 8
SCENE_FILTER = "Frustum scenes (*.json)"
# File > Open: scenes, and model files opened as a new scene (as `frustum FILE` does)
OPEN_FILTER = ("Scenes and models (*.json " + " ".join(f"*{s}" for s in IMPORT_SUFFIXES) + ");;"
               + SCENE_FILTER + ";;Models (" + " ".join(f"*{s}" for s in IMPORT_SUFFIXES) + ")")


def example_tip(key: str) -> str:
    """Which of the course's examples ``key`` rebuilds and where the course has it: its builder's
    docstring and the course section and figure, on one line ("Example 1j: the three spheres
    lit ... (course section 1.6.5 Lighting, figure 1.37)")."""
    from renderer.examples import EXAMPLES

    ex = EXAMPLES[key]
    what = " ".join((ex.builder.__doc__ or f"Example {key}: {ex.title}").split())
    what = what.replace("``", "")  # (docstrings mark code as ``code``: a tip shows it plain)
    return f"{what} (course section {ex.where})"


class FileOpsMixin(ImportExportMixin):
    _next_title: str | None = None
    last_warnings: tuple[str, ...] = ()
    warning_box = None  # the warnings window (a QMessageBox), once there were warnings

    # warnings ----------------------------------------------------------------------------------
    def show_warnings(self, title: str, what: str, lines) -> None:
        """Warnings about something that worked all the same: the first in the status bar
        (with how many more), every one on its own line in a window that does not block."""
        lines = tuple(" ".join(str(w).split()) for w in lines)
        self.last_warnings = lines
        if not lines:
            return
        more = f" (and {len(lines) - 1} more: see the {title} window)" if len(lines) > 1 else ""
        self.status(lines[0] + more)
        box = self.warning_box
        if box is None:  # one window, kept: each new set of warnings replaces the last
            box = self.warning_box = QMessageBox(QMessageBox.Warning, title, "", QMessageBox.Ok, self)
            box.setTextFormat(Qt.PlainText)  # (a file name may hold "<")
            box.setTextInteractionFlags(Qt.TextSelectableByMouse)
            box.setWindowModality(Qt.NonModal)
        box.setWindowTitle(title)
        box.setText(what + "\n\n" + "\n".join(lines))
        box.show()

    def document_label(self) -> str:
        """The document's name as the window title shows it: the file's name, else the label of
        a scene with no file (an example's name, an imported mesh's), else "Untitled"."""
        if self.doc.path:
            return self.doc.title
        return getattr(self, "_scene_label", None) or self.doc.title

    # questions (tests replace these) -----------------------------------------------------
    def ask_save_changes(self) -> str:
        """'save', 'discard' or 'cancel' for unsaved changes."""
        box = QMessageBox(
            QMessageBox.Warning,
            "Unsaved changes",
            f"{self.document_label()} has unsaved changes. Save them first?",
            QMessageBox.Save | QMessageBox.Discard | QMessageBox.Cancel,
            self,
        )
        r = box.exec()
        return {QMessageBox.Save: "save", QMessageBox.Discard: "discard"}.get(r, "cancel")

    def maybe_save(self) -> bool:
        """True when it is fine to drop the current document."""
        if not self.doc.modified:
            return True
        answer = self.ask_save_changes()
        if answer == "save":
            return self.save()
        return answer == "discard"

    # new / open / save -----------------------------------------------------------------------
    def new_document(self) -> None:
        """A new scene with a default camera and a head-light (``app.new_scene``)."""
        if self.maybe_save():
            self.doc.set_scene(new_scene())

    def open_dialog(self) -> None:
        if not self.maybe_save():
            return
        path, _ = QFileDialog.getOpenFileName(self, "Open scene", self._last_dir(), OPEN_FILTER)
        if path:
            self.open_file(path, ask=False)

    def open_file(self, path, ask: bool = True) -> bool:
        """Open a scene file, or a model file (glTF, OBJ, ...) as a new unsaved document, as
        ``frustum FILE`` does: the import under a new root, through its own camera and lights
        (else a framing camera and a head-light)."""
        if ask and not self.maybe_save():
            return False
        if Path(path).suffix.lower() in IMPORT_SUFFIXES:
            return self._open_model(path)
        try:
            warnings = self.doc.open(path)
        except ValueError as exc:
            self.show_error("Cannot open scene", str(exc))
            return False
        self.add_recent(path)
        self.status(f"Opened {path}")
        self.show_texture_warnings(Path(path).name, warnings)
        return True

    def _open_model(self, path) -> bool:
        from PySide6.QtWidgets import QApplication

        from .model_scene import model_scene

        warnings: list[str] = []
        QApplication.setOverrideCursor(Qt.WaitCursor)
        try:
            scene = model_scene(Path(path), warnings)
        except ValueError as exc:
            self.show_error("Cannot open", " ".join(str(exc).split()))
            return False
        finally:
            QApplication.restoreOverrideCursor()
        self._next_title = Path(path).name  # unsaved: Save asks where (a .json scene)
        self.doc.set_scene(scene)
        self.add_recent(path)
        self.status(f"Opened {path} as a new scene (Save writes a Frustum scene; File > Export "
                    "writes glTF, OBJ ...)")
        self.show_import_warnings(Path(path).name, warnings)
        return True

    def show_texture_warnings(self, name: str, warnings) -> None:
        """The warnings about the texture images of the scene ``name`` that was just opened."""
        n = len(warnings)
        self.show_warnings(
            "Texture images", f"{name} is open, but {n} texture image{'s' if n != 1 else ''} "
            f"cannot be used; {'they show' if n != 1 else 'it shows'} the placeholder:", warnings)

    def open_example(self, key: str) -> None:
        from renderer.examples import build_example

        if self.maybe_save():
            scene = build_example(key)
            self._next_title = f"Example {key}"  # the window's title until it is saved
            self.doc.set_scene(scene)
            self.status(example_tip(key))

    def save(self) -> bool:
        if self.doc.path is None:
            return self.save_as()
        return self._save_to(self.doc.path)

    def save_as(self) -> bool:
        path, _ = QFileDialog.getSaveFileName(self, "Save scene as", self._last_dir(), SCENE_FILTER)
        if not path:
            return False
        if not path.endswith(".json"):
            path += ".json"
        return self._save_to(path)

    def _save_to(self, path) -> bool:
        try:
            warnings = self.doc.save(path)
        except ValueError as exc:
            self.show_error("Cannot save", str(exc))
            return False
        self.recovery.discard()
        self.add_recent(path)
        self.status(f"Saved {path}")
        self.show_save_warnings(Path(path).name, warnings)
        return True

    def show_save_warnings(self, name: str, warnings) -> None:
        """The warnings of a save that worked (``Document.save``), shown as load warnings are."""
        self.show_warnings("Save scene", f"{name} is saved; note:", warnings)

    def _last_dir(self) -> str:
        """Where file dialogs start: the open scene's folder, else the folder last used for a
        file (open, save, import, export), else the newest recent file's, else home."""
        if self.doc.path is not None and Path(self.doc.path).parent.is_dir():
            return str(Path(self.doc.path).parent)
        last = QSettings().value("last_dir", "")
        if last and Path(str(last)).is_dir():
            return str(last)
        recent = self.recent_files()
        return str(Path(recent[0]).parent) if recent else str(Path.home())

    def remember_dir(self, path) -> None:
        """The folder of ``path`` is where the next file dialog starts (``_last_dir``)."""
        QSettings().setValue("last_dir", str(Path(path).resolve().parent))

    # recent files ----------------------------------------------------------------------------
    def recent_files(self) -> list[str]:
        v = QSettings().value("recent", [])
        return [str(p) for p in (v if isinstance(v, list) else [v]) if p]

    def add_recent(self, path) -> None:
        self.remember_dir(path)
        p = str(Path(path).resolve())
        files = [p] + [f for f in self.recent_files() if f != p]
        QSettings().setValue("recent", files[:MAX_RECENT])
        self._rebuild_recent_menu()

    def _rebuild_recent_menu(self) -> None:
        menu = self.recent_menu
        menu.clear()
        files = self.recent_files()
        for f in files:
            menu.addAction(Path(f).name, lambda f=f: self.open_file(f)).setToolTip(f)
        menu.setEnabled(bool(files))

    # screenshot ------------------------------------------------------------------------------
    def screenshot_dialog(self) -> None:
        size, ok = QInputDialog.getText(
            self,
            "Save screenshot",
            "Size (width x height):",
            text=f"{self.viewport.width()}x{self.viewport.height()}",
        )
        if not ok:
            return
        try:
            w, h = (int(v) for v in size.lower().replace(" ", "").split("x"))
        except ValueError:
            self.show_error("Save screenshot", f"size {size!r} must look like 1920x1080")
            return
        path, _ = QFileDialog.getSaveFileName(self, "Save screenshot", self._last_dir(), "PNG images (*.png)")
        if path:
            self.save_screenshot(path, w, h)

    def save_screenshot(self, path, width: int, height: int) -> bool:
        try:
            img = self.viewport.screenshot(width, height)
        except ValueError as exc:
            self.show_error("Save screenshot", str(exc))
            return False
        if not img.save(str(path), "PNG"):
            self.show_error("Save screenshot", f"cannot write {path}")
            return False
        self.status(f"Saved a {width}x{height} screenshot to {path}")
        return True

    # drag and drop of files onto the window ------------------------------------------------
    def dragEnterEvent(self, e) -> None:
        if e.mimeData().hasUrls() and any(self._droppable(u.toLocalFile()) for u in e.mimeData().urls()):
            accept_copy(e)  # a copy, never a move: the file manager must leave the file alone

    def dropEvent(self, e) -> None:
        paths = [u.toLocalFile() for u in e.mimeData().urls() if self._droppable(u.toLocalFile())]
        if not paths:
            e.ignore()
            return
        accept_copy(e)
        for p in paths:
            self.open_dropped(p)

    @staticmethod
    def _droppable(path: str) -> bool:
        return Path(path).suffix.lower() in IMPORT_SUFFIXES + (".json",)

    def open_dropped(self, path: str) -> None:
        if Path(path).suffix.lower() == ".json":
            self.open_file(path)
        elif self._droppable(path):
            self.import_model(path)
