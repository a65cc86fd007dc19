"""Help > Keyboard and mouse: every binding of the viewport and the scene tree and every menu
shortcut, in sections, with every text shown whole (the table is sized to its contents, and the
dialog to the table, up to the screen; past that it scrolls vertically, never truncates)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont
from PySide6.QtWidgets import (
    QAbstractItemView,
    QDialog,
    QDialogButtonBox,
    QHeaderView,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
)

__all__ = ["ShortcutsDialog"]


class ShortcutsDialog(QDialog):
    def __init__(self, viewport_bindings, menu_shortcuts, parent=None, tree_bindings=()):
        super().__init__(parent)
        self.setWindowTitle("Keyboard and mouse")
        sections = [
            ("Viewport", list(viewport_bindings)),
            ("Scene tree", list(tree_bindings)),
            ("Menus", [(s, a) for a, s in menu_shortcuts if s]),
        ]
        rows = sum(len(r) + 1 for _t, r in sections if r)
        table = QTableWidget(rows, 2)
        table.setHorizontalHeaderLabels(["Binding", "Does"])
        table.verticalHeader().hide()
        table.setEditTriggers(QAbstractItemView.NoEditTriggers)
        table.setSelectionMode(QAbstractItemView.NoSelection)
        table.setWordWrap(False)
        table.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)  # the width fits instead
        bold = QFont(table.font())
        bold.setBold(True)
        i = 0
        for title, items in sections:
            if not items:
                continue
            head = QTableWidgetItem(title)
            head.setFont(bold)
            table.setItem(i, 0, head)
            table.setSpan(i, 0, 1, 2)
            i += 1
            for k, v in items:
                table.setItem(i, 0, QTableWidgetItem(k))
                table.setItem(i, 1, QTableWidgetItem(v))
                i += 1
        table.resizeColumnsToContents()
        table.resizeRowsToContents()
        for c in range(2):  # a little air after the longest text
            table.horizontalHeader().setSectionResizeMode(c, QHeaderView.Fixed)
            table.setColumnWidth(c, table.columnWidth(c) + 16)
        self.table = table
        lay = QVBoxLayout(self)
        lay.addWidget(table)
        bb = QDialogButtonBox(QDialogButtonBox.Close)
        bb.rejected.connect(self.reject)
        lay.addWidget(bb)
        self._fit()

    def _fit(self) -> None:
        t = self.table
        width = sum(t.columnWidth(c) for c in range(t.columnCount()))
        width += t.verticalScrollBar().sizeHint().width() + 2 * t.frameWidth() + 4
        height = sum(t.rowHeight(r) for r in range(t.rowCount())) + t.horizontalHeader().height()
        height += 2 * t.frameWidth() + 4
        t.setMinimumWidth(width)
        screen = self.screen().availableGeometry() if self.screen() else None
        if screen is not None:
            height = min(height, screen.height() - 120)
        t.setMinimumHeight(min(height, 400))
        self.resize(width + 24, height + 70)
