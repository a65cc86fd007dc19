"""Geometry: ``MeshData`` and the course's primitives; mesh import through trimesh."""

from .mesh import MeshData
from .primitives import PRIMITIVES, build, validate_params

__all__ = ["MeshData", "PRIMITIVES", "build", "validate_params"]
