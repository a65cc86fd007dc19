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

__all__ = ["ShortcutsDialog", "ExamplesDialog"]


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


class ExamplesDialog(QDialog):
    """Help > About the examples: each built-in example, what it shows and the course section
    (and figure) to read with it; double-click a row (or Open) to open that example."""

    def __init__(self, examples, open_example=None, parent=None):
        super().__init__(parent)
        self.setWindowTitle("About the examples")
        self.keys = list(examples)
        table = QTableWidget(len(self.keys), 3)
        table.setHorizontalHeaderLabels(["Example", "Shows", "Course section"])
        table.verticalHeader().hide()
        table.setEditTriggers(QAbstractItemView.NoEditTriggers)
        table.setSelectionBehavior(QAbstractItemView.SelectRows)
        table.setSelectionMode(QAbstractItemView.SingleSelection)
        table.setWordWrap(False)
        for r, key in enumerate(self.keys):
            ex = examples[key]
            for c, text in enumerate((key, ex.title, ex.where)):
                table.setItem(r, c, QTableWidgetItem(text))
        table.resizeColumnsToContents()
        table.resizeRowsToContents()
        self.table = table
        lay = QVBoxLayout(self)
        lay.addWidget(table)
        bb = QDialogButtonBox(QDialogButtonBox.Close)
        if open_example is not None:
            go = bb.addButton("Open", QDialogButtonBox.AcceptRole)
            go.clicked.connect(lambda: self._open(open_example, table.currentRow()))
            table.cellDoubleClicked.connect(lambda r, _c: self._open(open_example, r))
        bb.rejected.connect(self.reject)
        lay.addWidget(bb)
        width = sum(table.columnWidth(c) for c in range(3)) + table.verticalScrollBar().sizeHint().width()
        height = sum(table.rowHeight(r) for r in range(table.rowCount())) + table.horizontalHeader().height()
        table.setMinimumWidth(width + 2 * table.frameWidth() + 4)
        table.setMinimumHeight(min(height + 2 * table.frameWidth() + 4, 480))

    def _open(self, open_example, row: int) -> None:
        if 0 <= row < len(self.keys):
            self.accept()
            open_example(self.keys[row])
