"""Starting the GUI: platform set-up, the main window, an optional file, crash recovery."""

from __future__ import annotations

import os
import sys
import time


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
    app.setDesktopFileName("frustum")
    from PySide6.QtGui import QIcon

    import resources

    app.setWindowIcon(QIcon(str(resources.path("icons", "frustum.png"))))
    return app


def open_window(scene_arg=None):
    from .cli import load_any
    from .mainwindow import MainWindow

    win = MainWindow()
    if scene_arg:
        from pathlib import Path

        from renderer.examples import EXAMPLES
        from renderer.geometry.load import MESH_SUFFIXES

        key = scene_arg[len("example:"):] if scene_arg.startswith("example:") else scene_arg
        if Path(scene_arg).suffix.lower() == ".json" and Path(scene_arg).exists():
            win.open_file(scene_arg, ask=False)
        elif key in EXAMPLES and not Path(scene_arg).exists():
            win.open_example(key)
        else:
            warnings: list[str] = []
            try:
                scene = load_any(scene_arg, warnings)
            except ValueError as exc:
                win.show_error("Cannot open", str(exc))
            else:
                win._next_title = Path(scene_arg).name  # an imported mesh: its file's name
                win.doc.set_scene(scene)
                if Path(scene_arg).suffix.lower() in MESH_SUFFIXES:
                    win.show_import_warnings(Path(scene_arg).name, warnings)
                else:
                    win.show_texture_warnings(Path(scene_arg).name, warnings)
    win.show()
    win.requested_scene = scene_arg  # (the recovery prompt says a restore replaces it)
    offer_recovery(win)
    return win


def offer_recovery(win) -> None:
    """Offer the newest autosave left by a process that is gone.  A restored document keeps its
    own file name (and stays modified); an autosave that cannot be restored is kept where it is,
    and the message says where."""
    from PySide6.QtWidgets import QMessageBox

    from .recovery import autosave_origin, autosave_title, read_autosave, remove_autosave

    for f in win.recovery.orphans():
        ask = getattr(win, "ask_restore", None)
        title = autosave_title(f)
        yes = ask(f) if ask else QMessageBox.question(
            win, "Recover unsaved work", recovery_question(f, autosave_origin(f), title,
                                                           getattr(win, "requested_scene", None))
        ) == QMessageBox.Yes
        if not yes:
            remove_autosave(f)  # (and its side image files)
            continue
        warnings: list[str] = []
        try:
            scene, original = read_autosave(f, warnings=warnings)
        except ValueError as exc:
            win.show_error("Cannot recover", f"{exc} (the autosave is kept at {f})")
            continue
        if original is None and title:
            win._next_title = title  # an unsaved example comes back under its name
        win.doc.set_scene(scene, original)
        win.doc.undo_stack.resetClean()  # recovered work is unsaved
        name = original.name if original else title
        win.status(f"Recovered unsaved work{f' of {name}' if name else ''} from {f.name}")
        win.show_texture_warnings(f"The recovered work{f' of {name}' if name else ''}", warnings)
        remove_autosave(f)  # (and its side image files)
        break


def recovery_question(autosave, original, title: str | None = None, requested=None) -> str:
    """What the recovery prompt asks: it names the document and the autosave's time, and what
    a restore replaces when the window was opened on ``requested`` (a file or example)."""
    import datetime

    when = datetime.datetime.fromtimestamp(autosave.stat().st_mtime).strftime("%Y-%m-%d %H:%M")
    what = (f"unsaved changes to {original.name} ({original.parent})" if original else
            f"unsaved changes to {title}" if title else "an untitled scene with unsaved changes")
    from pathlib import Path

    instead = f" (in place of {Path(str(requested)).name}, which you asked to open)" if requested else ""
    return f"Frustum was closed with {what}, autosaved at {when}. Restore them{instead}?"


def run_gui(scene_arg=None, quit_after: float | None = None) -> int:
    t0 = time.time()
    app = make_app()
    win = open_window(scene_arg)
    if quit_after is not None:
        _close_after_first_frame(app, win, t0, quit_after)
    return app.exec()


def _close_after_first_frame(app, win, t0: float, seconds: float) -> None:
    """For smoke tests: report when the first frame is drawn, then close the window normally."""
    from PySide6.QtCore import QTimer

    def first(stats):
        win.viewport.frame_done.disconnect(first)
        print(
            f"frustum: first frame at {time.time():.3f} ({time.time() - t0:.2f} s after main), "
            f"{stats.draw_calls} draw calls, {stats.triangles} triangles, "
            f"GL {win.viewport.renderer.gl_version}",
            flush=True,
        )
        QTimer.singleShot(
            int(seconds * 1000), lambda: (win.doc.undo_stack.setClean(), win.close(), app.quit())
        )

    win.viewport.frame_done.connect(first)
