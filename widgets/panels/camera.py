"""The Camera panel: the projection's own parameters only, and "look through this camera"."""

from __future__ import annotations

from PySide6.QtWidgets import QPushButton

from ..inspector import FieldsPanel
from .base import Panel, note_label

__all__ = ["CameraPanel", "PERSPECTIVE", "BOX", "LOOK_AT"]

PERSPECTIVE = ("fovy", "aspect")
BOX = ("left", "right", "bottom", "top")
LOOK_AT = ("eye", "center", "up")


class CameraPanel(Panel):
    def __init__(self, *a):
        super().__init__(*a)
        self.fields = self.add(FieldsPanel(self.node, self.editor, self.report))
        aspect = self.fields.controls.get("aspect")
        if aspect is not None:
            aspect.setToolTip("width / height; at the lowest value (auto) it follows the viewport")
        self.note = note_label()
        self.add(self.note)
        self.look = QPushButton("Look through this camera")
        self.look.setCheckable(True)
        self.look.toggled.connect(self._look)
        self.add(self.look)
        self.finish()

    def _look(self, on):
        cur = self.scene.active_camera
        if on and cur is not self.node:
            self.guard(lambda: self.editor.set_active_camera(self.node))
        elif not on and cur is self.node:
            self.guard(lambda: self.editor.set_active_camera(None))
        if on:
            self.view_state.get("look_through", lambda c: None)(self.node)

    def refresh(self):
        super().refresh()
        cam = self.node
        persp = cam.projection == "perspective"
        self.fields.show_rows(PERSPECTIVE, persp)
        self.fields.show_rows(BOX, not persp)
        self.fields.show_rows(LOOK_AT, cam.placement == "look_at")
        if persp:
            a = "follows the viewport" if cam.aspect is None else f"{cam.aspect:g}"
            self.note.setText(f"gluPerspective(fovy, aspect, near, far); aspect {a}")
        else:
            fn = "glOrtho" if cam.projection == "orthographic" else "glFrustum"
            self.note.setText(f"{fn}(left, right, bottom, top, near, far)")
        self.look.blockSignals(True)
        self.look.setChecked(self.scene.active_camera is self.node)
        self.look.blockSignals(False)
