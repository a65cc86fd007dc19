"""A calculator result box: selectable monospace text that never scrolls sideways, a red line
for a refusal, and a Copy button; and the vertical-only scroll area the calculator's tabs use.

The box shows as many significant digits (6 down to 3) as let the matrix and vector rows of a
result fit one line at the box's width, and shows them again when the width changes; Copy
always takes ``COPIED`` digits.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, Qt
from PySide6.QtGui import QFont, QFontMetricsF, QGuiApplication
from PySide6.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QPlainTextEdit,
    QPushButton,
    QScrollArea,
    QVBoxLayout,
    QWidget,
)

__all__ = ["ResultBox", "monospace", "scrolling", "COPIED"]

#: significant digits a copied result has
COPIED = 10
#: the least line length, in characters, the box is given
MIN_COLUMNS = 37


def monospace() -> QFont:
    f = QFont("monospace")
    f.setStyleHint(QFont.TypeWriter)
    return f


def scrolling(widget: QWidget) -> QScrollArea:
    """``widget`` in a scroll area that scrolls up and down only: its width follows the dock,
    which cannot be made narrower than the widget's least width (nothing is ever cut off)."""
    sa = QScrollArea()
    sa.setWidgetResizable(True)
    sa.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
    sa.setFrameShape(QScrollArea.NoFrame)
    sa.setWidget(widget)
    sa.setMinimumWidth(widget.minimumSizeHint().width() + sa.verticalScrollBar().sizeHint().width())
    return sa


class ResultBox(QWidget):
    """A result shown as selectable monospace text (wrapped, never scrolled sideways), a red
    line for a refusal, and a Copy button.  ``show_result`` takes anything with ``text(digits=)``:
    a ``calc.Result``, a ``FrameChange``, a ``UVNFrame``."""

    def __init__(self, lines: int = 10, parent=None):
        super().__init__(parent)
        lay = QVBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        self.error = QLabel()
        self.error.setStyleSheet("color: #b00")
        self.error.setWordWrap(True)
        self.error.hide()
        lay.addWidget(self.error)
        self.view = QPlainTextEdit()
        self.view.setReadOnly(True)
        self.view.setFont(monospace())
        self.view.setLineWrapMode(QPlainTextEdit.WidgetWidth)
        self.view.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.view.setMinimumHeight(self.view.fontMetrics().lineSpacing() * lines + 12)
        # room for a 4x4 matrix of 3-digit numbers ("[ -0.0479 ... ]", 37 characters) on a line
        char = QFontMetricsF(self.view.font()).horizontalAdvance("0" * 20) / 20
        self.view.setMinimumWidth(int(char * (MIN_COLUMNS + 1) + 2 * self.view.document().documentMargin()
                                      + self.view.verticalScrollBar().sizeHint().width() + 4))
        lay.addWidget(self.view)
        self.full = ""
        self._shown, self._fits, self.digits = None, 0, 6
        self.view.installEventFilter(self)  # narrower or wider: as many digits as fit
        self.copy = QPushButton("Copy")
        self.copy.setToolTip(f"copy the result as text (to {COPIED} significant digits)")
        self.copy.clicked.connect(self.copy_text)
        row = QHBoxLayout()
        row.addStretch(1)
        row.addWidget(self.copy)
        lay.addLayout(row)

    @property
    def text(self) -> str:
        return self.view.toPlainText()

    def show_result(self, result, *args) -> None:
        """Show ``result.text(*args, digits=...)`` with as many significant digits (6 at most,
        3 at least) as let its matrix and vector rows fit the box unwrapped; Copy takes it
        with ``COPIED`` digits."""
        self.clear_refusal()
        self._shown = (result, args)
        self.full = result.text(*args, digits=COPIED)
        self._render()

    def columns(self) -> int:
        """How many characters a line of the box holds (room left for a vertical scroll bar)."""
        v = self.view
        room = (v.width() - 2 * v.frameWidth() - v.verticalScrollBar().sizeHint().width()
                - 2 * v.document().documentMargin())
        char = QFontMetricsF(v.font()).horizontalAdvance("0" * 20) / 20  # (fractional widths)
        return max(int(room / max(char, 1.0)) - 1, 1)

    def _render(self) -> None:
        if self._shown is None:
            return
        result, args = self._shown
        fits = self.columns()
        for digits in range(6, 2, -1):
            text = result.text(*args, digits=digits)
            if all(len(line) <= fits for line in text.splitlines() if line.lstrip().startswith("[")):
                break
        self.digits = digits
        if text != self.view.toPlainText():  # (kept where it was scrolled to: the camera's
            bar = self.view.verticalScrollBar()  # frame is shown again as the camera moves)
            at = bar.value()
            self.view.setPlainText(text)
            bar.setValue(at)

    def eventFilter(self, obj, ev) -> bool:
        if obj is self.view and ev.type() == QEvent.Resize and self.columns() != self._fits:
            self._fits = self.columns()
            self._render()
        return False

    def refuse(self, message: str) -> None:
        """Say in one line why nothing was computed (the last result stays)."""
        self.error.setText(message.splitlines()[0] if message else "refused")
        self.error.show()

    def clear_refusal(self) -> None:
        self.error.hide()
        self.error.setText("")

    def copy_text(self) -> None:
        """The last result on the clipboard, to ``COPIED`` significant digits."""
        QGuiApplication.clipboard().setText(self.full)
