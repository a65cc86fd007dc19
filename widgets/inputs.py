"""Compact input widgets that behave inside a scrolling inspector.

Two things every editor user expects, and Qt's stock inputs get wrong inside a scroll area:

* Undo/redo keys act on the typing first, then on the document (as in Blender and browsers).
  ``QLineEdit`` and ``QAbstractSpinBox`` accept the ``ShortcutOverride`` event for Ctrl+Z /
  Ctrl+Shift+Z / Ctrl+Y (to undo their own typing), so the document's Undo action would never
  fire while a field has focus.  ``InputGuard`` decides instead: while the focused field holds
  uncommitted text (its text differs from the value it shows), Ctrl+Z puts the committed text
  back and redo does nothing; either way the key is swallowed and the document is untouched.
  With no uncommitted text it ignores the override, so the shortcut reaches the window's
  actions and the document undoes or redoes.
* The mouse wheel scrolls the inspector unless the field under it has keyboard focus (it was
  clicked or tabbed into).  ``InputGuard`` ignores wheel events on unfocused inputs, which
  Qt then passes to the parent (the scroll area); inputs use ``Qt.StrongFocus`` so that the
  wheel alone never gives them focus.  A combo box (``Combo``) never takes the wheel, focused
  or not: the click that opens its popup also focuses it, so after picking an item the next
  scroll of the inspector would step through its items (the trial's texgen presets).  Its
  open popup is a window of its own and scrolls its list as usual; a focused combo still
  steps with the arrow keys.

``Spin``/``IntSpin`` are spin boxes with a compact size hint (the stock one is as wide as the
longest number in the range), trailing zeros trimmed, and steps proportional to the value
(``QAbstractSpinBox.AdaptiveDecimalStepType``) unless a fixed step is given.  An adaptive spin
box never steps by less than its ``base`` step, so from 0 one Up gives ``base`` (0.1 for a
coordinate) rather than the last decimal, and the step grows with the value above ``10 * base``.
``Spin.stepping`` is true while a step (arrow key, arrow button, auto-repeat, wheel) changes
the value, so a control can tell a step from a typed commit (Return or focus out).  Typing is
never eaten: a number outside the range is accepted as typed and clamped to the range when it is
committed (``_Clamping``), as in Blender.  Scientific notation is a number like any other
(``2.5e-1`` is 0.25); a text that is no finite number (``1e400``, an unfinished ``2.5e``) is
refused on commit: the value stays and one line (the panel's ``report``) says why.
"""

from __future__ import annotations

import math
import re

from PySide6.QtCore import QEvent, QObject, QSignalBlocker, QSize, Qt, QTimer
from PySide6.QtGui import QKeySequence, QValidator
from PySide6.QtWidgets import (
    QAbstractSpinBox,
    QComboBox,
    QDoubleSpinBox,
    QLineEdit,
    QSizePolicy,
    QSpinBox,
    QToolTip,
    QWidget,
)

__all__ = ["InputGuard", "guard", "is_history_key", "is_redo_key", "uncommitted", "revert", "Spin",
           "IntSpin", "Combo"]

_HISTORY = (QKeySequence.Undo, QKeySequence.Redo)

#: a number in scientific notation, complete or still being typed ("2.5e", "2.5e-", "2.5e-1")
_SCI_PARTIAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d*)?")


def is_history_key(ev) -> bool:
    """Whether key event ``ev`` is undo or redo (including Ctrl+Y on every platform)."""
    if any(ev.matches(k) for k in _HISTORY):
        return True
    mods = ev.modifiers() & ~Qt.KeypadModifier
    return ev.key() == Qt.Key_Y and mods == Qt.ControlModifier


def is_redo_key(ev) -> bool:
    """Whether key event ``ev`` is redo (Ctrl+Shift+Z, Ctrl+Y, the platform's binding)."""
    if ev.matches(QKeySequence.Redo):
        return True
    mods = ev.modifiers() & ~Qt.KeypadModifier
    return ev.key() == Qt.Key_Y and mods == Qt.ControlModifier


def _editor(obj):
    """The spin box or line edit that ``obj`` (a guarded widget or a spin box's line edit) is."""
    if isinstance(obj, QLineEdit) and isinstance(obj.parent(), QAbstractSpinBox):
        return obj.parent()
    if isinstance(obj, QAbstractSpinBox | QLineEdit):
        return obj
    return None


def _committed_text(w) -> str | None:
    """The text ``w`` shows for its committed value (``None`` if it has no such notion)."""
    if isinstance(w, QSpinBox | QDoubleSpinBox):
        if w.specialValueText() and w.value() == w.minimum():
            return w.specialValueText()
        return w.prefix() + w.textFromValue(w.value()) + w.suffix()
    if isinstance(w, QLineEdit):
        committed = w.property("committed_text")
        return None if committed is None else str(committed)
    return None


def uncommitted(obj) -> bool:
    """Whether the editor ``obj`` holds typed text that is not yet its value."""
    w = _editor(obj)
    if w is None:
        return False
    committed = _committed_text(w)
    text = w.lineEdit().text() if isinstance(w, QAbstractSpinBox) else w.text()
    return committed is not None and text != committed


def revert(obj) -> None:
    """Put the committed text back into editor ``obj`` (no signal: the value is unchanged)."""
    w = _editor(obj)
    committed = None if w is None else _committed_text(w)
    if committed is None:
        return
    line = w.lineEdit() if isinstance(w, QAbstractSpinBox) else w
    with QSignalBlocker(w):
        if isinstance(w, QAbstractSpinBox):
            w.setValue(w.value())  # rewrites the text and drops the spin box's pending edit
    if line.text() != committed:
        with QSignalBlocker(w), QSignalBlocker(line):
            line.setText(committed)
    line.selectAll()
    if isinstance(w, QLineEdit):
        w.setModified(False)


class InputGuard(QObject):
    """Event filter: undo/redo keys revert uncommitted typing, else reach the application's
    actions; the wheel only when focused."""

    def eventFilter(self, obj, ev) -> bool:
        t = ev.type()
        if t == QEvent.ShortcutOverride and is_history_key(ev):
            if uncommitted(obj):
                ev.accept()  # ours: no shortcut; the key press follows and reverts the text
            else:
                ev.ignore()  # not ours: the shortcut map then triggers the application's action
            return True
        if t == QEvent.KeyPress and is_history_key(ev):
            # reached the field: either it holds uncommitted text (undo reverts it, redo keeps
            # it) or the application had no action to take; never the field's own undo stack
            if uncommitted(obj) and not is_redo_key(ev):
                revert(obj)
            return True
        if t == QEvent.Wheel and isinstance(obj, QWidget) and (isinstance(obj, QComboBox)
                                                               or not _focused(obj)):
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


class Combo(QComboBox):
    """A guarded combo box (undo keys reach the application, the wheel always goes to the
    inspector) as narrow as ``chars`` characters, wider when its column has room."""

    def __init__(self, chars: int = 6, parent=None):
        super().__init__(parent)
        self.setMinimumContentsLength(chars)
        self.setSizeAdjustPolicy(QComboBox.AdjustToMinimumContentsLengthWithIcon)
        guard(self)

    def wheelEvent(self, ev) -> None:  # (the guard already ignores it; this keeps it so unguarded)
        ev.ignore()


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


class _Clamping:
    """Mixin: typing is never eaten.  Qt's spin box validator rejects the keystroke that takes
    the text past the range (type 120 in a 0..90 field and it shows 12, then commits 12).  Here
    a well-formed number outside the range is ``Intermediate`` instead, and with
    ``CorrectToNearestValue`` the commit (Return, focus out) clamps it to the range, as in
    Blender; the field then shows the clamped value."""

    def _clamping(self) -> None:
        self.setCorrectionMode(QAbstractSpinBox.CorrectToNearestValue)

    def _body(self, text: str) -> str:
        """``text`` with prefix, suffix, group separators stripped and a '.' decimal point."""
        t = text
        if self.prefix() and t.startswith(self.prefix()):
            t = t[len(self.prefix()):]
        if self.suffix() and t.endswith(self.suffix()):
            t = t[: len(t) - len(self.suffix())]
        t = t.strip().replace(self.locale().groupSeparator(), "")
        return t.replace(self.locale().decimalPoint(), ".")

    def _number(self, text: str):
        """The number ``text`` (prefix and suffix stripped) spells, or ``None``; scientific
        notation (``2.5e-1``) included, and for an integer field only a whole number."""
        t = self._body(text)
        try:
            v = float(t)
        except ValueError:
            return None
        if isinstance(self, QSpinBox):
            if not math.isfinite(v) or not v.is_integer():
                return None
            return int(v)
        return v

    def _scientific(self, text: str) -> bool:
        """Whether ``text`` is (the start of) a number in scientific notation, which Qt's own
        validator would refuse keystroke by keystroke (it ate the "e" of ``2.5e-1``)."""
        if self.specialValueText() and text == self.specialValueText():
            return False
        body = self._body(text)
        return "e" in body.lower() and _SCI_PARTIAL.fullmatch(body) is not None

    def validate(self, text: str, pos: int):
        if self._scientific(text):
            v = self._number(text)
            if v is not None and math.isfinite(v) and self.minimum() <= v <= self.maximum():
                return QValidator.Acceptable, text, pos
            return QValidator.Intermediate, text, pos  # being typed, too big, or out of range
        state, text, pos = super().validate(text, pos)
        if state == QValidator.Invalid:
            v = self._number(text)
            if v is not None and math.isfinite(v) and not self.minimum() <= v <= self.maximum():
                return QValidator.Intermediate, text, pos
        return state, text, pos

    def valueFromText(self, text: str):
        v = self._number(text)
        if v is not None and math.isfinite(v):
            return min(max(v, self.minimum()), self.maximum())
        return super().valueFromText(text)

    def fixup(self, text: str) -> str:
        v = self._number(text)
        if v is not None and math.isfinite(v) and not self.minimum() <= v <= self.maximum():
            v = min(max(v, self.minimum()), self.maximum())
            return self.prefix() + self.textFromValue(v) + self.suffix()
        if self._scientific(text) or (v is not None and not math.isfinite(v)):
            # not a finite number (1e400 overflows, "2.5e" is unfinished): refuse it, keep the
            # value, say why in one line
            kept = self.textFromValue(self.value())
            self._refuse(f"{self._body(text)!r} is not a finite number; the field keeps {kept}")
            return self.prefix() + kept + self.suffix()
        return super().fixup(text)

    def _refuse(self, message: str) -> None:
        """Show ``message`` where the panel reports refused edits (an ancestor's ``report``),
        once per refused text (Qt calls ``fixup`` more than once per commit)."""
        if getattr(self, "_refused", None) == message:
            return
        self._refused = message
        w = self.parentWidget()
        while w is not None:
            report = getattr(w, "report", None)
            if callable(report):
                report(message)
                break
            w = w.parentWidget()
        else:
            QToolTip.showText(self.mapToGlobal(self.rect().bottomLeft()), message, self)
        QTimer.singleShot(0, self._forget_refusal)

    def _forget_refusal(self) -> None:
        self._refused = None


class _Stepping:
    """Mixin: ``stepping`` is true while ``stepBy`` changes the value (not a typed commit)."""

    stepping = False

    def stepBy(self, steps: int) -> None:
        self.stepping = True
        try:
            self._step(steps)
        finally:
            self.stepping = False

    def _step(self, steps: int) -> None:
        super().stepBy(steps)


class Spin(_Clamping, _Stepping, _Compact, QDoubleSpinBox):
    """A compact double spin box; ``step=None`` steps by a tenth of the value's magnitude, but
    never by less than ``base`` (so stepping from 0 is not stuck in the last decimal)."""

    def __init__(self, lo=-1e6, hi=1e6, decimals=4, step=None, buttons=True, chars=7, parent=None,
                 base=None):
        super().__init__(parent)
        self.chars = chars
        self.setDecimals(decimals)
        self.setRange(lo, hi)
        self.base = None
        if step is None:
            self.setStepType(QAbstractSpinBox.AdaptiveDecimalStepType)
            self.setSingleStep(10.0 ** -decimals)
            if base is not None and base > 10.0 ** -decimals:
                self.base = float(base)
        else:
            self.setSingleStep(step)
        self.setKeyboardTracking(False)
        self.setAccelerated(True)
        if not buttons:
            self.setButtonSymbols(QAbstractSpinBox.NoButtons)
        self.setAlignment(Qt.AlignRight | Qt.AlignVCenter)
        self._compact()
        self._clamping()
        guard(self)

    def _step(self, steps: int) -> None:
        v = self.value()
        # Qt's adaptive step is a tenth of the value's power of ten: below 10 * base it would
        # be smaller than base, so step by base there (from 0, Up gives base, not 0.0001)
        if self.base is None or self.isReadOnly():
            super()._step(steps)
            return
        edge = 10.0 * self.base
        toward_zero = (v > 0) == (steps < 0)
        if abs(v) > edge * (1 + 1e-9) or (abs(v) >= edge * (1 - 1e-9) and not toward_zero):
            super()._step(steps)
            return
        new = round(v + steps * self.base, self.decimals())
        self.setValue(min(max(new, self.minimum()), self.maximum()))
        self.selectAll()

    def textFromValue(self, v: float) -> str:
        text = super().textFromValue(v)
        point = self.locale().decimalPoint()
        if point in text:
            text = text.rstrip("0").rstrip(point)
        return "0" if text in ("-0", "") else text


class IntSpin(_Clamping, _Stepping, _Compact, QSpinBox):
    """A compact integer spin box, stepping by 1 below 100, 10 below 1000, ..."""

    def __init__(self, lo=-(2**31), hi=2**31 - 1, chars=6, parent=None):
        super().__init__(parent)
        self.chars = chars
        self.setRange(max(lo, -(2**31)), min(hi, 2**31 - 1))
        self.setStepType(QAbstractSpinBox.AdaptiveDecimalStepType)
        self.setKeyboardTracking(False)
        self.setAlignment(Qt.AlignRight | Qt.AlignVCenter)
        self._compact()
        self._clamping()
        guard(self)
