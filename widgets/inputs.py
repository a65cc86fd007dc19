"""Compact input widgets that behave inside a scrolling inspector.

Two things every editor user expects, and Qt's stock inputs get wrong inside a scroll area:

* The application's undo/redo shortcuts win.  ``QLineEdit`` and ``QAbstractSpinBox`` accept the
  ``ShortcutOverride`` event for Ctrl+Z / Ctrl+Shift+Z / Ctrl+Y (to undo their own typing), so
  the document's Undo action never fires while a field has focus.  ``InputGuard`` ignores that
  event for those keys, so the shortcut reaches the window's actions.
* The mouse wheel scrolls the inspector unless the field under it has keyboard focus (it was
  clicked or tabbed into).  ``InputGuard`` ignores wheel events on unfocused inputs, which
  Qt then passes to the parent (the scroll area); inputs use ``Qt.StrongFocus`` so that the
  wheel alone never gives them focus.

``Spin``/``IntSpin`` are spin boxes with a compact size hint (the stock one is as wide as the
longest number in the range), trailing zeros trimmed, and steps proportional to the value
(``QAbstractSpinBox.AdaptiveDecimalStepType``) unless a fixed step is given.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, QSize, Qt
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QAbstractSpinBox, QDoubleSpinBox, QSizePolicy, QSpinBox, QWidget

__all__ = ["InputGuard", "guard", "is_history_key", "Spin", "IntSpin"]

_HISTORY = (QKeySequence.Undo, QKeySequence.Redo)


def is_history_key(ev) -> bool:
    """Whether key event ``ev`` is undo or redo (including Ctrl+Y on every platform)."""
    if any(ev.matches(k) for k in _HISTORY):
        return True
    mods = ev.modifiers() & ~Qt.KeypadModifier
    return ev.key() == Qt.Key_Y and mods == Qt.ControlModifier


class InputGuard(QObject):
    """Event filter: let undo/redo shortcuts through, and the wheel only when focused."""

    def eventFilter(self, obj, ev) -> bool:
        t = ev.type()
        if t == QEvent.ShortcutOverride and is_history_key(ev):
            ev.ignore()  # not ours: the shortcut map then triggers the application's action
            return True
        if t == QEvent.Wheel and isinstance(obj, QWidget) and not _focused(obj):
            ev.ignore()  # unhandled: Qt passes it to the parent, the scroll area scrolls
            return True
        return False


def _focused(w: QWidget) -> bool:
    f = w.focusProxy() or w
    return w.hasFocus() or f.hasFocus()


_GUARD = None


def guard(widget: QWidget) -> QWidget:
    """Install the shared ``InputGuard`` on ``widget`` (and a spin box's line edit)."""
    global _GUARD
    if _GUARD is None:
        _GUARD = InputGuard()
    widget.setFocusPolicy(Qt.StrongFocus)
    widget.installEventFilter(_GUARD)
    if isinstance(widget, QAbstractSpinBox):
        widget.lineEdit().installEventFilter(_GUARD)
    return widget


class _Compact:
    """Mixin: a size hint of ``chars`` digits (``min_chars`` at the least), not the range's width."""

    chars = 7
    min_chars = 4

    def _compact(self) -> None:
        # the stock policy is (Minimum, Fixed): the size hint would be the least width
        self.setSizePolicy(QSizePolicy.Preferred, QSizePolicy.Fixed)

    def _hint(self, chars: int) -> QSize:
        base = QDoubleSpinBox.sizeHint(self) if isinstance(self, QDoubleSpinBox) else QSpinBox.sizeHint(self)
        w = self.fontMetrics().horizontalAdvance("-" + "8" * chars) + 10
        if self.buttonSymbols() != QAbstractSpinBox.NoButtons:
            w += 18
        return QSize(w, base.height())

    def sizeHint(self) -> QSize:
        return self._hint(self.chars)

    def minimumSizeHint(self) -> QSize:
        return self._hint(self.min_chars)


class Spin(_Compact, QDoubleSpinBox):
    """A compact double spin box; ``step=None`` steps by a tenth of the value's magnitude."""

    def __init__(self, lo=-1e6, hi=1e6, decimals=4, step=None, buttons=True, chars=7, parent=None):
        super().__init__(parent)
        self.chars = chars
        self.setDecimals(decimals)
        self.setRange(lo, hi)
        if step is None:
            self.setStepType(QAbstractSpinBox.AdaptiveDecimalStepType)
            self.setSingleStep(10.0 ** -decimals)
        else:
            self.setSingleStep(step)
        self.setKeyboardTracking(False)
        self.setAccelerated(True)
        if not buttons:
            self.setButtonSymbols(QAbstractSpinBox.NoButtons)
        self.setAlignment(Qt.AlignRight | Qt.AlignVCenter)
        self._compact()
        guard(self)

    def textFromValue(self, v: float) -> str:
        text = super().textFromValue(v)
        point = self.locale().decimalPoint()
        if point in text:
            text = text.rstrip("0").rstrip(point)
        return "0" if text in ("-0", "") else text


class IntSpin(_Compact, QSpinBox):
    """A compact integer spin box, stepping by 1 below 100, 10 below 1000, ..."""

    def __init__(self, lo=-(2**31), hi=2**31 - 1, chars=6, parent=None):
        super().__init__(parent)
        self.chars = chars
        self.setRange(max(lo, -(2**31)), min(hi, 2**31 - 1))
        self.setStepType(QAbstractSpinBox.AdaptiveDecimalStepType)
        self.setKeyboardTracking(False)
        self.setAlignment(Qt.AlignRight | Qt.AlignVCenter)
        self._compact()
        guard(self)
