"""The Light panel: kind, the fields that apply to that kind, attenuation and spot plots."""

from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import QWidget

from renderer.scene import STATE_FIELDS, Light

from ..controls import ChoiceEdit, control_for
from ..inspector import FieldsPanel, compact_form
from ..plots import AttenuationPlot, SpotPlot
from .base import Panel

__all__ = ["LightPanel", "ATTENUATION", "SPOT"]

ATTENUATION = ("constant_attenuation", "linear_attenuation", "quadratic_attenuation")
SPOT = ("spot_direction", "spot_exponent", "spot_cutoff")


class LightPanel(Panel):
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
        compact_form(row).addRow("kind", self.kind)
        self.add(row)
        self.fields = self.add(FieldsPanel(light, self.editor, self.report))
        self.att = self.add(AttenuationPlot(), "Attenuation", "1 / (kc + kl d + kq d\u00b2) at distance d")
        self.spot = self.add(SpotPlot(), "Spot falloff", "cos(angle)^exponent inside the cutoff, 0 outside")
        ga = control_for(STATE_FIELDS["global_ambient"][1], name="global_ambient")
        ga.edited.connect(
            lambda v, k: self.guard(lambda: self.editor.set_settings({"global_ambient": v}, merge=k))
        )
        self._ga = ga
        box = QWidget()
        compact_form(box).addRow("global ambient", ga)
        self.add(box, "Light model", "for the whole scene")
        self.finish()

    def refresh(self):
        super().refresh()
        n = self.node
        kind = n.light_kind
        self.kind.set_value(kind)
        positional = kind in ("point", "spot")
        # a directional (w = 0) or ambient-only light is not attenuated; only spots have a cone
        self.fields.show_rows(ATTENUATION, positional)
        self.fields.show_rows(SPOT, kind == "spot")
        self.att.box.setVisible(positional)
        self.spot.box.setVisible(kind == "spot")
        self.att.update_curve(n.constant_attenuation, n.linear_attenuation, n.quadratic_attenuation)
        self._fix_attenuation_range()
        self.spot.update_curve(n.spot_cutoff, n.spot_exponent)
        self._ga.set_value(self.scene.settings.global_ambient)

    def _fix_attenuation_range(self):
        """Intensity axis from 0 to at least 1.05 (a light at d = 0 with kc = 1): auto-range
        would zoom into 0.998..1.000 for a linear term of 0.0001 and draw a steep falloff."""
        _, y = self.att.curve.getData()
        top = 1.05
        if y is not None and len(y):
            finite = y[np.isfinite(y)]
            if len(finite):
                top = max(top, float(finite.max()) * 1.05)
        self.att.setYRange(0.0, top, padding=0)
