"""The "Course programs" dock: what the course's console programs print, and Example 4's
traversal printout for the open scene.

The program menu offers Examples 2, 3, 3a and 4 (``renderer.course_programs``: their output in
a fixed-width box, the notes below it) and "Traversal of this scene", which lists the document's
nodes depth first (pre- or post-order) or breadth first (``renderer.traversal_print``), as a
numbered tree or in Example 4's own words, and follows the scene as it is edited (refreshed
once after a burst of changes).  The output wraps at the panel's width: no sideways scrolling.
Read-only: nothing here edits the scene.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QFontDatabase
from PySide6.QtWidgets import QComboBox, QFormLayout, QLabel, QPlainTextEdit, QVBoxLayout, QWidget

from renderer.course_programs import PROGRAMS, run
from renderer.traversal_print import ORDERS, traversal_lines

__all__ = ["CoursePanel", "TRAVERSAL"]

TRAVERSAL = "traversal"
_TITLES = {"2": "Example 2: the Vec3 class", "3": "Example 3: the Matrix class",
           "3a": "Example 3a: P' = T P", "4": "Example 4: the dummy graph's update",
           TRAVERSAL: "Traversal of this scene"}


class CoursePanel(QWidget):
    """Pick a program (or the scene's traversal); its output and notes are shown below."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.scene = None
        self._unsub = None
        self.program = QComboBox()
        for key in (*PROGRAMS, TRAVERSAL):
            self.program.addItem(_TITLES[key], key)
        self.order = QComboBox()
        for key, text in ORDERS.items():
            self.order.addItem(key, key)
            self.order.setItemData(self.order.count() - 1, text, Qt.ToolTipRole)
        self.style_ = QComboBox()
        self.style_.addItem("numbered tree", "tree")
        self.style_.addItem("Updating NAME scene object", "course")
        form = QFormLayout()
        form.setFieldGrowthPolicy(QFormLayout.AllNonFixedFieldsGrow)
        form.addRow("Program", self.program)
        form.addRow("Order", self.order)
        form.addRow("Print as", self.style_)
        for w in (self.program, self.order, self.style_):
            w.setSizeAdjustPolicy(QComboBox.AdjustToMinimumContentsLengthWithIcon)
            w.setMinimumContentsLength(8)
        self.output = QPlainTextEdit(readOnly=True)
        self.output.setObjectName("course-output")
        self.output.setFont(QFontDatabase.systemFont(QFontDatabase.FixedFont))
        self.output.setLineWrapMode(QPlainTextEdit.WidgetWidth)
        self.output.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.output.setTabStopDistance(4 * self.output.fontMetrics().horizontalAdvance(" "))
        self.notes = QLabel(wordWrap=True)
        self.notes.setObjectName("course-notes")
        self.notes.setTextInteractionFlags(Qt.TextSelectableByMouse)
        lay = QVBoxLayout(self)
        lay.addLayout(form)
        lay.addWidget(self.output, 1)
        lay.addWidget(self.notes)
        self._timer = QTimer(self, singleShot=True, interval=150)
        self._timer.timeout.connect(self.refresh)
        for w in (self.program, self.order, self.style_):
            w.currentIndexChanged.connect(self.refresh)
        self.refresh()

    def follow(self, document) -> None:
        """Traverse ``document``'s scene, and the next one whenever it is replaced (an object
        with ``scene`` and a ``scene_replaced`` signal)."""
        self._document = document
        document.scene_replaced.connect(self._replaced)
        self.set_scene(document.scene)

    def _replaced(self) -> None:
        self.set_scene(self._document.scene)

    def set_scene(self, scene) -> None:
        """Traverse ``scene`` from now on (and follow its edits)."""
        if self._unsub:
            self._unsub()
        self.scene = scene
        self._unsub = scene.subscribe(self._scene_event) if scene is not None else None
        self.refresh()

    def _scene_event(self, ev) -> None:
        if self.current == TRAVERSAL and ev.kind in ("inserted", "removed", "changed"):
            self._timer.start()

    @property
    def current(self) -> str:
        return self.program.currentData()

    def show_program(self, key: str) -> None:
        """Select ``key`` (2, 3, 3a, 4 or ``TRAVERSAL``)."""
        self.program.setCurrentIndex(self.program.findData(key))

    def refresh(self) -> None:
        key = self.current
        traversal = key == TRAVERSAL
        self.order.setEnabled(traversal)
        self.style_.setEnabled(traversal)
        if traversal:
            if self.scene is None:
                lines, notes = [], ["No scene is open."]
            else:
                order = self.order.currentData()
                lines = traversal_lines(self.scene, order, self.style_.currentData())
                notes = [f"{order}: {ORDERS[order]}; a node under two parents is visited once per "
                         "path, as drawing visits it."]
        else:
            prog = run(key)
            lines, notes = list(prog.output), [f"Course {prog.section}.", *prog.notes]
        self.output.setPlainText("\n".join(lines))
        self.notes.setText("\n".join(f"• {n}" for n in notes))
