"""Small one-property controls for the inspector panels.

Each control shows one value and emits ``edited(value, merge_key)`` when the user changes it.
``set_value`` refreshes the display with the control's own signals blocked, so a refresh
never turns into an edit, and remembers the value shown: an "edit" that would give the value
already there (Return on an unchanged field, a focus change) emits nothing, so it never
becomes an empty undo step.  A continuous gesture (a slider drag, spin-box auto-repeat,
typing in quick succession) keeps one merge key, so it becomes one undo step.

Vectors and matrices keep the exact value they were given and replace only the component the
user edited, so editing one cell never rounds the others to the displayed decimals.  Inputs
are compact and guarded (see ``widgets.inputs``): undo/redo keys reach the application, the
wheel scrolls the inspector unless the input has focus.  Ranges and steps per field name come
from ``widgets.ranges``.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time

from PySide6.QtCore import QSignalBlocker, Qt, Signal
from PySide6.QtGui import QPalette
from PySide6.QtWidgets import (
    QCheckBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QSlider,
    QWidget,
)

from .inputs import Combo, IntSpin, Spin, guard
from .ranges import FIELD_RANGES, MATRIX, UiRange, range_for

__all__ = [
    "ValueControl",
    "VecEdit",
    "NumberEdit",
    "IntEdit",
    "ChoiceEdit",
    "BoolEdit",
    "TextEdit",
    "MatrixEdit",
    "control_for",
    "same_value",
]

_keys = itertools.count(1)
_UNSET = object()


def same_value(a, b) -> bool:
    """Equal, with numbers compared to 1e-12 (so a rounding echo is not an edit)."""
    if a is _UNSET or b is _UNSET:
        return False
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(same_value(x, y) for x, y in zip(a, b, strict=True))
    num = (int, float)
    if isinstance(a, num) and isinstance(b, num) and not isinstance(a, bool) and not isinstance(b, bool):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)
    return type(a) is type(b) and a == b


def _hbox(widget) -> QHBoxLayout:
    lay = QHBoxLayout(widget)
    lay.setContentsMargins(0, 0, 0, 0)
    lay.setSpacing(3)
    return lay


class ValueControl(QWidget):
    edited = Signal(object, object)  # value, merge key

    GESTURE_S = 0.8

    def __init__(self, parent=None):
        super().__init__(parent)
        self._key = None
        self._last = 0.0
        self._held = False  # a press-drag-release gesture (slider) is in progress
        self._shown = _UNSET

    def _merge_key(self, new_gesture: bool = False):
        now = time.monotonic()
        stale = not self._held and now - self._last > self.GESTURE_S
        if new_gesture or self._key is None or stale:
            self._key = f"ctl-{id(self)}-{next(_keys)}"
        self._last = now
        return self._key

    def _emit(self, value, new_gesture=False):
        if same_value(value, self._shown):
            return  # nothing changed: no edit, no empty undo step
        self._shown = value
        self.edited.emit(value, self._merge_key(new_gesture))

    def _emit_spin(self, spin, value):
        """Emit ``value`` that ``spin`` changed to: a step (arrow, auto-repeat, wheel) joins the
        current gesture; anything else (a typed commit) is an undo step of its own."""
        if getattr(spin, "stepping", False):
            self._emit(value)
            return
        self._emit(value, new_gesture=True)
        if not self._held:
            self.end_gesture()

    def begin_gesture(self):
        self._held = True
        self._merge_key(new_gesture=True)

    def end_gesture(self):
        self._held = False
        self._key = None

    def value(self):
        return None if self._shown is _UNSET else self._shown

    def set_value(self, value) -> None:
        self._shown = value
        self._show(value)

    def _show(self, value) -> None:  # pragma: no cover - overridden
        raise NotImplementedError


class VecEdit(ValueControl):
    """``n`` compact number fields in a row; ``rng`` (a ``UiRange``) sets range and step."""

    def __init__(self, n=3, labels="xyzw", decimals=None, step=None, rng=None, parent=None):
        super().__init__(parent)
        rng = rng or range_for(None)
        if decimals is not None or step is not None:
            rng = dataclasses.replace(
                rng, decimals=rng.decimals if decimals is None else decimals, step=step or rng.step
            )
        lay = _hbox(self)
        self.spins = []
        self.labels = []
        for i in range(n):
            lab = QLabel(labels[i])
            lab.setStyleSheet("color: gray")
            self.labels.append(lab)
            sp = Spin(rng.lo, rng.hi, rng.decimals, rng.step, buttons=False, chars=6, base=rng.base)
            sp.min_chars = 3
            sp.valueChanged.connect(lambda v, i=i, sp=sp: self._component(i, float(v), sp))
            lay.addWidget(lab)
            lay.addWidget(sp, 1)
            self.spins.append(sp)
        self._value = tuple(0.0 for _ in range(n))

    def _component(self, i, v, spin=None):
        value = list(self._value)
        value[i] = v
        self._value = tuple(value)
        self._emit_spin(spin, self._value)

    def value(self):
        return self._value

    def _show(self, value):
        self._value = tuple(float(v) for v in value)
        for s, v in zip(self.spins, self._value, strict=True):
            with QSignalBlocker(s):
                s.setValue(v)


class NumberEdit(ValueControl):
    """A spin box, with a slider (linear or logarithmic) when the range asks for one.

    ``NumberEdit(lo, hi)`` keeps the old signature; ``rng`` (a ``UiRange``) says it all.
    With ``rng.special`` the lowest value shows that text and means ``None``.
    """

    STEPS = 1000

    def __init__(self, lo=-math.inf, hi=math.inf, decimals=4, rng: UiRange | None = None,
                 parent=None):
        super().__init__(parent)
        if rng is None:
            rng = dataclasses.replace(range_for(None, lo, hi), decimals=decimals)
        self.rng = rng
        lay = _hbox(self)
        self.spin = Spin(rng.lo, rng.hi, rng.decimals, rng.step, base=rng.base)
        if rng.special:
            self.spin.setSpecialValueText(rng.special)
            self.spin.chars = max(self.spin.chars, len(rng.special) - 2)
        self.spin.valueChanged.connect(lambda v: self._emit_spin(self.spin, self._from_spin(v)))
        self.slider = None
        if rng.slider is not None:
            self.lo, self.hi = rng.slider
            self.slider = guard(QSlider(Qt.Horizontal))
            self.slider.setRange(0, self.STEPS)
            self.slider.setMinimumWidth(40)
            self.slider.sliderPressed.connect(self.begin_gesture)
            self.slider.valueChanged.connect(self._slid)
            self.slider.sliderReleased.connect(self.end_gesture)
            lay.addWidget(self.slider, 3)
        lay.addWidget(self.spin, 2)

    def _from_spin(self, v):
        if self.rng.special and v <= self.spin.minimum():
            return None
        return float(v)

    def _to_pos(self, v: float) -> int:
        lo, hi = self.lo, self.hi
        if self.rng.log:
            t = 0.0 if v <= lo else math.log(v / lo) / math.log(hi / lo)
        else:
            t = (v - lo) / (hi - lo)
        return int(round(self.STEPS * min(max(t, 0.0), 1.0)))

    def _from_pos(self, i: int) -> float:
        t = i / self.STEPS
        lo, hi = self.lo, self.hi
        v = lo * (hi / lo) ** t if self.rng.log else lo + (hi - lo) * t
        return round(v, self.rng.decimals)

    def _slid(self, i):
        v = self._from_pos(i)
        with QSignalBlocker(self.spin):
            self.spin.setValue(v)
        self._emit(float(self.spin.value()))

    def _show(self, value):
        with QSignalBlocker(self.spin):
            self.spin.setValue(self.spin.minimum() if value is None else float(value))
        if self.slider is not None and value is not None:
            with QSignalBlocker(self.slider):
                self.slider.setValue(self._to_pos(float(value)))


class IntEdit(ValueControl):
    def __init__(self, lo=-(2**31), hi=2**31 - 1, parent=None):
        super().__init__(parent)
        lay = _hbox(self)
        self.spin = IntSpin(lo, hi)
        self.spin.valueChanged.connect(lambda v: self._emit_spin(self.spin, int(v)))
        lay.addWidget(self.spin)

    def _show(self, value):
        with QSignalBlocker(self.spin):
            self.spin.setValue(int(value))


class ChoiceEdit(ValueControl):
    def __init__(self, options, inherit: bool = False, parent=None):
        super().__init__(parent)
        lay = _hbox(self)
        self.combo = Combo(6)
        self.options = ([None] if inherit else []) + list(options)
        for o in self.options:
            self.combo.addItem("(inherit)" if o is None else str(o).replace("_", " "))
        self.combo.currentIndexChanged.connect(lambda i: self._emit(self.options[i], new_gesture=True))
        lay.addWidget(self.combo, 1)

    def _show(self, value):
        with QSignalBlocker(self.combo):
            self.combo.setCurrentIndex(self.options.index(value) if value in self.options else 0)


class BoolEdit(ValueControl):
    def __init__(self, inherit: bool = False, text: str = "", parent=None):
        super().__init__(parent)
        lay = _hbox(self)
        self.check = QCheckBox(text)
        self.check.setTristate(inherit)
        self.inherit = inherit
        self.check.stateChanged.connect(self._changed)
        lay.addWidget(self.check)

    def _changed(self, state):
        st = Qt.CheckState(state)
        v = None if st == Qt.PartiallyChecked else st == Qt.Checked
        self._emit(v, new_gesture=True)

    def _show(self, value):
        with QSignalBlocker(self.check):
            if value is None:
                self.check.setCheckState(Qt.PartiallyChecked)
            else:
                self.check.setCheckState(Qt.Checked if value else Qt.Unchecked)


class TextEdit(ValueControl):
    def __init__(self, parent=None):
        super().__init__(parent)
        lay = _hbox(self)
        self.line = guard(QLineEdit())
        self.line.setMinimumWidth(60)
        self.line.editingFinished.connect(self._finished)
        lay.addWidget(self.line)

    def _finished(self):
        # the text is committed: Ctrl+Z now undoes the document, not the typing (widgets.inputs)
        self.line.setProperty("committed_text", self.line.text())
        self._emit(self.line.text(), new_gesture=True)

    def _show(self, value):
        text = "" if value is None else str(value)
        self.line.setProperty("committed_text", text)
        with QSignalBlocker(self.line):
            self.line.setText(text)
            self.line.setCursorPosition(0)  # a long name shows its start


def _read_only_look(spin) -> None:
    """Make ``spin`` look like text, not an input: no frame, the window's background, grey
    text, no focus (a click or Tab never lands in it)."""
    spin.setFrame(False)
    spin.setFocusPolicy(Qt.NoFocus)
    spin.lineEdit().setFocusPolicy(Qt.NoFocus)
    pal = spin.palette()
    for role in (QPalette.Base, QPalette.Button):
        pal.setColor(role, pal.color(QPalette.Window))
    pal.setColor(QPalette.Text, pal.color(QPalette.PlaceholderText))
    spin.setPalette(pal)
    spin.lineEdit().setPalette(pal)
    spin.setAutoFillBackground(False)


class MatrixEdit(ValueControl):
    """A 4x4 matrix, ``M[row][col]`` as in renderer.math; editable, or read-only and looking
    it (no frame, no input background, grey text, never focused)."""

    def __init__(self, editable=True, parent=None):
        super().__init__(parent)
        grid = QGridLayout(self)
        grid.setContentsMargins(0, 0, 0, 0)
        grid.setSpacing(2)
        self.cells = []
        for r in range(4):
            row = []
            for c in range(4):
                sp = Spin(MATRIX.lo, MATRIX.hi, MATRIX.decimals, MATRIX.step, buttons=False, chars=6,
                          base=MATRIX.base)
                sp.min_chars = 3
                sp.setReadOnly(not editable)
                if not editable:
                    _read_only_look(sp)
                sp.valueChanged.connect(lambda v, r=r, c=c, sp=sp: self._cell(r, c, float(v), sp))
                grid.addWidget(sp, r, c)
                row.append(sp)
            self.cells.append(row)
        for c in range(4):
            grid.setColumnStretch(c, 1)
        self._m = [[float(r == c) for c in range(4)] for r in range(4)]

    def _cell(self, r, c, v, spin=None):
        m = [list(row) for row in self._m]
        m[r][c] = v
        self._m = m
        self._emit_spin(spin, m)

    def value(self):
        return [list(row) for row in self._m]

    def _show(self, m):
        self._m = [[float(m[r][c]) for c in range(4)] for r in range(4)]
        self._shown = [list(row) for row in self._m]
        for r in range(4):
            for c in range(4):
                with QSignalBlocker(self.cells[r][c]):
                    self.cells[r][c].setValue(self._m[r][c])


def control_for(check, optional: bool = False, name: str | None = None) -> ValueControl:
    """The control that edits a field validated by ``check`` (see renderer.scene.fields);
    ``name`` picks the field's range and step from ``widgets.ranges``."""
    from .color import ColorEdit

    kind = getattr(check, "kind", "text")
    info = getattr(check, "info", {})
    inherit = optional or info.get("optional", False)
    if kind == "rgba":
        return ColorEdit()
    if kind == "vec":
        return VecEdit(info["n"], rng=range_for(name))
    known = ("rgba", "vec", "number", "integer", "choice", "bool")
    if kind == "number" or (kind not in known and name in FIELD_RANGES):  # spot_cutoff, aspect
        return NumberEdit(rng=range_for(name, info.get("lo", -math.inf), info.get("hi", math.inf)))
    if kind == "integer":
        return IntEdit(info.get("lo", -(2**31)), info.get("hi", 2**31 - 1))
    if kind == "choice":
        return ChoiceEdit(info["options"], inherit=inherit)
    if kind == "bool":
        return BoolEdit(inherit=inherit)
    return TextEdit()


def __getattr__(name):  # ColorEdit lives in widgets.color (it needs VecEdit from here)
    if name == "ColorEdit":
        from .color import ColorEdit

        return ColorEdit
    raise AttributeError(name)
