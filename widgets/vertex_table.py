"""The vertex table of a ``Shape``: its ``glBegin`` block's vertices as rows, editable.

One row per vertex, in the order ``glVertex`` is called (the row number is the vertex index that
the triangulation and the provoking vertex refer to); its header is tinted with the vertex's
colour.  Twelve columns do not fit a narrow dock, so the table shows one group at a time
(``position``, ``colour``, ``normal``, ``uv``: ``glVertex``, ``glColor``, ``glNormal``,
``glTexCoord``), chosen above it; every column fits without scrolling sideways.

Every change is one call of ``editor.set_fields(node, {"vertices": ...})`` (one undo step): a
cell typed in, a row added (a copy of the current one, after it), removed, or moved up or down.
A cell that is not a number is refused with a one-line message and the table shows the node's
values again; nothing is half-applied.
"""

from __future__ import annotations

from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtGui import QBrush, QColor
from PySide6.QtWidgets import (
    QAbstractItemView,
    QComboBox,
    QHBoxLayout,
    QHeaderView,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from renderer.geometry.draw_modes import VERTEX_COLUMNS

__all__ = ["VertexTable", "GROUPS"]

# group -> (first column, last column + 1) of VERTEX_COLUMNS
GROUPS = {"position": (0, 3), "colour": (3, 7), "normal": (7, 10), "uv": (10, 12)}
DEFAULT_ROW = (0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0)


def _fmt(v: float) -> str:
    """Up to 6 significant digits, without a "-0" or a 1e-17 that is zero in all but name."""
    return f"{v:.6g}" if abs(v) >= 1e-9 else "0"


class VertexTable(QWidget):
    """Rows of a shape's vertices; add, remove, move up and down, edit cells (undoable)."""

    def __init__(self, node, editor, report, parent=None):
        super().__init__(parent)
        self.node, self.editor, self.report = node, editor, report
        lay = QVBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        lay.setSpacing(3)
        self.group = QComboBox()
        self.group.addItems(list(GROUPS))
        self.group.setToolTip("which values of each vertex the table shows: glVertex, glColor, "
                              "glNormal or glTexCoord")
        self.group.currentTextChanged.connect(lambda _t: self.refresh())
        lay.addWidget(self.group)
        self.table = QTableWidget()
        self.table.setSelectionBehavior(QAbstractItemView.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SingleSelection)
        self.table.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.Stretch)
        self.table.horizontalHeader().setMinimumSectionSize(30)
        self.table.verticalHeader().setDefaultSectionSize(22)
        self.table.setMinimumHeight(150)
        self.table.itemChanged.connect(self._cell_edited)
        self.table.currentCellChanged.connect(self._update_buttons)
        lay.addWidget(self.table)
        buttons = QHBoxLayout()
        buttons.setSpacing(3)
        self.add_button = self._button(buttons, "Add", "add a vertex after the current one (a copy of it)",
                                       self.add_row)
        self.remove_button = self._button(buttons, "Remove", "remove the current vertex", self.remove_row)
        self.up_button = self._button(buttons, "Up", "move the current vertex one place earlier",
                                      lambda: self.move_row(-1))
        self.down_button = self._button(buttons, "Down", "move the current vertex one place later",
                                        lambda: self.move_row(1))
        lay.addLayout(buttons)
        self.refresh()

    def _button(self, lay, text, tip, slot) -> QPushButton:
        b = QPushButton(text)
        b.setToolTip(tip)
        b.setMinimumWidth(20)
        b.clicked.connect(slot)
        lay.addWidget(b)
        return b

    # showing -------------------------------------------------------------------------------------
    def columns(self) -> tuple[int, int]:
        return GROUPS[self.group.currentText()]

    def refresh(self) -> None:
        """Show the node's vertices (signals blocked; the current row kept where it can be)."""
        rows = self.node.vertices
        lo, hi = self.columns()
        cur = self.table.currentRow()
        with QSignalBlocker(self.table):
            self.table.setColumnCount(hi - lo)
            self.table.setHorizontalHeaderLabels(list(VERTEX_COLUMNS[lo:hi]))
            self.table.setRowCount(len(rows))
            for r, row in enumerate(rows):
                for c in range(lo, hi):
                    item = self.table.item(r, c - lo)
                    if item is None:
                        item = QTableWidgetItem()
                        self.table.setItem(r, c - lo, item)
                    item.setText(_fmt(row[c]))
                    item.setTextAlignment(Qt.AlignRight | Qt.AlignVCenter)
                head = self.table.verticalHeaderItem(r) or QTableWidgetItem()
                head.setText(str(r))
                red, green, blue = (max(0, min(255, int(round(x * 255)))) for x in row[3:6])
                head.setBackground(QBrush(QColor(red, green, blue)))
                light = 0.3 * red + 0.59 * green + 0.11 * blue > 140
                head.setForeground(QBrush(QColor("black" if light else "white")))
                head.setToolTip(f"vertex {r}: colour {row[3]:.3g} {row[4]:.3g} {row[5]:.3g} {row[6]:.3g}")
                self.table.setVerticalHeaderItem(r, head)
            if rows:
                self.table.setCurrentCell(min(max(cur, 0), len(rows) - 1), 0)
        self._update_buttons()

    def _update_buttons(self, *_a) -> None:
        n = len(self.node.vertices)
        has = 0 <= self.table.currentRow() < n
        self.remove_button.setEnabled(has)
        self.up_button.setEnabled(has and self.table.currentRow() > 0)
        self.down_button.setEnabled(has and self.table.currentRow() < n - 1)

    # editing -------------------------------------------------------------------------------------
    def _set(self, rows, text: str, row: int | None = None) -> bool:
        try:
            self.editor.set_fields(self.node, {"vertices": tuple(rows)}, text)
        except ValueError as exc:
            self.report(" ".join(str(exc).split()))
            self.refresh()
            return False
        if row is not None and rows:
            self.table.setCurrentCell(max(0, min(row, len(rows) - 1)), 0)
        self.refresh()
        return True

    def _cell_edited(self, item: QTableWidgetItem) -> None:
        r, c = item.row(), item.column() + self.columns()[0]
        rows = list(self.node.vertices)
        if not 0 <= r < len(rows):
            return
        try:
            value = float(item.text().strip().replace(",", "."))
        except ValueError:
            self.report(f"Shape '{self.node.name}' vertex {r} {VERTEX_COLUMNS[c]}: "
                        f"{item.text()!r:.40} is not a number")
            self.refresh()
            return
        row = list(rows[r])
        row[c] = value
        rows[r] = tuple(row)
        self._set(rows, f"Set {self.node.name} vertex {r} {VERTEX_COLUMNS[c]}", r)

    def add_row(self) -> None:
        rows = list(self.node.vertices)
        r = self.table.currentRow()
        at = r + 1 if 0 <= r < len(rows) else len(rows)
        rows.insert(at, rows[at - 1] if rows and at > 0 else DEFAULT_ROW)
        self._set(rows, f"Add vertex {at} to {self.node.name}", at)

    def remove_row(self) -> None:
        rows = list(self.node.vertices)
        r = self.table.currentRow()
        if not 0 <= r < len(rows):
            return
        del rows[r]
        self._set(rows, f"Remove vertex {r} of {self.node.name}", r)

    def move_row(self, step: int) -> None:
        rows = list(self.node.vertices)
        r = self.table.currentRow()
        to = r + step
        if not (0 <= r < len(rows) and 0 <= to < len(rows)):
            return
        rows[r], rows[to] = rows[to], rows[r]
        self._set(rows, f"Move {self.node.name} vertex {r} to {to}", to)
