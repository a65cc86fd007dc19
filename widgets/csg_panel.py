"""The CSG node's inspector panel: the operation, what the result is (or why there is none),
a busy bar while a big result is evaluated in the background, the node's own material, and
"Export mesh..." (STL, OBJ or PLY).

Every edit goes through the editor (one undo step each: the operation is a field of the node).
The panel never evaluates: it shows the node's last result and state (``CSG.result``,
``error``, ``pending``), and refreshes when the scene changes or the scene's CSG host says an
evaluation started or ended.
"""

from __future__ import annotations

from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QFileDialog,
    QLabel,
    QProgressBar,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from renderer.scene.csg import EXPORT_SUFFIXES, export_mesh

from .inspector import FieldsPanel
from .panels.base import Panel, note_label
from .panels.geometry import MaterialPanel, _OwnEditor

__all__ = ["CSGPanel"]

_NOTES = {
    "union": "the solids of all the children together (A U B U ...)",
    "intersection": "what all the children have in common (A n B n ...)",
    "difference": "the first child minus all the others (A - B - ...)",
}


class CSGPanel(Panel):
    def __init__(self, node, editor, report, scene, view_state=None):
        super().__init__(node, editor, report, scene, view_state)
        order = ("name", "operation", "visible", "color")  # the operation first: it is what the node is
        self.fields = self.add(FieldsPanel(node, editor, report, fields=order))
        self.op_note = note_label()
        self.fields.form.insertRow(2, "", self.op_note)  # (under the operation)
        self.add(note_label("Each child is one operand (the solids under it, moved by the "
                            "transforms between); the operands are not drawn, only the result. "
                            "Hide an operand to leave it out."))
        self.info = QLabel()
        self.info.setWordWrap(True)
        self.info.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.add(self.info)
        self.busy = QProgressBar()
        self.busy.setRange(0, 0)  # (one call into manifold3d: no steps to count, a busy bar)
        self.busy.setTextVisible(False)
        self.busy.setMaximumHeight(10)
        self.add(self.busy)
        self.export_button = QPushButton("Export mesh...")
        self.export_button.setToolTip("write the result as STL, OBJ or PLY, in this node's coordinates")
        self.export_button.clicked.connect(self.export_dialog)
        self.add(self.export_button)
        self.own = QCheckBox("its own material")
        self.own.setToolTip("the material the result is drawn with (otherwise the one in scope)")
        self.own.toggled.connect(lambda on: self.guard(lambda: self.editor.set_own_material(node, on)))
        self.add(self.own)
        self.mat_box = QWidget()
        self.mat_lay = QVBoxLayout(self.mat_box)
        self.mat_lay.setContentsMargins(0, 0, 0, 0)
        self.add(self.mat_box)
        self._mat_panel = None
        host = getattr(scene, "csg_host", None)
        for sig in (getattr(host, "started", None), getattr(host, "finished", None)):
            if sig is not None:
                sig.connect(self._host_event)
        self.finish()

    def _host_event(self, node, *_a) -> None:
        if node is self.node:
            self.refresh()

    def refresh(self):
        super().refresh()
        n = self.node
        self.op_note.setText(_NOTES[n.operation])
        r = n.result
        if n.error:
            self.info.setText(f"<span style='color:#c00'>{_html(n.error)}</span>"
                              + ("<br>Showing the last result." if r is not None else ""))
        elif n.pending:
            self.info.setText("Evaluating in the background..."
                              + (" (the last result is shown meanwhile)" if r is not None else ""))
        elif r is None:
            self.info.setText("Not evaluated yet.")
        else:
            k = len([c for c in n.children if c.visible])
            self.info.setText(f"Result: {r.vertex_count:,} vertices, {r.triangle_count:,} triangles "
                              f"from {k} operand{'' if k == 1 else 's'}"
                              + (" (empty)" if r.triangle_count == 0 else ""))
        self.busy.setVisible(n.pending)
        self.export_button.setEnabled(r is not None and r.triangle_count > 0)
        with QSignalBlocker(self.own):
            self.own.setChecked(n.material is not None)
        self._mat_panel = self._own_material_panel()

    def _own_material_panel(self):
        panel, m = self._mat_panel, self.node.material
        if panel is not None and panel.node is m:
            panel.refresh()
            return panel
        if panel is not None:
            panel.setParent(None)
        if m is None:
            return None
        panel = MaterialPanel(m, _OwnEditor(self.editor, self.node, "material"), self.report, self.scene)
        self.mat_lay.addWidget(panel)
        return panel

    # export -------------------------------------------------------------------------------------
    def export_dialog(self) -> None:
        filters = ";;".join(f"{s[1:].upper()} (*{s})" for s in EXPORT_SUFFIXES)
        path, _ = QFileDialog.getSaveFileName(self, f"Export {self.node.name}", f"{self.node.name}.stl",
                                              filters)
        if path:
            self.export_to(path)

    def export_to(self, path: str) -> bool:
        """Write the result to ``path``; a problem is one line through ``report``."""
        r = self.node.result
        try:
            if r is None:
                raise ValueError(f"CSG '{self.node.name}' has no result to export")
            export_mesh(r, path, what=f"CSG '{self.node.name}'")
        except ValueError as exc:
            self.report(" ".join(str(exc).split()))
            return False
        self.report(f"Exported CSG '{self.node.name}' to {path} ({r.triangle_count:,} triangles)")
        return True


def _html(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
