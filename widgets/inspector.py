"""The inspector: one panel for the selected node, built from its fields, edits via the editor.

``FieldsPanel`` makes a row per field of the node's class, with the control its validator asks
for (``controls.control_for``), and refreshes from the scene's ``changed`` events.  Specialised
panels (``panels``) add what fields cannot say: a Transform's matrices, a Geometry's primitive
parameters, presets, plots, "look through this camera".
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QFormLayout, QLabel, QScrollArea, QVBoxLayout, QWidget

from renderer.scene import fields_of

from .controls import control_for

__all__ = ["Inspector", "FieldsPanel", "compact_form"]


# shorter row labels where the field name is long (the dock is narrow)
LABELS = {
    "constant_attenuation": "atten. constant",
    "linear_attenuation": "atten. linear",
    "quadratic_attenuation": "atten. quadratic",
}


STATE_KINDS = ("texture", "material", "render_state")  # nodes that apply to their subtree


def _subtree_visible(ctl, node) -> None:
    """Say on a state node's "visible" check box that it hides the whole subtree (the
    geometry the state applies to vanishes too), not only the state."""
    ctl.check.setText("draws its subtree")
    tip = (f"unchecked, nothing below this {node.kind.replace('_', ' ')} is drawn: the "
           "geometry it applies to disappears too")
    if node.kind == "texture":
        tip += "; to draw the geometry untextured, uncheck enabled instead"
    ctl.setToolTip(tip)


class FieldsPanel(QWidget):
    """Rows of controls for ``fields`` of ``node``; each edit goes to ``editor.set_fields``."""

    def __init__(self, node, editor, report, fields=None, skip=(), parent=None):
        super().__init__(parent)
        self.node, self.editor, self.report = node, editor, report
        self.form = compact_form(self)
        self.controls = {}
        all_fields = fields_of(type(node))
        for name in fields or all_fields:
            if name in skip:
                continue
            ctl = control_for(all_fields[name].check, name=name)
            ctl.edited.connect(lambda v, k, n=name: self._edited(n, v, k))
            self.form.addRow(LABELS.get(name, name.replace("_", " ")), ctl)
            doc = getattr(all_fields[name], "__doc__", "") or ""
            if doc and not doc.startswith("Validated"):
                ctl.setToolTip(doc)
            if name == "visible" and getattr(node, "kind", None) in STATE_KINDS:
                _subtree_visible(ctl, node)
            self.controls[name] = ctl
        self.refresh()

    def _edited(self, name, value, key):
        if name == "visible" and isinstance(value, bool):  # worded as the tree's check box
            text = f"{'Show' if value else 'Hide'} {self.node.name}"
        else:
            text = f"Set {self.node.name} {name.replace('_', ' ')}"
        try:
            self.editor.set_fields(self.node, {name: value}, text, merge=key)
        except ValueError as exc:
            self.report(str(exc))
            self.refresh()

    def refresh(self):
        for name, ctl in self.controls.items():
            ctl.set_value(getattr(self.node, name))

    def show_rows(self, names, visible: bool) -> None:
        """Show or hide the rows of ``names`` (fields that do not apply, e.g. a directional
        light's attenuation)."""
        for name in names:
            if name in self.controls:
                self.form.setRowVisible(self.controls[name], visible)


def _is_csg(node) -> bool:
    from renderer.scene import CSG

    return isinstance(node, CSG)


def compact_form(widget) -> QFormLayout:
    """A form that fits a narrow dock: fields grow, and a row whose field does not fit beside
    its label wraps below it (so the panel reflows instead of scrolling sideways)."""
    form = QFormLayout(widget)
    form.setContentsMargins(4, 4, 4, 4)
    form.setHorizontalSpacing(6)
    form.setVerticalSpacing(3)
    form.setRowWrapPolicy(QFormLayout.WrapLongRows)
    form.setFieldGrowthPolicy(QFormLayout.AllNonFixedFieldsGrow)
    form.setLabelAlignment(Qt.AlignRight | Qt.AlignVCenter)
    return form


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
        self._watched = None  # the viewport whose frames re-check the View-menu overrides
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

    def _view_state(self) -> dict:
        """What the app gave (``view_state``), plus the viewport's View-menu overrides: the app
        may pass ``view_state["overrides"]`` (a dict or a callable); otherwise the inspector
        reads them from the window's viewport, and re-checks them after every frame."""
        vs = dict(self.view_state or {})
        vs.setdefault("overrides", self._viewport_overrides)
        return vs

    def _viewport(self):
        from .viewport import Viewport

        win = self.window()
        vp = win.findChild(Viewport) if win is not None and win is not self else None
        if vp is not None and vp is not self._watched:
            self._watched = vp
            vp.frame_done.connect(self._frame_done)
        return vp

    def _viewport_overrides(self) -> dict:
        vp = self._viewport()
        return dict(getattr(vp, "overrides", {}) or {})

    def _frame_done(self, *_a) -> None:
        refresh = getattr(self.panel, "refresh_overrides", None)
        if refresh is not None:
            refresh()

    def show_node(self, node) -> None:
        from .panels import panel_for

        self.node = node
        if node is None and self.scene is None:
            self._show_empty()
            return
        if _is_csg(node):  # (a CSG node is drawn as a geometry, but has its own panel)
            from .csg_panel import CSGPanel

            self.panel = CSGPanel(node, self.editor, self.report, self.scene, self._view_state())
        elif getattr(node, "file_kind", None) == "shape":  # a glBegin(mode) block: its vertex table
            from .shape_panel import ShapePanel

            self.panel = ShapePanel(node, self.editor, self.report, self.scene, self._view_state())
        else:
            self.panel = panel_for(node, self.editor, self.report, self.scene, self._view_state())
        self.setWidget(self.panel)

    def _on_event(self, ev) -> None:
        if self.panel is None:
            return
        if ev.kind == "removed" and self.node is not None and self.node not in self.scene:
            self.show_node(None)
            return
        if ev.kind in ("changed", "matrices", "inserted", "removed"):
            self.panel.refresh()
