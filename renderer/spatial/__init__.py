"""Spatial queries: ray picking against the scene's geometry (BVH and BSP come later)."""

from .picking import Hit, pick, ray_from_pixel

__all__ = ["Hit", "pick", "ray_from_pixel"]
