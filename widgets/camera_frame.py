"""The calculator's "Camera frame" tab: the UVN frame of the camera the viewport draws with.

The camera is the one ``Viewport.view_projection`` uses: a scene camera looked through (its
``gluLookAt`` arguments carried into the world by its parents' matrices, or, for a pose matrix,
read back from the view), else the free orbit camera (its eye, target and up).  The tab prints
``u``, ``v``, ``n``, ``T``, ``R`` and ``T_view = R T`` (``renderer.math.frames.uvn_frame``),
checked against ``gluLookAt`` and against the view matrix actually drawn.  It refreshes when the
view changes: on ``view_changed``, and after each frame whose view matrix differs from the one
shown (orbiting, panning and flying redraw without a signal of their own).
"""

from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

from renderer import math as fm
from renderer.math.frames import uvn_frame, uvn_of_view

from .result_box import ResultBox

__all__ = ["CameraFrameView", "camera_uvn"]


def camera_uvn(viewport):
    """``(which camera, UVNFrame, view matrix drawn)`` for ``viewport``'s current camera."""
    view, _ = viewport.view_projection()
    cam, scene = viewport.look_through, viewport.scene
    if cam is not None and scene is not None and cam in scene:
        if cam.placement == "look_at":
            parent = scene.world_matrix(cam) @ fm.invert(cam.local_matrix)
            eye = fm.transform_point(parent, cam.eye)
            center = fm.transform_point(parent, cam.center)
            up = fm.transform_vector(parent, cam.up)
            return f"scene camera '{cam.name}' (gluLookAt)", uvn_frame(eye, center, up), view
        return f"scene camera '{cam.name}' (pose matrix)", uvn_of_view(view), view
    c = viewport.camera
    return "the free view camera (orbit)", uvn_frame(c.eye, c.target, c.basis()[1]), view


class CameraFrameView(QWidget):
    """The UVN frame of the viewport's camera, kept up to date while it shows."""

    def __init__(self, viewport, parent=None):
        super().__init__(parent)
        self.vp = viewport
        self.frame = None
        self._shown_view = None
        lay = QVBoxLayout(self)
        self.which = QLabel()
        self.which.setWordWrap(True)
        lay.addWidget(self.which)
        note = QLabel("n points from the centre back to the eye: OpenGL's camera looks down −n "
                      "(the course's figure 1.29 draws n along the view direction).")
        note.setWordWrap(True)
        note.setStyleSheet("color: gray")
        lay.addWidget(note)
        self.out = ResultBox(24)
        lay.addWidget(self.out, 1)
        viewport.view_changed.connect(self.refresh)
        viewport.frame_done.connect(self._frame_done)

    def _frame_done(self, _stats) -> None:
        if not self.isVisible():
            return
        try:
            view, _ = self.vp.view_projection()
        except ValueError:
            return
        if self._shown_view is None or not np.array_equal(view, self._shown_view):
            self.refresh()

    def showEvent(self, e) -> None:
        super().showEvent(e)
        self.refresh()

    def refresh(self) -> None:
        if not self.isVisible() or self.vp.scene is None:
            return
        try:
            which, frame, view = camera_uvn(self.vp)
        except ValueError as exc:
            self._shown_view = None
            self.out.refuse(str(exc))
            return
        self.frame, self._shown_view = frame, np.array(view)
        self.which.setText(f"Looking through {which}.")
        self.out.show_result(frame, view)
