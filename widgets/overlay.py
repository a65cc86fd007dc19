"""The viewport's overlay lives in ``renderer.overlay`` (it has no Qt in it); re-exported here."""

from renderer.overlay import HIGHLIGHT, Overlay, box_lines, selected_instances

__all__ = ["Overlay", "HIGHLIGHT", "box_lines", "selected_instances"]
