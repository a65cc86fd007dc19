"""Starting the GUI: platform set-up, the main window, an optional file, crash recovery."""

from __future__ import annotations

import os
import sys


def _platform_env() -> None:
    """Make Qt and PyOpenGL agree on the GL platform before either loads (Linux: EGL)."""
    if sys.platform.startswith("linux"):
        os.environ.setdefault("QT_XCB_GL_INTEGRATION", "xcb_egl")
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")


def make_app(argv=None):
    _platform_env()
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from widgets.viewport import surface_format

    QSurfaceFormat.setDefaultFormat(surface_format())
    app = QApplication.instance() or QApplication(argv or [sys.argv[0]])
    app.setApplicationName("Frustum")
    app.setOrganizationName("Frustum")
    return app


def open_window(scene_arg=None):
    from .cli import load_any
    from .mainwindow import MainWindow

    win = MainWindow()
    if scene_arg:
        from pathlib import Path

        if Path(scene_arg).suffix.lower() == ".json" and Path(scene_arg).exists():
            win.open_file(scene_arg, ask=False)
        else:
            try:
                win.doc.set_scene(load_any(scene_arg))
            except ValueError as exc:
                win.show_error("Cannot open", str(exc))
    win.show()
    offer_recovery(win)
    return win


def offer_recovery(win) -> None:
    from PySide6.QtWidgets import QMessageBox

    from renderer.scene import load_scene

    for f in win.recovery.orphans():
        ask = getattr(win, "ask_restore", None)
        yes = (
            ask(f)
            if ask
            else QMessageBox.question(
                win,
                "Recover unsaved work",
                f"Frustum was closed without saving changes (autosaved {f.name}). Restore them?",
            )
            == QMessageBox.Yes
        )
        if yes:
            try:
                scene = load_scene(f)
            except ValueError as exc:
                win.show_error("Cannot recover", str(exc))
            else:
                win.doc.set_scene(scene)
                win.doc.undo_stack.resetClean()  # recovered work is unsaved
                win.status(f"Recovered unsaved work from {f.name}")
                f.unlink(missing_ok=True)
                break
        f.unlink(missing_ok=True)


def run_gui(scene_arg=None) -> int:
    app = make_app()
    win = open_window(scene_arg)  # noqa: F841 (kept alive while the app runs)
    return app.exec()
