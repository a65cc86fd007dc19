"""Help > Keyboard and mouse: every binding of the viewport and every menu shortcut."""

from __future__ import annotations

from PySide6.QtWidgets import QDialog, QDialogButtonBox, QTableWidget, QTableWidgetItem, QVBoxLayout

__all__ = ["ShortcutsDialog"]


class ShortcutsDialog(QDialog):
    def __init__(self, viewport_bindings, menu_shortcuts, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Keyboard and mouse")
        self.resize(620, 560)
        rows = [(k, v) for k, v in viewport_bindings] + [(s, a) for a, s in menu_shortcuts if s]
        table = QTableWidget(len(rows), 2)
        table.setHorizontalHeaderLabels(["Binding", "Does"])
        for i, (k, v) in enumerate(rows):
            table.setItem(i, 0, QTableWidgetItem(k))
            table.setItem(i, 1, QTableWidgetItem(v))
        table.resizeColumnsToContents()
        table.horizontalHeader().setStretchLastSection(True)
        self.table = table
        lay = QVBoxLayout(self)
        lay.addWidget(table)
        bb = QDialogButtonBox(QDialogButtonBox.Close)
        bb.rejected.connect(self.reject)
        lay.addWidget(bb)
