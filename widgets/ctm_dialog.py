"""The CTM inspector (F1): the live successor of the course's Example 3c message box.

For the selected path it shows GL_PROJECTION_MATRIX and GL_MODELVIEW_MATRIX at that node, the
stack from the root (each level's GL calls and the running product), determinant, inverse and
decomposition, the call sequence checked against the explicit matrices, and one vertex walked
from object to window coordinates.  It refreshes whenever the scene or the view changes.
"""

from __future__ import annotations

import html

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont, QGuiApplication
from PySide6.QtWidgets import QDialog, QHBoxLayout, QLabel, QPushButton, QSpinBox, QTextBrowser, QVBoxLayout

from renderer.ctm import ctm_report, format_matrix

__all__ = ["CtmDialog"]


def _m(m) -> str:
    return f"<pre>{html.escape(format_matrix(m))}</pre>"


class CtmDialog(QDialog):
    def fit_into(self, avail) -> None:
        """Shrink to ``avail`` (a screen's free area, less room for a title bar) and move in."""
        w, h = min(self.width(), avail.width() - 20), min(self.height(), avail.height() - 60)
        if (w, h) != (self.width(), self.height()):
            self.resize(w, h)
        x = min(max(self.x(), avail.x()), avail.x() + avail.width() - w)
        y = min(max(self.y(), avail.y()), avail.y() + avail.height() - h - 40)
        if (x, y) != (self.x(), self.y()):
            self.move(x, y)

    def __init__(self, viewport, selection, parent=None):
        super().__init__(parent)
        self.setWindowTitle("CTM inspector")
        self.resize(640, 720)  # fitted to the screen when shown (showEvent)
        self.viewport, self.selection = viewport, selection
        lay = QVBoxLayout(self)
        row = QHBoxLayout()
        row.addWidget(QLabel("vertex"))
        self.vertex = QSpinBox()
        self.vertex.setRange(0, 10_000_000)
        self.vertex.valueChanged.connect(self.refresh)
        row.addWidget(self.vertex)
        row.addStretch(1)
        self.copy = QPushButton("Copy as text")
        self.copy.clicked.connect(self.copy_text)
        row.addWidget(self.copy)
        lay.addLayout(row)
        self.view = QTextBrowser()
        f = QFont("monospace")
        f.setStyleHint(QFont.TypeWriter)
        self.view.setFont(f)
        lay.addWidget(self.view, 1)
        self.report = None
        selection.changed.connect(self.refresh)
        viewport.view_changed.connect(self.refresh)
        viewport.frame_done.connect(lambda _s: self.refresh() if self.isVisible() else None)

    def _path(self):
        scene = self.viewport.scene
        p = self.selection.current
        if scene is None:
            return None
        ids = p if p else (scene.root.id,)
        try:
            return tuple(scene.find(i) for i in ids)
        except ValueError:
            return (scene.root,)

    def refresh(self, *_):
        if not self.isVisible():
            return
        path = self._path()
        if path is None:
            self.view.setHtml("<p>No scene.</p>")
            return
        view, proj = self.viewport.view_projection()
        r = ctm_report(
            self.viewport.scene,
            path,
            view,
            proj,
            (self.viewport.width(), self.viewport.height()),
            self.vertex.value(),
        )
        self.report = r
        parts = [
            f"<h3>CTM at {html.escape(r.node_name)}</h3>",
            "<b>GL_PROJECTION_MATRIX</b>",
            _m(r.projection),
            "<b>GL_MODELVIEW_MATRIX</b> (at this node)",
            _m(r.modelview),
            "<p><b>Matrix stack from the root</b> (push, multiply; running product):</p>",
        ]
        for lv in r.levels:
            parts.append(
                f"<p><i>{html.escape(lv.kind)} '{html.escape(lv.name)}'</i>: "
                f"<code>{html.escape('; '.join(lv.calls))}</code></p>"
            )
            parts.append(_m(lv.running))
        ok = "agree" if r.agreement < 1e-9 else "DIFFER"
        parts.append(
            f"<p><b>Call sequence vs explicit matrices</b>: {ok} (max difference {r.agreement:.3g})</p>"
        )
        parts.append(f"<p><b>determinant</b> {r.determinant:.6g}</p>")
        if r.inverse is not None:
            parts += ["<b>inverse</b>", _m(r.inverse)]
        else:
            parts.append("<p>singular: no inverse</p>")
        if r.decomposition:
            parts.append(
                "<b>decomposition</b> M = T R H S<ul>"
                + "".join(f"<li>{k}: {html.escape(str(v))}</li>" for k, v in r.decomposition.items())
                + "</ul>"
            )
        label = f"vertex {r.vertex_index}" if r.vertex_index is not None else "the node's origin"
        parts.append(
            f"<b>Vertex walk</b> ({label})<pre>"
            + html.escape("\n".join(f"{name:<7} {' '.join(f'{x:10.4f}' for x in v)}" for name, v in r.walk))
            + "</pre>"
        )
        self.view.setHtml("".join(parts))

    def showEvent(self, e):
        super().showEvent(e)
        # fit the screen it opens on (a 1024x700 screen is shorter than the 720 px it wants)
        screen = self.screen() or (self.parentWidget().screen() if self.parentWidget() else None)
        if screen is not None:
            self.fit_into(screen.availableGeometry())
        self.refresh()

    def copy_text(self):
        if self.report is not None:
            QGuiApplication.clipboard().setText(self.report.text())

    def keyPressEvent(self, e):
        if e.key() == Qt.Key_F1:
            self.hide()
        else:
            super().keyPressEvent(e)
