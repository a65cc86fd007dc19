"""``StateTracker``: the fixed-function GL state a draw group needs, with redundant calls filtered.

The main and transparent passes hand it each group's resolved state (``DrawGroup.uniform_state``)
before drawing; it calls GL only for the values that differ from the last ones it set.
Besides culling, the depth test, polygon mode and point and line sizes it sets blending
(``glEnable(GL_BLEND)``, ``glBlendFunc`` with the state's ``blend_src`` and ``blend_dst``,
``glBlendColor`` when a constant factor reads it) and the depth mask (``depth_write``).
``reset`` puts back what the rest of the frame (the outline pass, Qt's painter) expects:
no culling, filled polygons, unit point and line sizes, blending off, depth writes on.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL

__all__ = ["StateTracker", "FACTORS"]

_CULL = {"back": GL.GL_BACK, "front": GL.GL_FRONT, "front_and_back": GL.GL_FRONT_AND_BACK}
_POLY = {"fill": GL.GL_FILL, "line": GL.GL_LINE, "point": GL.GL_POINT}
# renderer.scene.state.BLEND_FACTORS -> GL
FACTORS = {
    "zero": GL.GL_ZERO, "one": GL.GL_ONE, "src_color": GL.GL_SRC_COLOR,
    "one_minus_src_color": GL.GL_ONE_MINUS_SRC_COLOR, "dst_color": GL.GL_DST_COLOR,
    "one_minus_dst_color": GL.GL_ONE_MINUS_DST_COLOR, "src_alpha": GL.GL_SRC_ALPHA,
    "one_minus_src_alpha": GL.GL_ONE_MINUS_SRC_ALPHA, "dst_alpha": GL.GL_DST_ALPHA,
    "one_minus_dst_alpha": GL.GL_ONE_MINUS_DST_ALPHA, "constant_color": GL.GL_CONSTANT_COLOR,
    "one_minus_constant_color": GL.GL_ONE_MINUS_CONSTANT_COLOR,
    "constant_alpha": GL.GL_CONSTANT_ALPHA, "one_minus_constant_alpha": GL.GL_ONE_MINUS_CONSTANT_ALPHA,
    "src_alpha_saturate": GL.GL_SRC_ALPHA_SATURATE,
}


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
        blend = st.get("blend", False)  # (after reset, unknown: set once whatever GL was left with)
        if c.get("blend") != blend:
            (GL.glEnable if blend else GL.glDisable)(GL.GL_BLEND)
        if blend:
            func = (st["blend_src"], st["blend_dst"])
            if (c.get("blend_src"), c.get("blend_dst")) != func:
                GL.glBlendFunc(FACTORS[func[0]], FACTORS[func[1]])
            if c.get("blend_color") != st["blend_color"]:
                GL.glBlendColor(*st["blend_color"])
        depth_write = st.get("depth_write", True)
        if c.get("depth_write") != depth_write:
            GL.glDepthMask(GL.GL_TRUE if depth_write else GL.GL_FALSE)
        if not blend:  # the factors and colour stay as GL has them: remember those
            st = {**st, **{k: c.get(k) for k in ("blend_src", "blend_dst", "blend_color")}}
        self.cur = st

    def reset(self) -> None:
        GL.glDisable(GL.GL_CULL_FACE)
        GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
        GL.glPointSize(1.0)
        GL.glLineWidth(1.0)
        GL.glDisable(GL.GL_BLEND)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glEnable(GL.GL_DEPTH_TEST)  # (a scene drawn with it off leaves it on for what follows)
        GL.glDepthFunc(GL.GL_LEQUAL)
        self.cur = {}
