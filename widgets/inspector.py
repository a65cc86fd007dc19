"""The inspector: one panel for the selected node, built from its fields, edits via the editor.

``FieldsPanel`` makes a row per field of the node's class, with the control its validator asks
for (``controls.control_for``), and refreshes from the scene's ``changed`` events.  Specialised
panels (``panels``) add what fields cannot say: a Transform's matrices, a Geometry's primitive
parameters, presets, plots, "look through this camera".
"""

from __future__ import annotations

from PySide6.QtWidgets import QFormLayout, QLabel, QScrollArea, QVBoxLayout, QWidget

from renderer.scene import fields_of

from .controls import control_for

__all__ = ["Inspector", "FieldsPanel"]


class FieldsPanel(QWidget):
    """Rows of controls for ``fields`` of ``node``; each edit goes to ``editor.set_fields``."""

    def __init__(self, node, editor, report, fields=None, skip=(), parent=None):
        super().__init__(parent)
        self.node, self.editor, self.report = node, editor, report
        self.form = QFormLayout(self)
        self.form.setContentsMargins(4, 4, 4, 4)
        self.controls = {}
        all_fields = fields_of(type(node))
        for name in fields or all_fields:
            if name in skip:
                continue
            ctl = control_for(all_fields[name].check)
            ctl.edited.connect(lambda v, k, n=name: self._edited(n, v, k))
            self.form.addRow(name.replace("_", " "), ctl)
            self.controls[name] = ctl
        self.refresh()

    def _edited(self, name, value, key):
        try:
            self.editor.set_fields(
                self.node, {name: value}, f"Set {self.node.name} {name.replace('_', ' ')}", merge=key
            )
        except ValueError as exc:
            self.report(str(exc))
            self.refresh()

    def refresh(self):
        for name, ctl in self.controls.items():
            ctl.set_value(getattr(self.node, name))


class Inspector(QScrollArea):
    """Shows the panel of the current node; rebuilt when the selection changes."""

    def __init__(self, editor, report, parent=None):
        super().__init__(parent)
        self.editor, self.report = editor, report
        self.setWidgetResizable(True)
        self.setMinimumWidth(260)
        self.scene = None
        self.node = None
        self.panel = None
        self._unsub = None
        self.view_state = None  # set by the app: callbacks the Camera panel needs
        self._show_empty()

    def sizeHint(self):
        from PySide6.QtCore import QSize

        return QSize(340, 600)  # panels scroll; they never push the viewport aside

    def set_scene(self, scene) -> None:
        if self._unsub:
            self._unsub()
        self.scene = scene
        self._unsub = scene.subscribe(self._on_event) if scene is not None else None
        self.show_node(None)

    def _show_empty(self):
        w = QWidget()
        lay = QVBoxLayout(w)
        lab = QLabel("Select a node in the tree or the viewport to edit it.")
        lab.setWordWrap(True)
        lay.addWidget(lab)
        lay.addStretch(1)
        self.setWidget(w)
        self.panel = None

    def show_node(self, node) -> None:
        from .panels import panel_for

        self.node = node
        if node is None:
            if self.scene is not None:
                self.panel = panel_for(None, self.editor, self.report, self.scene, self.view_state)
                self.setWidget(self.panel)
            else:
                self._show_empty()
            return
        self.panel = panel_for(node, self.editor, self.report, self.scene, self.view_state)
        self.setWidget(self.panel)

    def _on_event(self, ev) -> None:
        if self.panel is None:
            return
        if ev.kind == "removed" and self.node is not None and self.node not in self.scene:
            self.show_node(None)
            return
        if ev.kind in ("changed", "matrices", "inserted", "removed"):
            self.panel.refresh()
