"""The Transform panel: components (T, R, H, S in a chosen order) and the local/world matrices."""

from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import QWidget

from renderer.scene import fields_of

from ..controls import ChoiceEdit, MatrixEdit, control_for
from ..inspector import FieldsPanel, compact_form
from .base import Panel

__all__ = ["TransformPanel"]

_LABELS = {
    "rotation": "rotation (\u00b0)",
    "rotation_order": "rot. order",
    "shear": "shear xy xz yz",
    "order": "order (L to R)",
}


class TransformPanel(Panel):
    def __init__(self, *a):
        super().__init__(*a)
        t = self.node
        self.add(FieldsPanel(t, self.editor, self.report, fields=("name", "visible")))
        comp = QWidget()
        form = compact_form(comp)
        self.mode = ChoiceEdit(("components", "matrix"))
        self.mode.edited.connect(
            lambda v, k: self.guard(
                lambda: self.editor.set_fields(t, {"mode": v}, f"Set {t.name} mode to {v}"))
        )
        form.addRow("mode", self.mode)
        self.ctl = {}
        fl = fields_of(type(t))
        for name in ("translation", "rotation", "rotation_order", "scale", "shear", "order"):
            c = control_for(fl[name].check, name=name)
            c.edited.connect(
                lambda v, k, n=name: self.guard(lambda: self.editor.set_components(t, {n: v}, merge=k))
            )
            c.setToolTip(fl[name].__doc__ or "")
            form.addRow(_LABELS.get(name, name.replace("_", " ")), c)
            self.ctl[name] = c
        self.add(comp, "Components", "M is the product of the order's factors, left to right")
        self.raw = MatrixEdit(editable=True)
        self.raw.edited.connect(
            lambda v, k: self.guard(lambda: self.editor.set_matrix(t, np.array(v), merge=k))
        )
        self.add(self.raw, "Local matrix", "editable; M[row][col], translation in the 4th column")
        self.world = MatrixEdit(editable=False)
        self.add(self.world, "World matrix", "read-only; along the first path to this node")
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
