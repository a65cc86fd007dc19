"""Specialised inspector panels, one per node kind, and the scene settings panel."""

from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from renderer.geometry import PRIMITIVES
from renderer.scene import MATERIAL_PRESETS, STATE_FIELDS, Light, fields_of
from renderer.scene.state import STATE_DEFAULTS

from .controls import BoolEdit, ChoiceEdit, IntEdit, MatrixEdit, NumberEdit, control_for
from .inspector import FieldsPanel
from .plots import AttenuationPlot, SpotPlot

__all__ = ["panel_for"]


class _Panel(QWidget):
    def __init__(self, node, editor, report, scene, view_state=None):
        super().__init__()
        self.node, self.editor, self.report, self.scene, self.view_state = (
            node,
            editor,
            report,
            scene,
            view_state,
        )
        self.lay = QVBoxLayout(self)
        self.lay.setContentsMargins(2, 2, 2, 2)
        title = QLabel(
            f"<b>{type(node).__name__ if node is not None else 'Scene'}</b>"
            + (f" &nbsp; <span style='color:gray'>{node.id}</span>" if node is not None else "")
        )
        self.lay.addWidget(title)
        self.parts: list = []

    def add(self, widget, title=None):
        if title:
            box = QGroupBox(title)
            v = QVBoxLayout(box)
            v.setContentsMargins(4, 8, 4, 4)
            v.addWidget(widget)
            self.lay.addWidget(box)
        else:
            self.lay.addWidget(widget)
        if hasattr(widget, "refresh"):
            self.parts.append(widget)
        return widget

    def finish(self):
        self.lay.addStretch(1)
        self.refresh()

    def refresh(self):
        for p in self.parts:
            p.refresh()

    def guard(self, fn):
        try:
            fn()
        except ValueError as exc:
            self.report(str(exc))
            self.refresh()


class TransformPanel(_Panel):
    def __init__(self, *a):
        super().__init__(*a)
        t = self.node
        self.add(FieldsPanel(t, self.editor, self.report, fields=("name", "visible")))
        comp = QWidget()
        form = QFormLayout(comp)
        self.mode = ChoiceEdit(("components", "matrix"))
        self.mode.edited.connect(
            lambda v, k: self.guard(lambda: self.editor.set_fields(t, {"mode": v}, "Mode"))
        )
        form.addRow("mode", self.mode)
        self.ctl = {}
        fl = fields_of(type(t))
        for name in ("translation", "rotation", "rotation_order", "scale", "shear", "order"):
            c = control_for(fl[name].check)
            c.edited.connect(
                lambda v, k, n=name: self.guard(lambda: self.editor.set_components(t, {n: v}, merge=k))
            )
            label = {
                "rotation": "rotation (Euler, degrees)",
                "shear": "shear (xy, xz, yz)",
                "order": "order (left to right)",
            }.get(name, name.replace("_", " "))
            form.addRow(label, c)
            self.ctl[name] = c
        self.add(comp, "Components: M = product of the order's factors")
        self.raw = MatrixEdit(editable=True)
        self.raw.edited.connect(
            lambda v, k: self.guard(lambda: self.editor.set_matrix(t, np.array(v), merge=k))
        )
        self.add(self.raw, "Local matrix (editable, M[row][col])")
        self.world = MatrixEdit(editable=False)
        self.add(self.world, "World matrix (first path; read-only)")
        self.finish()

    def refresh(self):
        super().refresh()
        t = self.node
        self.mode.set_value(t.mode)
        for n, c in self.ctl.items():
            c.set_value(getattr(t, n))
            c.setEnabled(t.mode == "components")
        self.raw.set_value(t.matrix)
        if t in self.scene:
            self.world.set_value(self.scene.world_matrix(t))


class GeometryPanel(_Panel):
    def __init__(self, *a):
        super().__init__(*a)
        g = self.node
        self.add(FieldsPanel(g, self.editor, self.report))
        self.info = QLabel()
        self.add(self.info)
        if g.primitive is not None:
            box = QWidget()
            form = QFormLayout(box)
            self.params = {}
            for name, (default, _check) in PRIMITIVES[g.primitive][1].items():
                c = IntEdit(1, 4096) if isinstance(default, int) else NumberEdit(1e-6, 1e6)
                if name == "step":
                    c = NumberEdit(0.5, 80.0)
                c.edited.connect(
                    lambda v, k, n=name: self.guard(lambda: self.editor.set_params(g, {n: v}, merge=k))
                )
                form.addRow(name, c)
                self.params[name] = c
            self.add(box, f"Primitive: {g.primitive}")
        else:
            self.params = {}
        self.own = QCheckBox("its own material (the course's getMaterial())")
        self.own.toggled.connect(lambda on: self.guard(lambda: self.editor.set_own_material(g, on)))
        self.add(self.own)
        self.mat_box = QWidget()
        self.mat_lay = QVBoxLayout(self.mat_box)
        self.mat_lay.setContentsMargins(0, 0, 0, 0)
        self.add(self.mat_box)
        self._mat_panel = None
        self.finish()

    def refresh(self):
        super().refresh()
        g = self.node
        m = g.mesh
        self.info.setText(
            f"{m.vertex_count:,} vertices, {m.triangle_count:,} triangles"
            + (f"; from {g.source}" if g.source else "")
        )
        for n, c in self.params.items():
            c.set_value(g.params[n])
        self.own.blockSignals(True)
        self.own.setChecked(g.material is not None)
        self.own.blockSignals(False)
        if (self._mat_panel is None) != (g.material is None) or (
            self._mat_panel is not None and self._mat_panel.node is not g.material
        ):
            if self._mat_panel is not None:
                self._mat_panel.setParent(None)
                self._mat_panel = None
            if g.material is not None:
                self._mat_panel = MaterialPanel(
                    g.material, _OwnMaterialEditor(self.editor, g), self.report, self.scene
                )
                self.mat_lay.addWidget(self._mat_panel)
        elif self._mat_panel is not None:
            self._mat_panel.refresh()


class _OwnMaterialEditor:
    """Edits of a geometry's own material are edits of the geometry (one undo snapshot)."""

    def __init__(self, editor, geometry):
        self.editor, self.geometry = editor, geometry

    def set_fields(self, node, values, text="", merge=None):
        self.editor.edit(
            self.geometry,
            lambda g: g.material.set_fields(**values),
            text or f"Edit {self.geometry.name} material",
            merge,
        )

    def edit(self, node, change, text, merge=None):
        self.editor.edit(self.geometry, lambda g: change(g.material), text, merge)


class MaterialPanel(_Panel):
    def __init__(self, *a):
        super().__init__(*a)
        m = self.node
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        h.addWidget(QLabel("preset"))
        self.presets = QComboBox()
        self.presets.addItem("(choose)")
        self.presets.addItems(list(MATERIAL_PRESETS))
        self.presets.activated.connect(self._preset)
        h.addWidget(self.presets, 1)
        self.add(row)
        self.add(FieldsPanel(m, self.editor, self.report))
        self.finish()

    def _preset(self, i):
        if i <= 0:
            return
        a, d, s, sh = MATERIAL_PRESETS[self.presets.itemText(i)]
        self.guard(
            lambda: self.editor.set_fields(
                self.node,
                {"ambient": a, "diffuse": d, "specular": s, "shininess": sh},
                f"Material preset {self.presets.itemText(i)}",
            )
        )
        self.presets.setCurrentIndex(0)


class LightPanel(_Panel):
    def __init__(self, *a):
        super().__init__(*a)
        light = self.node
        self.kind = ChoiceEdit(Light.KINDS)
        self.kind.edited.connect(
            lambda v, k: self.guard(
                lambda: self.editor.edit(light, lambda n: n.set_kind(v), f"Make {light.name} a {v} light")
            )
        )
        row = QWidget()
        f = QFormLayout(row)
        f.addRow("kind", self.kind)
        self.add(row)
        self.add(FieldsPanel(light, self.editor, self.report))
        self.att = self.add(AttenuationPlot(), "Attenuation: intensity against distance")
        self.spot = self.add(SpotPlot(), "Spot falloff: cos(angle)^exponent inside the cutoff")
        ga = control_for(STATE_FIELDS["global_ambient"][1])
        ga.edited.connect(
            lambda v, k: self.guard(lambda: self.editor.set_settings({"global_ambient": v}, merge=k))
        )
        self._ga = ga
        box = QWidget()
        fl = QFormLayout(box)
        fl.addRow("global ambient", ga)
        self.add(box, "Light model (whole scene)")
        self.finish()

    def refresh(self):
        super().refresh()
        n = self.node
        self.kind.set_value(n.light_kind)
        self.att.update_curve(n.constant_attenuation, n.linear_attenuation, n.quadratic_attenuation)
        self.spot.update_curve(n.spot_cutoff, n.spot_exponent)
        self._ga.set_value(self.scene.settings.global_ambient)


class CameraPanel(_Panel):
    def __init__(self, *a):
        super().__init__(*a)
        cam = self.node
        self.add(FieldsPanel(cam, self.editor, self.report))
        self.look = QPushButton("Look through this camera")
        self.look.setCheckable(True)
        self.look.toggled.connect(self._look)
        self.add(self.look)
        self.finish()

    def _look(self, on):
        cur = self.scene.active_camera
        if on and cur is not self.node:
            self.guard(lambda: self.editor.set_active_camera(self.node))
        elif not on and cur is self.node:
            self.guard(lambda: self.editor.set_active_camera(None))
        if self.view_state is not None and on:
            self.view_state.get("look_through", lambda c: None)(self.node)

    def refresh(self):
        super().refresh()
        self.look.blockSignals(True)
        self.look.setChecked(self.scene.active_camera is self.node)
        self.look.blockSignals(False)


class StatePanel(_Panel):
    """A RenderState (fields may inherit) or, with ``node=None``, the scene settings."""

    def __init__(self, node, editor, report, scene, view_state=None):
        super().__init__(node, editor, report, scene, view_state)
        target = node if node is not None else scene.settings
        if node is not None:
            self.add(FieldsPanel(node, editor, report, fields=("name", "visible")))
        box = QWidget()
        form = QFormLayout(box)
        self.rows = {}
        for name, (_default, check) in STATE_FIELDS.items():
            holder = QWidget()
            h = QHBoxLayout(holder)
            h.setContentsMargins(0, 0, 0, 0)
            kind = getattr(check, "kind", "")
            over = None
            if node is not None and kind not in ("choice", "bool"):
                over = BoolEdit()
                over.setToolTip("override (unchecked: inherit)")
                over.edited.connect(
                    lambda v, k, n=name: self._set(
                        n, (getattr(target, n) or STATE_DEFAULTS[n]) if v else None, k
                    )
                )
                h.addWidget(over)
            ctl = control_for(check, optional=node is not None)
            ctl.edited.connect(lambda v, k, n=name: self._set(n, v, k))
            h.addWidget(ctl, 1)
            form.addRow(name.replace("_", " "), holder)
            self.rows[name] = (over, ctl)
        self.target = target
        self.add(box, "Render state (unset values are inherited)" if node is not None else "Scene settings")
        self.finish()

    def _set(self, name, value, key):
        if self.node is None:
            self.guard(lambda: self.editor.set_settings({name: value}, merge=key))
        else:
            self.guard(lambda: self.editor.set_fields(self.node, {name: value}, f"Set {name}", merge=key))

    def refresh(self):
        super().refresh()
        for name, (over, ctl) in self.rows.items():
            v = getattr(self.target, name)
            if over is not None:
                over.set_value(v is not None)
                ctl.setEnabled(v is not None)
                ctl.set_value(v if v is not None else STATE_DEFAULTS[name])
            else:
                ctl.set_value(v)


class GenericPanel(_Panel):
    def __init__(self, *a):
        super().__init__(*a)
        self.add(FieldsPanel(self.node, self.editor, self.report))
        self.finish()


def panel_for(node, editor, report, scene, view_state=None) -> QWidget:
    if node is None:
        return StatePanel(None, editor, report, scene, view_state)
    cls = {
        "transform": TransformPanel,
        "geometry": GeometryPanel,
        "material": MaterialPanel,
        "light": LightPanel,
        "camera": CameraPanel,
        "render_state": StatePanel,
    }.get(node.kind, GenericPanel)
    return cls(node, editor, report, scene, view_state)
