"""Specialised inspector panels, one per node kind, and the scene settings panel.

``panel_for(node, ...)`` picks the panel; each lives in its own module.  Panels show only the
fields that apply to what the node is now (a directional light has no attenuation, a
perspective camera no left/right/bottom/top) and say where a value has no visible effect.
"""

from __future__ import annotations

from PySide6.QtWidgets import QWidget

from .animation import KeyframesPanel, SpinPanel
from .base import Panel
from .camera import CameraPanel
from .geometry import GeometryPanel, MaterialPanel
from .inspector_fields import GenericPanel
from .light import LightPanel
from .state import StatePanel
from .texture import TexturePanel
from .transform import TransformPanel

__all__ = ["panel_for", "Panel", "TransformPanel", "GeometryPanel", "MaterialPanel", "LightPanel",
           "CameraPanel", "StatePanel", "TexturePanel", "GenericPanel"]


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
        "texture": TexturePanel,
        "spin": SpinPanel,  # (animation: renderer.scene.animation)
        "keyframes": KeyframesPanel,
    }.get(node.kind, GenericPanel)
    return cls(node, editor, report, scene, view_state)
