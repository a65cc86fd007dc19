"""The viewport's overlay lives in ``renderer.overlay`` (it has no Qt in it); re-exported here."""

from renderer.overlay import AXES_BOUNDS, GRID_BOUNDS, HIGHLIGHT, Overlay, box_lines, selected_instances

__all__ = ["Overlay", "HIGHLIGHT", "GRID_BOUNDS", "AXES_BOUNDS", "box_lines", "selected_instances"]
