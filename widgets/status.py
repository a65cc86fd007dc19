"""``StatusBar``: the main window's status bar, whose message is never cut off unread.

``QStatusBar`` draws its temporary message (``showMessage``, an action's status tip) clipped at
the first permanent widget, so a long message (an import's counts, a refused file's reason)
loses its end with no way to read it.  Here the message is drawn elided with "…" and, while it
is elided, the bar's tooltip holds the whole text.  ``currentMessage()`` is still the whole
text.  The painting is Qt's own (``QStatusBar::paintEvent``: the panel, the frames of the
permanent widgets, the text in ``message_rect``), with the text elided.
"""

from __future__ import annotations

from PySide6.QtCore import QRect, Qt
from PySide6.QtGui import QPainter
from PySide6.QtWidgets import QSizeGrip, QStatusBar, QStyle, QStyleOption

__all__ = ["StatusBar"]


class StatusBar(QStatusBar):
    def __init__(self, parent=None):
        super().__init__(parent)
        self._permanent: list = []
        self.messageChanged.connect(self._sync_tooltip)

    # the permanent widgets (Qt does not tell which children they are) -------------------------
    def addPermanentWidget(self, widget, stretch: int = 0) -> None:
        self._permanent.append(widget)
        super().addPermanentWidget(widget, stretch)

    def insertPermanentWidget(self, index: int, widget, stretch: int = 0) -> int:
        self._permanent.append(widget)
        return super().insertPermanentWidget(index, widget, stretch)

    def removeWidget(self, widget) -> None:
        if widget in self._permanent:
            self._permanent.remove(widget)
        super().removeWidget(widget)

    def _shown_permanent(self) -> list:
        return [w for w in self._permanent if w.isVisible()]

    # the message ------------------------------------------------------------------------------
    def message_rect(self) -> QRect:
        """Where the message is drawn: from the left edge to the first permanent widget (or the
        size grip), as Qt's ``QStatusBarPrivate::messageRect`` (left to right)."""
        left, right = 6, self.width() - 12
        grip = self.findChild(QSizeGrip)
        if grip is not None and grip.isVisible():
            right = grip.x()
        shown = self._shown_permanent()
        if shown:
            right = min(right, min(w.x() for w in shown) - 2)
        return QRect(left, 0, max(right - left, 0), self.height())

    def shown_message(self) -> str:
        """The message as drawn: elided with "…" when it is wider than ``message_rect``."""
        msg = self.currentMessage()
        if not msg:
            return ""
        return self.fontMetrics().elidedText(msg, Qt.ElideRight, self.message_rect().width())

    def _sync_tooltip(self, *_a) -> None:
        msg = self.currentMessage()
        self.setToolTip(msg if msg and self.shown_message() != msg else "")

    def resizeEvent(self, e) -> None:
        super().resizeEvent(e)
        self._sync_tooltip()

    def paintEvent(self, e) -> None:
        msg = self.currentMessage()
        if not msg:
            super().paintEvent(e)
            return
        p = QPainter(self)
        opt = QStyleOption()
        opt.initFrom(self)
        self.style().drawPrimitive(QStyle.PE_PanelStatusBar, opt, p, self)
        for w in self._shown_permanent():
            r = w.geometry().adjusted(-2, -1, 2, 1)
            if e.rect().intersects(r):
                item = QStyleOption()
                item.rect, item.palette, item.state = r, self.palette(), QStyle.State_None
                self.style().drawPrimitive(QStyle.PE_FrameStatusBarItem, item, p, w)
        p.setPen(self.palette().windowText().color())
        p.drawText(self.message_rect(), Qt.AlignLeading | Qt.AlignVCenter | Qt.TextSingleLine,
                   self.shown_message())
        p.end()
