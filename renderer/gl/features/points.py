"""Points drawn where legacy OpenGL draws them: a nudge of 1/256 pixel up and right.

A core profile rasterises every point as a point sprite: the pixels whose centres lie in the
square of side ``glPointSize`` about the point.  Mesa's legacy (non-sprite) points cover the
same pixels except where the square's edge passes exactly through pixel centres (a point of
odd size centred on a pixel edge, of even size on a pixel centre, as integer coordinates under
a pixel-aligned ``glOrtho`` give): there the legacy rule takes the pixel above and to the right,
the sprite rule the one below and to the left.  Moving every point by 1/256 pixel (one step of
the rasteriser's sub-pixel grid) up and right breaks those ties the legacy way and changes no
other point.  On for point meshes (``GL_POINTS``) and for polygons drawn in point mode.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from OpenGL import GL

from .base import Feature

__all__ = ["POINTS", "NUDGE"]

NUDGE = 1.0 / 256.0  # pixels


@dataclass(frozen=True)
class PointsKey:
    points: bool = True


class Points(Feature):
    name = "points"
    chunks = {"vertex_pars": "points_pars.vert", "vertex_position": "points.vert"}
    DEFAULTS = {"POINTS": 0}
    OFF = PointsKey(False)

    def key(self, ctx):
        if ctx.mesh.mode == "points" or (ctx.mesh.mode == "triangles"
                                         and ctx.state.get("polygon_mode") == "point"):
            return PointsKey()
        return None

    def defines(self, key):
        return {"POINTS": 1}

    def bind(self, prog, group, frame):
        x, y, w, h = (int(v) for v in np.asarray(GL.glGetIntegerv(GL.GL_VIEWPORT)).ravel()[:4])
        GL.glUniform2f(prog.loc("u_point_nudge"), 2.0 * NUDGE / max(w, 1), 2.0 * NUDGE / max(h, 1))


POINTS = Points()
