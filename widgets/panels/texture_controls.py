"""Two small one-property controls the texture panel needs and ``widgets.controls`` lacks.

* ``TripleChoice``: three choices edited as one value, such as ``GL_SRC0_RGB .. GL_SRC2_RGB``
  (a tuple of three option names); one combo per argument, stacked, so that two of them side by
  side (sources, operands) line up row by row.
* ``PlaneEdit``: a texgen plane (p1, p2, p3, p4), four fields wide enough for the course's
  0.125 and -0.0625; in one row when the dock is wide enough, else in two (x y / z w), so the
  panel never scrolls sideways.
* ``LabelledChoice``: a ``ChoiceEdit`` whose options are shown with labels of their own (the
  combine scales 1.0, 2.0, 4.0 read "1x", "2x", "4x").

Like every control they block their own signals while they refresh (``set_value``) and emit
``edited(value, merge_key)`` only for a change the user made.
"""

from __future__ import annotations

from PySide6.QtCore import QSignalBlocker, QSize
from PySide6.QtWidgets import QGridLayout, QLabel, QWidget

from ..controls import ChoiceEdit, ValueControl, VecEdit
from ..inputs import Combo

__all__ = ["TripleChoice", "LabelledChoice", "PlaneEdit"]


class PlaneEdit(VecEdit):
    """Four plane coefficients, each field room for ``-0.0625``; 4 columns or 2 by width."""

    CHARS = 6

    def __init__(self, rng=None, parent=None):
        super().__init__(4, rng=rng, parent=parent)
        old = self.layout()
        while old.count():
            old.takeAt(0)
        QWidget().setLayout(old)  # (a widget has one layout: hand the row's to a throwaway)
        self.grid = QGridLayout(self)
        self.grid.setContentsMargins(0, 0, 0, 0)
        self.grid.setHorizontalSpacing(3)
        self.grid.setVerticalSpacing(2)
        for sp in self.spins:
            sp.min_chars = self.CHARS
            sp.updateGeometry()
        self.columns = 0
        self._place(4)

    def _place(self, cols: int) -> None:
        if cols == self.columns:
            return
        self.columns = cols
        while self.grid.count():
            self.grid.takeAt(0)
        for i, (lab, sp) in enumerate(zip(self.labels, self.spins, strict=True)):
            self.grid.addWidget(lab, i // cols, 2 * (i % cols))
            self.grid.addWidget(sp, i // cols, 2 * (i % cols) + 1)
        for c in range(8):
            self.grid.setColumnStretch(c, 1 if c % 2 and c < 2 * cols else 0)
        self.grid.invalidate()
        self.updateGeometry()

    def _width(self, cols: int) -> int:
        pair = max(lab.sizeHint().width() for lab in self.labels) + 3 + max(
            sp.minimumSizeHint().width() for sp in self.spins)
        return cols * pair + (cols - 1) * 3

    def minimumSizeHint(self) -> QSize:
        rows = 4 // self.columns
        h = max(sp.minimumSizeHint().height() for sp in self.spins)
        return QSize(self._width(2), rows * h + (rows - 1) * 2)

    def resizeEvent(self, e) -> None:
        self._place(4 if e.size().width() >= self._width(4) else 2)
        super().resizeEvent(e)


def _shown(option) -> str:
    return str(option).replace("_", " ")


class TripleChoice(ValueControl):
    """Three combos of ``options``; the value is a tuple of three options.  ``row_labels``
    (say "0", "1", "2") go to the left of the combos, ``title`` above them."""

    def __init__(self, options, row_labels=None, title: str | None = None, parent=None):
        super().__init__(parent)
        self.options = tuple(options)
        grid = QGridLayout(self)
        grid.setContentsMargins(0, 0, 0, 0)
        grid.setHorizontalSpacing(3)
        grid.setVerticalSpacing(2)
        top = 0
        if title:
            head = QLabel(title)
            head.setStyleSheet("color: gray")
            grid.addWidget(head, 0, 1 if row_labels else 0)
            top = 1
        self.combos = []
        for i in range(3):
            if row_labels:
                lab = QLabel(row_labels[i])
                lab.setStyleSheet("color: gray")
                grid.addWidget(lab, top + i, 0)
            c = Combo(5)
            for o in self.options:
                c.addItem(_shown(o))
            c.currentIndexChanged.connect(lambda _i, i=i: self._picked(i))
            grid.addWidget(c, top + i, 1 if row_labels else 0)
            self.combos.append(c)
        grid.setColumnStretch(1 if row_labels else 0, 1)
        self._value = tuple(self.options[0] for _ in range(3))

    def _picked(self, i: int) -> None:
        value = list(self._value)
        value[i] = self.options[self.combos[i].currentIndex()]
        self._value = tuple(value)
        self._emit(self._value, new_gesture=True)

    def value(self):
        return self._value

    def _show(self, value) -> None:
        self._value = tuple(value)
        for c, v in zip(self.combos, self._value, strict=True):
            with QSignalBlocker(c):
                c.setCurrentIndex(self.options.index(v) if v in self.options else 0)


class LabelledChoice(ChoiceEdit):
    """A ``ChoiceEdit`` of ``options`` shown as ``labels``."""

    def __init__(self, options, labels, parent=None):
        super().__init__(options, parent=parent)
        for i, text in enumerate(labels):
            self.combo.setItemText(i, text)
