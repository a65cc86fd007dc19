"""The RenderState panel (each field set or inherited) and, with ``node=None``, the scene
settings.  Where the View menu overrides a field (shading, polygon mode, culling, depth test)
for display, the row says so: the scene keeps its own value, the viewport shows the override.
Below the blend factors a "blend preset" menu sets blending and both factors in one step
(``renderer.scene.state.BLEND_PRESETS``: translucent, additive, ...; "off" turns blending off).
"""

from __future__ import annotations

from PySide6.QtWidgets import QHBoxLayout, QWidget

from renderer.scene import STATE_FIELDS
from renderer.scene.state import BLEND_PRESETS, STATE_DEFAULTS

from ..controls import BoolEdit, control_for
from ..inputs import Combo
from ..inspector import FieldsPanel, compact_form
from .base import Panel, note_label

__all__ = ["StatePanel", "VIEW_MENU"]

# render-state fields the View menu can override, and the menu that does it
VIEW_MENU = {"polygon_mode": "Polygon mode", "shading": "Shading", "cull": "Culling",
             "depth_test": "Depth test"}


# what the blending rows do, on their controls' tooltips
TIPS = {
    "blend": "on: the subtree is transparent, drawn after the opaque objects, farthest first; "
             "its alpha is the material's diffuse alpha when lit, the colour's when not, times "
             "the texture's (as OpenGL)",
    "blend_src": "glBlendFunc's source factor (what the fragment's colour is multiplied by)",
    "blend_dst": "glBlendFunc's destination factor (what the colour already there is multiplied by)",
    "blend_color": "glBlendColor: the constant the constant_* factors read",
    "alpha_test": "glAlphaFunc: fragments whose alpha fails 'alpha FUNC reference' are discarded "
                  "(always: the test is off)",
    "alpha_ref": "glAlphaFunc's reference, 0 to 1",
    "depth_write": "glDepthMask: off, the subtree is depth-tested but leaves the depth buffer as it was",
}


def _shown(v) -> str:
    if isinstance(v, bool):
        return "on" if v else "off"
    return str(v).replace("_", " ")


class StatePanel(Panel):
    """A RenderState (fields may inherit) or, with ``node=None``, the scene settings."""

    def __init__(self, node, editor, report, scene, view_state=None):
        super().__init__(node, editor, report, scene, view_state)
        target = node if node is not None else scene.settings
        if node is not None:
            self.add(FieldsPanel(node, editor, report, fields=("name", "visible")))
        box = QWidget()
        form = compact_form(box)
        self.rows = {}
        self.view_notes = {}
        for name, (_default, check) in STATE_FIELDS.items():
            holder = QWidget()
            h = QHBoxLayout(holder)
            h.setContentsMargins(0, 0, 0, 0)
            h.setSpacing(3)
            kind = getattr(check, "kind", "")
            over = None
            if node is not None and kind not in ("choice", "bool"):
                over = BoolEdit()
                over.setToolTip("set here (unchecked: inherit)")
                over.edited.connect(
                    lambda v, k, n=name: self._set(
                        n, (getattr(target, n) or STATE_DEFAULTS[n]) if v else None, k
                    )
                )
                h.addWidget(over)
            ctl = control_for(check, optional=node is not None, name=name)
            ctl.edited.connect(lambda v, k, n=name: self._set(n, v, k))
            if name in TIPS:
                ctl.setToolTip(TIPS[name])
            h.addWidget(ctl, 1)
            form.addRow(name.replace("_", " "), holder)
            self.rows[name] = (over, ctl)
            if name == "blend_dst":
                form.addRow("blend preset", self._blend_presets())
            if name in VIEW_MENU:
                note = note_label()
                note.setStyleSheet("color: #a04000; font-size: 90%;")
                form.addRow("", note)
                form.setRowVisible(note, False)
                self.view_notes[name] = (form, note)
        self.target = target
        self._last_overrides = None
        if node is not None:
            self.add(box, "Render state", "for this subtree; unchecked values are inherited")
        else:
            self.add(box, "Scene settings", "saved with the scene; a Render state node overrides "
                     "them for its subtree")
        self.finish()

    def _blend_presets(self) -> Combo:
        combo = self.blend_preset = Combo(6)
        combo.addItem("custom")  # (the factors match no preset)
        for label in BLEND_PRESETS:
            combo.addItem(label)
        combo.setToolTip("set blend and glBlendFunc's two factors together")
        combo.activated.connect(self._preset)
        return combo

    def _sync_preset(self) -> None:
        """Show the preset the blending fields match ("custom" when none does)."""
        if getattr(self, "blend_preset", None) is None:
            return

        def value(name):
            v = getattr(self.target, name)
            return STATE_DEFAULTS[name] if v is None else v

        pair = ("one", "zero") if not value("blend") else (value("blend_src"), value("blend_dst"))
        labels = list(BLEND_PRESETS)
        match = next((i + 1 for i, lab in enumerate(labels) if BLEND_PRESETS[lab] == pair), 0)
        self.blend_preset.blockSignals(True)
        self.blend_preset.setCurrentIndex(match)
        self.blend_preset.blockSignals(False)

    def _preset(self, index: int) -> None:
        if index <= 0:
            self._sync_preset()
            return
        label = list(BLEND_PRESETS)[index - 1]
        src, dst = BLEND_PRESETS[label]
        values = {"blend": (src, dst) != ("one", "zero"), "blend_src": src, "blend_dst": dst}
        if self.node is None:
            self.guard(lambda: self.editor.set_settings(values))
        else:
            text = f"Set {self.node.name} blending: {label.split(' (')[0]}"
            self.guard(lambda: self.editor.set_fields(self.node, values, text))

    def _set(self, name, value, key):
        if self.node is None:
            self.guard(lambda: self.editor.set_settings({name: value}, merge=key))
        else:
            text = f"Set {self.node.name} {name.replace('_', ' ')}"
            self.guard(lambda: self.editor.set_fields(self.node, {name: value}, text, merge=key))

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
        self._last_overrides = None
        self.refresh_overrides()
        self._sync_preset()

    def refresh_overrides(self) -> None:
        """Show which fields the View menu currently overrides in the viewport."""
        ov = {k: v for k, v in self.overrides().items() if k in VIEW_MENU}
        if ov == self._last_overrides:
            return
        self._last_overrides = ov
        for name, (form, note) in self.view_notes.items():
            active = name in ov
            if active:
                note.setText(f"the viewport shows {_shown(ov[name])}: View > {VIEW_MENU[name]} "
                             "overrides this (the scene keeps its value)")
            form.setRowVisible(note, active)
