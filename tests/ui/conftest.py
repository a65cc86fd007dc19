"""UI tests run under Xvfb (``make test`` wraps pytest in xvfb-run) with Qt's xcb platform using
EGL, so that Qt's GL context and PyOpenGL (EGL platform) agree."""

import os

os.environ.setdefault("QT_XCB_GL_INTEGRATION", "xcb_egl")
os.environ.setdefault("QT_QPA_PLATFORM", "xcb" if os.environ.get("DISPLAY") else "offscreen")

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def qapp_args():
    return ["frustum-tests"]


@pytest.fixture(autouse=True)
def _isolated_settings(tmp_path, monkeypatch):
    """Each test gets its own QSettings and recovery folder, so runs never see each other."""
    from PySide6.QtCore import QSettings

    QSettings.setDefaultFormat(QSettings.IniFormat)
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, str(tmp_path / "settings"))
    monkeypatch.setenv("FRUSTUM_DATA_DIR", str(tmp_path / "data"))
    yield
