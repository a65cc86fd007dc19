"""The Camera panel: the projection's own parameters, the extra projection calls, and "look
through this camera".

``extra projection`` is a line of GL calls made on the projection stack after the camera's own
(``glTranslatef(0.5, 0.5, 0)``, as the course's Example 1d does: P = Ortho T); like every field
it is edited as one undo step, and text that does not parse (or makes the projection singular)
is refused in one line with the camera unchanged.  The note under the fields spells out the whole
call sequence that builds GL_PROJECTION_MATRIX, so the effect of moving a call between the
projection and the modelview can be tried live (F1 shows the matrices).
"""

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
        extra = self.fields.controls.get("extra_projection")
        if extra is not None:
            extra.line.setPlaceholderText("e.g. glTranslatef(0.5, 0.5, 0)")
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
        self.note.setText(projection_note(cam))
        self.refresh_look()


def projection_note(cam) -> str:
    """The GL calls that build ``cam``'s projection, one a line (the aspect named when it
    follows the viewport)."""
    calls = [c.text for c in cam.projection_calls(cam.aspect or 1.0)]
    follows = cam.projection == "perspective" and cam.aspect is None
    if follows:
        calls[2] = calls[2].replace(", 1, ", ", w/h, ", 1)
    text = "GL_PROJECTION_MATRIX is built by:\n" + ";\n".join(calls) + ";"
    return text + ("\n(w/h: the aspect follows the viewport)" if follows else "")
