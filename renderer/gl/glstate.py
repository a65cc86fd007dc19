"""``StateTracker``: the fixed-function GL state a draw group needs, with redundant calls filtered.

The main and transparent passes hand it each group's resolved state (``DrawGroup.uniform_state``)
before drawing; it calls GL only for the values that differ from the last ones it set.
``reset`` puts back what the rest of the frame (the outline pass, Qt's painter) expects:
no culling, filled polygons, unit point and line sizes.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL

__all__ = ["StateTracker"]

_CULL = {"back": GL.GL_BACK, "front": GL.GL_FRONT, "front_and_back": GL.GL_FRONT_AND_BACK}
_POLY = {"fill": GL.GL_FILL, "line": GL.GL_LINE, "point": GL.GL_POINT}


class StateTracker:
    """Fixed-function state with redundant calls filtered out.

    Line widths above 1 are clamped to what the context allows: a forward-compatible core
    context (what Qt asks for by default) accepts only 1.0."""

    def __init__(self):
        self.cur: dict = {}
        flags = int(GL.glGetIntegerv(GL.GL_CONTEXT_FLAGS))
        if flags & GL.GL_CONTEXT_FLAG_FORWARD_COMPATIBLE_BIT:
            self.max_line_width = 1.0
        else:
            rng = np.asarray(GL.glGetFloatv(GL.GL_ALIASED_LINE_WIDTH_RANGE)).ravel()
            self.max_line_width = float(rng[-1])

    def set(self, st: dict) -> None:
        c = self.cur
        if c.get("cull") != st["cull"]:
            if st["cull"] == "none":
                GL.glDisable(GL.GL_CULL_FACE)
            else:
                GL.glEnable(GL.GL_CULL_FACE)
                GL.glCullFace(_CULL[st["cull"]])
        if c.get("depth_test") != st["depth_test"]:
            (GL.glEnable if st["depth_test"] else GL.glDisable)(GL.GL_DEPTH_TEST)
        if c.get("polygon_mode") != st["polygon_mode"]:
            GL.glPolygonMode(GL.GL_FRONT_AND_BACK, _POLY[st["polygon_mode"]])
        if c.get("point_size") != st["point_size"]:
            GL.glPointSize(st["point_size"])
        if c.get("line_width") != st["line_width"]:
            GL.glLineWidth(min(st["line_width"], self.max_line_width))
        self.cur = st

    def reset(self) -> None:
        GL.glDisable(GL.GL_CULL_FACE)
        GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
        GL.glPointSize(1.0)
        GL.glLineWidth(1.0)
        self.cur = {}
