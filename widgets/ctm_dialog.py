"""The CTM inspector (F1): the live successor of the course's Example 3c message box.

For the selected path it shows, as Example 3c uses its message box: the camera's projection as
the GL calls that build it and GL_PROJECTION_MATRIX; the node's own matrix M (its GL calls and
the decomposition of M itself: 3b's C reads 45 degrees about y), the composed model matrix C
from the root, and GL_MODELVIEW_MATRIX = V C, the running product with the view.  Each matrix is
printed in math order and in glGetFloatv's column-major float[16] order, side by side.  Then the
stack from the root (each level's GL calls and the running product), determinant, inverse and
the modelview's decomposition, the call sequence checked against the explicit matrices, the
extra projection calls against the course's remark on post- and pre-multiplying, the course
note where the path holds Example 3b's C, and one vertex walked from object to window
coordinates.  It refreshes whenever the scene or the view changes.
"""

from __future__ import annotations

import html

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont, QGuiApplication
from PySide6.QtWidgets import QDialog, QHBoxLayout, QLabel, QPushButton, QSpinBox, QTextBrowser, QVBoxLayout

from renderer.ctm import ctm_report, format_matrix
from renderer.math import glcalls

__all__ = ["CtmDialog"]


def _m(m) -> str:
    return f"<pre>{html.escape(format_matrix(m))}</pre>"


def _rows(rows) -> str:
    return "\n".join(" ".join(f"{x:8.4f}" for x in row) for row in rows)


def _both(m) -> str:
    """``m`` in math order and in glGetFloatv's float[16] order, side by side."""
    cm = glcalls.column_major(m)
    gl = [cm[i:i + 4] for i in range(0, 16, 4)]
    return ("<table cellspacing='0' cellpadding='2'><tr><td><i>math order (rows)</i></td><td></td>"
            "<td><i>glGetFloatv float[16], a column a line</i></td></tr><tr>"
            f"<td><pre>{html.escape(_rows(m))}</pre></td><td>&nbsp;&nbsp;</td>"
            f"<td><pre>{html.escape(_rows(gl))}</pre></td></tr></table>")


def _decomp(title, d) -> str:
    if not d:
        return f"<p><b>{html.escape(title)}</b>: not an invertible affine matrix</p>"
    return (f"<p><b>{html.escape(title)}</b><br>"
            + "<br>".join(f"&nbsp;&nbsp;{k}: {html.escape(str(v))}" for k, v in d.items()) + "</p>")


def _lines(lines) -> str:
    return "<p>" + "<br>".join(html.escape(x).replace("  ", "&nbsp;&nbsp;") for x in lines) + "</p>"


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
            projection_calls=self._projection_calls(),
        )
        self.report = r
        parts = [f"<h3>CTM at {html.escape(r.node_name)}</h3>"]
        if r.projection_calls:
            parts.append("<b>Projection</b>, as the GL calls that build it:<pre>"
                         + html.escape(";\n".join(r.projection_calls) + ";") + "</pre>")
            agree = r.projection_agreement is not None and r.projection_agreement < 1e-9
            parts.append(f"<p>replayed on a MatrixStack: {'agree' if agree else 'DIFFER'} with "
                         f"GL_PROJECTION_MATRIX (max difference {r.projection_agreement:.3g})</p>")
        parts += [
            "<b>GL_PROJECTION_MATRIX</b>",
            _both(r.projection),
            "<b>The node's own matrix M</b>: "
            f"<code>{html.escape('; '.join(r.local_calls) or 'none (identity)')}</code>",
            _both(r.local),
            _decomp("decomposition of M (the node's local matrix) = T R H S", r.local_decomposition),
            "<b>Composed model matrix C</b> (the local matrices from the root, without the view)",
            _both(r.composed),
            _decomp("decomposition of C", r.composed_decomposition),
            "<b>GL_MODELVIEW_MATRIX</b> = V C (the running product with the view, at this node)",
            _both(r.modelview),
        ]
        if r.note:
            parts.append("<div style='background:#fff6d5'>" + _lines(r.note) + "</div>")
        if r.claim:
            parts.append(_lines(r.claim))
        parts.append("<p><b>Matrix stack from the root</b> (push, multiply; running product):</p>")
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
        parts.append(_decomp("decomposition of the modelview V C = T R H S", r.decomposition))
        label = f"vertex {r.vertex_index}" if r.vertex_index is not None else "the node's origin"
        parts.append(
            f"<b>Vertex walk</b> ({label})<pre>"
            + html.escape("\n".join(f"{name:<7} {' '.join(f'{x:10.4f}' for x in v)}" for name, v in r.walk))
            + "</pre>"
        )
        self.view.setHtml("".join(parts))

    def _projection_calls(self):
        """The GL calls that build the viewport's projection: the scene camera looked through,
        or the view camera (with near and far as fitted)."""
        vp = self.viewport
        aspect = max(vp.width(), 1) / max(vp.height(), 1)
        cam = getattr(vp, "look_through", None)
        try:
            if cam is not None and vp.scene is not None and cam in vp.scene:
                return cam.projection_calls(cam.aspect or aspect)
            return vp.camera.projection_calls(aspect, vp.clip_bounds())
        except (ValueError, AttributeError):
            return None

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
