"""``ColorEdit``: a colour swatch that opens a popup with RGBA fields and the colour dialog.

The swatch takes one compact row (the inspector is a narrow dock); its text gives the numbers
so they can be read without opening it.  The popup's fields (``ColorEdit.vec``) edit the
exact components (values above 1 are allowed, as OpenGL allows them for lights), the
"Dialog..." button opens ``QColorDialog`` with alpha.

One opening of the popup is one gesture, so one undo step: whatever is typed or stepped in
its four fields, and a colour chosen with its "Dialog..." button, until it closes (as a colour
picker's OK is one step in Blender).  Each new opening starts a new step.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QPoint, Qt
from PySide6.QtGui import QAction, QColor, QKeySequence
from PySide6.QtWidgets import QColorDialog, QFrame, QPushButton, QSizePolicy, QToolButton, QVBoxLayout

from .controls import ValueControl, VecEdit, _hbox
from .ranges import COLOR

__all__ = ["ColorEdit"]

_HISTORY_KEYS = [
    *QKeySequence.keyBindings(QKeySequence.Undo),
    *QKeySequence.keyBindings(QKeySequence.Redo),
    QKeySequence("Ctrl+Y"),
]


def _qcolor(value) -> QColor:
    return QColor.fromRgbF(*[min(max(float(v), 0.0), 1.0) for v in value[:3]])


class ColorEdit(ValueControl):
    def __init__(self, parent=None):
        super().__init__(parent)
        lay = _hbox(self)
        self.button = QToolButton()
        self.button.setToolButtonStyle(Qt.ToolButtonTextOnly)
        self.button.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Fixed)
        self.button.setMinimumWidth(60)
        self.button.clicked.connect(self.open_popup)
        lay.addWidget(self.button, 1)
        self.popup = QFrame(self, Qt.Popup)
        self.popup.setFrameShape(QFrame.StyledPanel)
        self.popup.installEventFilter(self)  # its closing ends the popup's one gesture
        v = QVBoxLayout(self.popup)
        v.setContentsMargins(6, 6, 6, 6)
        self.vec = VecEdit(4, "rgba", rng=COLOR)
        self._vec_key = None
        self.vec.edited.connect(self._from_vec)
        self.vec.setMinimumWidth(260)
        v.addWidget(self.vec)
        more = QPushButton("Dialog...")
        more.clicked.connect(self._pick)
        v.addWidget(more, 0, Qt.AlignRight)
        self._value = (1.0, 1.0, 1.0, 1.0)
        self._picking = False  # (the popup hides for the dialog: its gesture goes on)

    def _from_vec(self, value, key):
        # while the popup is open its edits are one gesture (begun by open_popup); otherwise
        # one undo step per gesture of the fields (a typed commit, a burst of arrow presses)
        new = not self._held and key != self._vec_key
        self._vec_key = key
        self._emit(tuple(value), new_gesture=new)

    def eventFilter(self, obj, ev):
        if obj is self.popup and ev.type() == QEvent.Hide and not self._picking:
            self.end_gesture()
        return False

    def open_popup(self):
        self._share_history_actions()
        self.begin_gesture()  # everything until the popup closes is one undo step
        self.popup.adjustSize()
        pos = self.button.mapToGlobal(QPoint(0, self.button.height()))
        screen = self.screen().availableGeometry()
        x = min(pos.x(), screen.right() - self.popup.width())
        self.popup.move(max(x, screen.left()), pos.y())
        self.popup.show()
        self.vec.spins[0].setFocus()

    def _share_history_actions(self):
        """The popup is a window of its own: give it the main window's undo/redo actions so
        their shortcuts work while it is open."""
        win = self.window()
        if win is None or win is self:
            return
        for a in win.findChildren(QAction):
            keys = a.shortcuts()
            if a not in self.popup.actions() and any(
                k.matches(h) == QKeySequence.ExactMatch for k in keys for h in _HISTORY_KEYS
            ):
                self.popup.addAction(a)

    def _emit(self, value, new_gesture=False):
        self._value = tuple(value)
        self._paint()
        super()._emit(tuple(value), new_gesture)

    def _pick(self):
        opened = self._held  # from the popup: the dialog's colour joins the popup's step
        self._picking = True
        try:
            self.popup.hide()
        finally:
            self._picking = False
        c = QColorDialog.getColor(_qcolor(self._value), self, "Colour", QColorDialog.ShowAlphaChannel)
        if c.isValid():
            self._emit((c.redF(), c.greenF(), c.blueF(), c.alphaF()), new_gesture=not opened)
            self.vec.set_value(self._value)
        self.end_gesture()

    def value(self):
        return self._value

    def _show(self, value):
        self._value = tuple(float(v) for v in value)
        self.vec.set_value(self._value)
        self._paint()

    def _paint(self):
        c = _qcolor(self._value)
        fg = "#000" if c.lightnessF() > 0.55 else "#fff"
        nums = " ".join(f"{v:.2f}".rstrip("0").rstrip(".") for v in self._value)
        self.button.setText(nums)
        self.button.setToolTip(f"{c.name()}  alpha {self._value[3]:g}; click to edit")
        self.button.setStyleSheet(
            f"QToolButton {{ background-color: {c.name()}; color: {fg}; border: 1px solid #555;"
            " border-radius: 2px; padding: 2px 4px; }"
        )
