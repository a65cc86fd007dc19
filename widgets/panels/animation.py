"""Inspector panels of the animation nodes: a Spin's rate and axis, a Keyframes node's keys.

``SpinPanel`` is the node's fields plus what theta is now.  ``KeyframesPanel`` lists the keys
(time, interpolation, pose) in a table, and edits the selected key below it: its time, pose and
interpolation.  "Add key at t" inserts a key at the scene's clock time holding the pose shown
there now; "Remove" deletes the selected key; "Go to key" moves the clock to it.  Every change is
one ``editor.set_fields(node, {"keys": ...})`` call, so one undo step; a refused value (two keys
at one time, a zero scale) is reported in one line and nothing changes.
"""

from __future__ import annotations

from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtWidgets import (
    QAbstractItemView,
    QFormLayout,
    QHBoxLayout,
    QHeaderView,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QWidget,
)

from renderer.scene.fields import vec
from renderer.scene.keys import INTERPOLATIONS

from ..controls import ChoiceEdit, NumberEdit, VecEdit
from ..inspector import FieldsPanel, compact_form
from ..ranges import range_for
from .base import Panel, note_label

__all__ = ["SpinPanel", "KeyframesPanel"]


class SpinPanel(Panel):
    def __init__(self, *a):
        super().__init__(*a)
        self.add(FieldsPanel(self.node, self.editor, self.report))
        self.now = self.add(note_label(), "Now")
        self.now.refresh = self._now
        self.parts.append(self.now)
        self.finish()

    def _now(self) -> None:
        t = self.scene.time if self.scene is not None else 0.0
        sp = self.node
        # (the time as shown is the time computed with: 2.25 s, not 2.2483 s shown as 2.25)
        t = round(t, 2)
        self.now.setText(f"theta = phase + rate \u00d7 t = {sp.phase:g} + {sp.rate:g} \u00d7 {t:.2f} "
                         f"= {sp.angle_at(t):.1f}\u00b0 about ({', '.join(f'{x:g}' for x in sp.axis)})")


def _fmt(v) -> str:
    return ", ".join(f"{x:g}" for x in v)


class KeyframesPanel(Panel):
    def __init__(self, *a):
        super().__init__(*a)
        self.add(FieldsPanel(self.node, self.editor, self.report, skip=("keys",)))
        box = QWidget()
        lay = compact_form(box)
        self.table = QTableWidget(0, 3)
        self.table.setHorizontalHeaderLabels(["time (s)", "interp.", "translation | rotation | scale"])
        self.table.verticalHeader().setVisible(False)
        self.table.setSelectionBehavior(QAbstractItemView.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SingleSelection)
        self.table.setEditTriggers(QAbstractItemView.NoEditTriggers)
        self.table.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.table.setTextElideMode(Qt.ElideRight)
        hdr = self.table.horizontalHeader()
        hdr.setSectionResizeMode(0, QHeaderView.ResizeToContents)
        hdr.setSectionResizeMode(1, QHeaderView.ResizeToContents)
        hdr.setSectionResizeMode(2, QHeaderView.Stretch)
        self.table.setMinimumHeight(120)
        self.table.itemSelectionChanged.connect(self._show_key)
        self.table.cellDoubleClicked.connect(lambda *_: self.go_to_key())  # (as the button)
        lay.addRow(self.table)
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        self.add_button = QPushButton("Add key")
        self.add_button.setToolTip("a key at the clock's time, holding the pose there now")
        self.add_button.clicked.connect(self.add_key)
        self.remove_button = QPushButton("Remove")
        self.remove_button.clicked.connect(self.remove_key)
        self.goto_button = QPushButton("Go to key")
        self.goto_button.setToolTip("move the animation clock to the selected key's time")
        self.goto_button.clicked.connect(self.go_to_key)
        for b in (self.add_button, self.remove_button, self.goto_button):
            h.addWidget(b)
        lay.addRow(row)
        self.time = NumberEdit(rng=range_for(None, -1e6, 1e6))
        self.translation = VecEdit(3, rng=range_for("translation"))
        self.rotation = VecEdit(3, rng=range_for("rotation"))
        self.scale = VecEdit(3, rng=range_for("scale"))
        self.interpolation = ChoiceEdit(INTERPOLATIONS)
        self.interpolation.setToolTip("from this key to the next: linear, step (hold), smooth (ease)")
        self.rotation.setToolTip("Euler degrees, x then y then z; keys interpolate by slerp")
        for name, ctl in (("time", self.time), ("translation", self.translation),
                          ("rotation", self.rotation), ("scale", self.scale),
                          ("interpolation", self.interpolation)):
            ctl.edited.connect(lambda v, k, n=name: self._edit_key(n, v, k))
            lay.addRow(name if name != "interpolation" else "interp.", ctl)
        lay.setRowWrapPolicy(QFormLayout.WrapLongRows)
        self.key_editor = box
        self.add(box, "Keys", "Each key is a pose at a time; the pose in between is interpolated "
                              "(rotation by slerp). Edits are undoable.")
        self.finish()

    # the keys ----------------------------------------------------------------------------------
    def selected(self) -> int | None:
        rows = self.table.selectionModel().selectedRows()
        return rows[0].row() if rows else None

    def _select(self, i: int | None) -> None:
        if i is not None and 0 <= i < self.table.rowCount():
            self.table.selectRow(i)
        self._show_key()

    def refresh(self) -> None:
        super().refresh()
        keys = self.node.keys
        t = self.scene.time if self.scene is not None else 0.0
        self.add_button.setText(f"Add key at {t:.2f} s")
        if getattr(self, "_shown", None) == keys:
            return  # (a frame of the clock: the keys are the same)
        self._shown = keys
        keep = self.selected()
        with QSignalBlocker(self.table):
            self.table.setRowCount(len(keys))
            for i, k in enumerate(keys):
                pose = f"{_fmt(k.translation)} | {_fmt(k.rotation)} | {_fmt(k.scale)}"
                for c, text in enumerate((f"{k.time:g}", k.interpolation, pose)):
                    item = QTableWidgetItem(text)
                    item.setToolTip(f"t = {k.time:g} s: translation ({_fmt(k.translation)}), "
                                    f"rotation ({_fmt(k.rotation)}), scale ({_fmt(k.scale)}), "
                                    f"{k.interpolation}")
                    self.table.setItem(i, c, item)
        self._select(min(keep, len(keys) - 1) if keep is not None else (0 if keys else None))

    def _show_key(self) -> None:
        i = self.selected()
        has = i is not None and i < len(self.node.keys)
        for w in (self.time, self.translation, self.rotation, self.scale, self.interpolation,
                  self.remove_button, self.goto_button):
            w.setEnabled(has)
        if has:
            k = self.node.keys[i]
            self.time.set_value(k.time)
            self.translation.set_value(k.translation)
            self.rotation.set_value(k.rotation)
            self.scale.set_value(k.scale)
            self.interpolation.set_value(k.interpolation)

    def _set_keys(self, keys, text: str, merge=None, select_time=None) -> None:
        try:
            self.editor.set_fields(self.node, {"keys": keys}, text, merge=merge)
        except ValueError as exc:
            self.report(str(exc))
            self._shown = None
            self.refresh()
            return
        if select_time is not None:
            times = [k.time for k in self.node.keys]
            if select_time in times:
                self._select(times.index(select_time))

    def add_key(self) -> None:
        t = self.scene.time if self.scene is not None else 0.0
        try:
            keys = self.node.with_key(t)
        except ValueError as exc:
            self.report(str(exc))
            return
        self._set_keys(keys, f"Add key at {t:g} s to {self.node.name}", select_time=t)

    def remove_key(self) -> None:
        i = self.selected()
        if i is None:
            return
        t = self.node.keys[i].time
        self._set_keys(self.node.without_key(i), f"Remove key at {t:g} s from {self.node.name}")

    def go_to_key(self) -> None:
        i = self.selected()
        if i is not None and self.scene is not None:
            self.scene.seek(self.node.keys[i].time)  # the clock reads the scene's time
            self.refresh()

    def _edit_key(self, name: str, value, merge) -> None:
        i = self.selected()
        if i is None:
            return
        k = self.node.keys[i]
        if name in ("translation", "rotation", "scale"):
            value = vec(3)(value, f"key {i} {name}")
        new = k._replace(**{name: value})
        keys = self.node.keys[:i] + (new,) + self.node.keys[i + 1:]
        self._set_keys(keys, f"Set {self.node.name} key {i} {name}", merge=merge,
                       select_time=new.time)
