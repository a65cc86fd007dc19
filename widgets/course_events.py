"""Example 1g's input events, over the viewport's top-right corner while the example is open.

A scene that carries ``course_events`` (``renderer.examples_course.EVENTS_1G``: pairs of the
event the listing's ``WndProc`` handles and what it does) shows them in a small translucent
box, and while it is shown the viewport's keys and mouse do what the listing's do:

* ``a`` / Left arrow: ``decreaseFOV()``; ``s`` / Right arrow: ``increaseFOV()`` (the viewport's
  a / s already narrow and widen the field of view; the arrows, which nudge the view elsewhere,
  are mapped onto them: ``key_for``);
* the right button: ``setFOV(60)`` and the offsets back to 0 (the viewport's right click resets
  the view to the scene's camera);
* a left drag: moves the view (``xOffset, yOffset``), so it pans instead of orbiting
  (``pan_on_left``).

Esc (``PostQuitMessage``) is listed but not bound: Frustum does not quit on a key.  The box is
transparent for the mouse and hidden for every other scene.
"""

from __future__ import annotations

from html import escape

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLabel

__all__ = ["CourseEventsOverlay"]

_HERE = ("Here: a or Left narrows the field of view, s or Right widens it, a right click resets "
         "the view, a left drag moves it.")


class CourseEventsOverlay(QLabel):
    """The listing's event table; ``set_events(None)`` hides it."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setObjectName("course-events")
        self.setWordWrap(True)
        self.setTextFormat(Qt.RichText)
        self.setAttribute(Qt.WA_TransparentForMouseEvents)
        self.setStyleSheet("QLabel { background: rgba(20, 20, 20, 190); color: #eee; padding: 5px;"
                           " border-radius: 6px; font-size: 11px; }")
        self.events: tuple = ()
        self.hide()

    @property
    def active(self) -> bool:
        return bool(self.events)

    @property
    def pan_on_left(self) -> bool:
        """A left drag moves the view (the listing's xOffset, yOffset) instead of orbiting."""
        return self.active

    def set_events(self, events) -> None:
        self.events = tuple(events or ())
        if not self.events:
            self.hide()
            return
        rows = "".join(f"<tr><td><b>{escape(k)}</b></td><td>{escape(v)}</td></tr>" for k, v in self.events)
        self.setText(f"<b>Example 1g's WndProc (course 1.3.8)</b><table cellspacing='3'>{rows}</table>"
                     f"<i>{escape(_HERE)}</i>")
        self.place()
        self.show()
        self.raise_()

    def key_for(self, key: int) -> int:
        """The key the viewport should act on: Left is the listing's decreaseFOV (a), Right its
        increaseFOV (s) while the events are shown; any other key is itself."""
        if self.active:
            return {Qt.Key_Left: Qt.Key_A, Qt.Key_Right: Qt.Key_S}.get(key, key)
        return key

    def place(self) -> None:
        """Top-right of the viewport, at most 380 px wide (narrower viewports wrap it)."""
        p = self.parentWidget()
        if p is None or not self.events:
            return
        w = max(160, min(380, p.width() - 24))
        self.setFixedWidth(w)
        h = min(self.heightForWidth(w), max(p.height() - 24, 60))
        self.setFixedHeight(max(h, 40))
        self.move(max(p.width() - w - 12, 0), 12)
