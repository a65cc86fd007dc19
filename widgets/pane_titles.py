"""Titles over the panes of the viewport's side-by-side compare view.

View > Hidden surfaces > "compare side by side" draws the scene three times in equal columns
(``renderer.gl.compare``); a small dark label at the top left of each column names the method
drawn there, so that figure 2.12's wrong crossing can be told from the right ones.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLabel, QWidget

from renderer.gl.compare import COMPARE_MODES, PANE_TITLES, pane_rects

__all__ = ["PaneTitles"]

_STYLE = "QLabel { background: rgba(20, 20, 20, 200); color: #eee; padding: 3px 6px; border-radius: 4px; }"


class PaneTitles:
    """One label per compare pane, children of ``parent`` (the viewport)."""

    def __init__(self, parent: QWidget):
        self.parent = parent
        self.labels: list[QLabel] = []

    def set_visible(self, on: bool) -> None:
        if on and not self.labels:
            for mode in COMPARE_MODES:
                lab = QLabel(PANE_TITLES[mode], self.parent)
                lab.setObjectName(f"pane-title-{mode}")
                lab.setStyleSheet(_STYLE)
                lab.setAttribute(Qt.WA_TransparentForMouseEvents)
                lab.adjustSize()
                self.labels.append(lab)
        for lab in self.labels:
            lab.setVisible(on)
        if on:
            self.place()

    def place(self) -> None:
        w, h = self.parent.width(), self.parent.height()
        for lab, (x, _, pw, _) in zip(self.labels, pane_rects(w, h, len(self.labels)), strict=True):
            lab.setMaximumWidth(max(pw - 16, 40))
            lab.move(x + 8, 8)
