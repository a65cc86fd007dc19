"""Small one-property controls for the inspector panels.

Each control shows one value and emits ``edited(value, merge_key)`` when the user changes it.
``set_value`` refreshes the display with the control's own signals blocked, so a refresh
never turns into an edit.  A continuous gesture (a slider drag, spin-box auto-repeat, typing
in quick succession) keeps one merge key, so it becomes one undo step.
"""

from __future__ import annotations

import itertools
import math
import time

from PySide6.QtCore import QSignalBlocker, Qt, Signal
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QCheckBox,
    QColorDialog,
    QComboBox,
    QDoubleSpinBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QSlider,
    QSpinBox,
    QWidget,
)

__all__ = [
    "ValueControl",
    "VecEdit",
    "ColorEdit",
    "NumberEdit",
    "IntEdit",
    "ChoiceEdit",
    "BoolEdit",
    "TextEdit",
    "MatrixEdit",
    "control_for",
]

_keys = itertools.count(1)


class ValueControl(QWidget):
    edited = Signal(object, object)  # value, merge key

    GESTURE_S = 0.8

    def __init__(self, parent=None):
        super().__init__(parent)
        self._key = None
        self._last = 0.0

    def _merge_key(self, new_gesture: bool = False):
        now = time.monotonic()
        if new_gesture or self._key is None or now - self._last > self.GESTURE_S:
            self._key = f"ctl-{id(self)}-{next(_keys)}"
        self._last = now
        return self._key

    def _emit(self, value, new_gesture=False):
        self.edited.emit(value, self._merge_key(new_gesture))

    def end_gesture(self):
        self._key = None

    def set_value(self, value) -> None:  # pragma: no cover - overridden
        raise NotImplementedError


def _spin(decimals=4, lo=-1e9, hi=1e9, step=0.1):
    s = QDoubleSpinBox()
    s.setDecimals(decimals)
    s.setRange(lo, hi)
    s.setSingleStep(step)
    s.setKeyboardTracking(False)
    s.setMinimumWidth(70)
    return s


class VecEdit(ValueControl):
    def __init__(self, n=3, labels="xyzw", decimals=4, step=0.1, parent=None):
        super().__init__(parent)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        self.spins = []
        for i in range(n):
            lab = QLabel(labels[i])
            lab.setStyleSheet("color: gray")
            sp = _spin(decimals, step=step)
            sp.valueChanged.connect(lambda _v: self._emit(self.value()))
            lay.addWidget(lab)
            lay.addWidget(sp, 1)
            self.spins.append(sp)

    def value(self):
        return tuple(float(s.value()) for s in self.spins)

    def set_value(self, value):
        for s, v in zip(self.spins, value, strict=True):
            with QSignalBlocker(s):
                s.setValue(float(v))


class ColorEdit(ValueControl):
    """A colour button (opens a picker with alpha) and RGBA numbers."""

    def __init__(self, parent=None):
        super().__init__(parent)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        self.button = QPushButton()
        self.button.setFixedWidth(44)
        self.button.clicked.connect(self._pick)
        self.vec = VecEdit(4, "rgba", decimals=3, step=0.05)
        self.vec.edited.connect(lambda v, k: self.edited.emit(v, k))
        lay.addWidget(self.button)
        lay.addWidget(self.vec, 1)
        self._value = (1.0, 1.0, 1.0, 1.0)

    def _pick(self):
        c = QColorDialog.getColor(
            QColor.fromRgbF(*[min(max(v, 0.0), 1.0) for v in self._value]),
            self,
            "Colour",
            QColorDialog.ShowAlphaChannel,
        )
        if c.isValid():
            self._emit((c.redF(), c.greenF(), c.blueF(), c.alphaF()), new_gesture=True)

    def set_value(self, value):
        self._value = tuple(value)
        self.vec.set_value(value)
        c = QColor.fromRgbF(*[min(max(v, 0.0), 1.0) for v in value[:3]])
        self.button.setStyleSheet(f"background-color: {c.name()}; border: 1px solid #444;")


class NumberEdit(ValueControl):
    """A spin box, with a slider when the range is finite."""

    def __init__(self, lo=-1e9, hi=1e9, decimals=4, parent=None):
        super().__init__(parent)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        finite = math.isfinite(lo) and math.isfinite(hi)
        self.spin = _spin(
            decimals,
            lo if math.isfinite(lo) else -1e9,
            hi if math.isfinite(hi) else 1e9,
            step=(hi - lo) / 100 if finite else 0.1,
        )
        self.spin.valueChanged.connect(lambda v: self._emit(float(v)))
        self.slider = None
        if finite:
            self.lo, self.hi = lo, hi
            self.slider = QSlider(Qt.Horizontal)
            self.slider.setRange(0, 1000)
            self.slider.sliderPressed.connect(lambda: self._merge_key(new_gesture=True))
            self.slider.valueChanged.connect(self._slid)
            self.slider.sliderReleased.connect(self.end_gesture)
            lay.addWidget(self.slider, 2)
        lay.addWidget(self.spin, 1)

    def _slid(self, i):
        v = self.lo + (self.hi - self.lo) * i / 1000.0
        with QSignalBlocker(self.spin):
            self.spin.setValue(v)
        self._emit(float(v))

    def set_value(self, value):
        with QSignalBlocker(self.spin):
            self.spin.setValue(float(value))
        if self.slider is not None:
            with QSignalBlocker(self.slider):
                self.slider.setValue(int(round(1000 * (value - self.lo) / (self.hi - self.lo))))


class IntEdit(ValueControl):
    def __init__(self, lo=-(2**31), hi=2**31 - 1, parent=None):
        super().__init__(parent)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        self.spin = QSpinBox()
        self.spin.setRange(max(lo, -(2**31)), min(hi, 2**31 - 1))
        self.spin.setKeyboardTracking(False)
        self.spin.valueChanged.connect(lambda v: self._emit(int(v)))
        lay.addWidget(self.spin)

    def set_value(self, value):
        with QSignalBlocker(self.spin):
            self.spin.setValue(int(value))


class ChoiceEdit(ValueControl):
    def __init__(self, options, inherit: bool = False, parent=None):
        super().__init__(parent)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        self.combo = QComboBox()
        self.options = ([None] if inherit else []) + list(options)
        for o in self.options:
            self.combo.addItem("(inherit)" if o is None else str(o).replace("_", " "))
        self.combo.currentIndexChanged.connect(lambda i: self._emit(self.options[i], new_gesture=True))
        lay.addWidget(self.combo)

    def set_value(self, value):
        with QSignalBlocker(self.combo):
            self.combo.setCurrentIndex(self.options.index(value) if value in self.options else 0)


class BoolEdit(ValueControl):
    def __init__(self, inherit: bool = False, parent=None):
        super().__init__(parent)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        self.check = QCheckBox()
        self.check.setTristate(inherit)
        self.inherit = inherit
        self.check.stateChanged.connect(self._changed)
        lay.addWidget(self.check)

    def _changed(self, state):
        st = Qt.CheckState(state)
        v = None if st == Qt.PartiallyChecked else st == Qt.Checked
        self._emit(v, new_gesture=True)

    def set_value(self, value):
        with QSignalBlocker(self.check):
            if value is None:
                self.check.setCheckState(Qt.PartiallyChecked)
            else:
                self.check.setCheckState(Qt.Checked if value else Qt.Unchecked)


class TextEdit(ValueControl):
    def __init__(self, parent=None):
        super().__init__(parent)
        lay = QHBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        self.line = QLineEdit()
        self.line.editingFinished.connect(lambda: self._emit(self.line.text(), new_gesture=True))
        lay.addWidget(self.line)

    def set_value(self, value):
        with QSignalBlocker(self.line):
            self.line.setText("" if value is None else str(value))


class MatrixEdit(ValueControl):
    """A 4x4 matrix, ``M[row][col]`` as in renderer.math; read-only or editable."""

    def __init__(self, editable=True, parent=None):
        super().__init__(parent)
        grid = QGridLayout(self)
        grid.setContentsMargins(0, 0, 0, 0)
        grid.setSpacing(2)
        self.cells = []
        for r in range(4):
            row = []
            for c in range(4):
                sp = _spin(4, step=0.1)
                sp.setReadOnly(not editable)
                sp.setButtonSymbols(QDoubleSpinBox.NoButtons if not editable else QDoubleSpinBox.UpDownArrows)
                sp.valueChanged.connect(lambda _v: self._emit(self.value()))
                grid.addWidget(sp, r, c)
                row.append(sp)
            self.cells.append(row)

    def value(self):
        return [[float(self.cells[r][c].value()) for c in range(4)] for r in range(4)]

    def set_value(self, m):
        for r in range(4):
            for c in range(4):
                with QSignalBlocker(self.cells[r][c]):
                    self.cells[r][c].setValue(float(m[r][c]))


def control_for(check, optional: bool = False) -> ValueControl:
    """The control that edits a field validated by ``check`` (see renderer.scene.fields)."""
    kind = getattr(check, "kind", "text")
    info = getattr(check, "info", {})
    inherit = optional or info.get("optional", False)
    if kind == "rgba":
        return ColorEdit()
    if kind == "vec":
        return VecEdit(info["n"])
    if kind == "number":
        return NumberEdit(info.get("lo", -math.inf), info.get("hi", math.inf))
    if kind == "integer":
        return IntEdit(info.get("lo", -(2**31)), info.get("hi", 2**31 - 1))
    if kind == "choice":
        return ChoiceEdit(info["options"], inherit=inherit)
    if kind == "bool":
        return BoolEdit(inherit=inherit)
    return TextEdit()
