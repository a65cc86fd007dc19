"""``summarise``: the counts an ``ImportSummary`` gives, from the subtree an importer built.

Counted over the distinct nodes below the import root (a node shared by several parents counts
once): nodes, meshes (Geometry nodes) and their triangles, materials and textures (nodes and
geometries' own), lights and cameras.
"""

from __future__ import annotations

from ..scene import Camera, Geometry, Light, Material, Texture
from .result import ImportSummary

__all__ = ["summarise"]


def summarise(root, approximated=()) -> ImportSummary:
    """The ``ImportSummary`` of the subtree under ``root`` (``root`` counted as a node)."""
    nodes = list(root.walk())
    geos = [n for n in nodes if isinstance(n, Geometry)]
    materials = sum(isinstance(n, Material) for n in nodes) + sum(g.material is not None for g in geos)
    textures = sum(isinstance(n, Texture) for n in nodes) + sum(g.texture is not None for g in geos)
    return ImportSummary(
        nodes=len(nodes), meshes=len(geos), triangles=sum(g.base_mesh.triangle_count for g in geos),
        materials=materials, textures=textures,
        lights=sum(isinstance(n, Light) for n in nodes),
        cameras=sum(isinstance(n, Camera) for n in nodes),
        approximated=tuple(dict.fromkeys(approximated)))
