"""The Camera panel: the projection's own parameters only, and "look through this camera"."""

from __future__ import annotations

from PySide6.QtWidgets import QPushButton

from ..inspector import FieldsPanel
from .base import Panel, note_label

__all__ = ["CameraPanel", "PERSPECTIVE", "BOX", "LOOK_AT"]

PERSPECTIVE = ("fovy", "aspect")
BOX = ("left", "right", "bottom", "top")
LOOK_AT = ("eye", "center", "up")
LOOK, STOP = "Look through this camera", "Stop looking through this camera"


class CameraPanel(Panel):
    def __init__(self, *a):
        super().__init__(*a)
        self.fields = self.add(FieldsPanel(self.node, self.editor, self.report))
        aspect = self.fields.controls.get("aspect")
        if aspect is not None:
            aspect.setToolTip("width / height; at the lowest value (auto) it follows the viewport")
        self.note = note_label()
        self.add(self.note)
        self.look = QPushButton(LOOK)
        self.look.setCheckable(True)
        self.look.clicked.connect(self._look)
        self.add(self.look)
        changed = self.view_state.get("view_changed")  # a Signal: the viewport's view moved
        if changed is not None:
            changed.connect(self.refresh_look)  # a bound method: the connection dies with us
        self.finish()

    def looking_through(self) -> bool:
        """Is the viewport's view through this camera now (not merely: is it active)?"""
        ask = self.view_state.get("is_looking_through")
        return bool(ask(self.node)) if ask is not None else self.scene.active_camera is self.node

    def _look(self, _checked=False):
        """One click: look through this camera (making it active, one undo step, if it is not),
        or, when the view is through it, stop: the free camera takes over from its pose."""
        if self.looking_through():
            stop = self.view_state.get("stop_looking")
            if stop is not None:
                stop()
            else:  # no viewport to ask: the only way to stop is to make no camera active
                self.guard(lambda: self.editor.set_active_camera(None))
        else:
            if self.scene.active_camera is not self.node:
                self.guard(lambda: self.editor.set_active_camera(self.node))
            if self.scene.active_camera is self.node:
                self.view_state.get("look_through", lambda c: None)(self.node)
        self.refresh_look()

    def refresh_look(self) -> None:
        on = self.looking_through()
        self.look.blockSignals(True)
        self.look.setChecked(on)
        self.look.blockSignals(False)
        self.look.setText(STOP if on else LOOK)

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
        self.refresh_look()
