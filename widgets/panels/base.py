"""The frame every inspector panel shares: a title, group boxes, refresh and error reporting."""

from __future__ import annotations

from PySide6.QtWidgets import QGroupBox, QLabel, QVBoxLayout, QWidget

__all__ = ["Panel", "note_label"]


def note_label(text: str = "") -> QLabel:
    """A small grey wrapped note (explains what a field does or why it has no effect)."""
    lab = QLabel(text)
    lab.setWordWrap(True)
    lab.setStyleSheet("color: #666; font-size: 90%;")
    return lab


class Panel(QWidget):
    def __init__(self, node, editor, report, scene, view_state=None):
        super().__init__()
        self.node, self.editor, self.report, self.scene = node, editor, report, scene
        self.view_state = view_state or {}
        self.lay = QVBoxLayout(self)
        self.lay.setContentsMargins(2, 2, 2, 2)
        self.lay.setSpacing(4)
        title = QLabel(
            f"<b>{type(node).__name__ if node is not None else 'Scene'}</b>"
            + (f" &nbsp; <span style='color:gray'>{node.id}</span>" if node is not None else "")
        )
        self.lay.addWidget(title)
        self.parts: list = []

    def add(self, widget, title=None, note=None):
        """Add ``widget`` (in a group box titled ``title``, with a wrapped ``note`` above it:
        titles stay short, since a group box is never narrower than its title); return it."""
        if title:
            box = QGroupBox(title)
            v = QVBoxLayout(box)
            v.setContentsMargins(4, 8, 4, 4)
            v.setSpacing(2)
            if note:
                v.addWidget(note_label(note))
            v.addWidget(widget)
            self.lay.addWidget(box)
            widget.box = box
        else:
            self.lay.addWidget(widget)
        if hasattr(widget, "refresh"):
            self.parts.append(widget)
        return widget

    def finish(self):
        self.lay.addStretch(1)
        self.refresh()

    def refresh(self):
        for p in self.parts:
            p.refresh()

    def overrides(self) -> dict:
        """The viewport's View-menu overrides (shading, polygon mode, ...), if the app says."""
        get = self.view_state.get("overrides")
        return dict(get() if callable(get) else (get or {}))

    def guard(self, fn):
        try:
            fn()
        except ValueError as exc:
            self.report(str(exc))
            self.refresh()
