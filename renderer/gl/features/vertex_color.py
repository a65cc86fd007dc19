"""Per-vertex colours (``glColorPointer``): the mesh's colours replace the current colour."""

from __future__ import annotations

from dataclasses import dataclass

from .base import Feature

__all__ = ["VERTEX_COLOR"]


@dataclass(frozen=True)
class VertexColorKey:
    vertex_colors: bool = True


class VertexColor(Feature):
    name = "vertex_color"
    chunks = {"vertex_color": "vertex_color.vert"}
    DEFAULTS = {"VERTEX_COLORS": 0}
    OFF = VertexColorKey(False)

    def key(self, ctx):
        return VertexColorKey() if ctx.mesh.colors is not None else None

    def defines(self, key):
        return {"VERTEX_COLORS": 1}

    def attributes(self, key):
        return ("color",)


VERTEX_COLOR = VertexColor()
