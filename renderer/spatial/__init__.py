"""Spatial queries: ray picking against the scene's geometry, and which instances are drawn
(BVH and BSP come later)."""

from .picking import Hit, pick, ray_from_pixel
from .visibility import visibility

__all__ = ["Hit", "pick", "ray_from_pixel", "visibility"]
