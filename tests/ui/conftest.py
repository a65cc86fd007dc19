"""UI tests run under Xvfb (``make test`` wraps pytest in xvfb-run) with Qt's xcb platform using
EGL, so that Qt's GL context and PyOpenGL (EGL platform) agree."""

import os

os.environ.setdefault("QT_XCB_GL_INTEGRATION", "xcb_egl")
os.environ.setdefault("QT_QPA_PLATFORM", "xcb" if os.environ.get("DISPLAY") else "offscreen")

import numpy as np  # noqa: E402
import pytest  # noqa: E402


@pytest.fixture(scope="session")
def qapp_args():
    return ["frustum-tests"]


@pytest.fixture(scope="session")
def qapp_cls():
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from widgets.viewport import surface_format

    QSurfaceFormat.setDefaultFormat(surface_format())
    return QApplication


@pytest.fixture(autouse=True)
def _isolated_settings(tmp_path, monkeypatch, qapp):
    """Each test gets its own QSettings and recovery folder, so runs never see each other."""
    from PySide6.QtCore import QSettings

    qapp.setOrganizationName("FrustumTests")
    qapp.setApplicationName("Frustum")
    QSettings.setDefaultFormat(QSettings.IniFormat)
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, str(tmp_path / "settings"))
    monkeypatch.setenv("FRUSTUM_DATA_DIR", str(tmp_path / "data"))
    yield


@pytest.fixture()
def win(qtbot, monkeypatch):
    """The main window on the default scene (the course's Example 6), shown and painted."""
    if not os.environ.get("DISPLAY"):
        pytest.skip("the viewport needs an X display (run under xvfb-run, as make test does)")
    from app.mainwindow import MainWindow

    w = MainWindow()
    w.ask_save_changes = lambda: "discard"
    qtbot.addWidget(w)
    w.resize(1100, 760)
    w.show()
    qtbot.waitExposed(w)
    qtbot.waitUntil(lambda: w.viewport.last_stats is not None, timeout=10000)
    yield w
    w.doc.undo_stack.setClean()
    w.close()


def frame(win):
    """The viewport's current image as an (h, w, 3) uint8 array."""
    from widgets.capture import opaque_image

    win.viewport.repaint()
    img = opaque_image(win.viewport.grabFramebuffer())  # (alpha ignored, as on screen)
    w, h = img.width(), img.height()
    raw = np.frombuffer(img.constBits(), np.uint8).reshape(h, img.bytesPerLine())
    return raw[:, : w * 3].reshape(h, w, 3).copy()  # copy: the QImage's memory goes with it


@pytest.fixture()
def grab():
    return frame
