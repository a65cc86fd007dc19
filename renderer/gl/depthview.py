"""The depth buffer shown as an image, as the course's figure 2.11 shows the z-buffer of a scene.

``DepthViewPass`` runs after the scene's pass: it copies the depth (and stencil, so that equal
formats make it a plain copy) of the bound framebuffer into a depth-stencil *texture* (core
OpenGL cannot sample the default or Qt's framebuffer's depth directly), then draws a full-screen
triangle over the colour image that shows, per pixel,

* ``raw``: the window depth OpenGL stored, 0 (black) at the near plane to 1 (white) at the far
  plane and where nothing was drawn; with a perspective projection most of the range is spent
  close to the near plane, which is why a raw z-buffer looks almost white;
* ``linear``: the eye-space distance, mapped from [near, far] to [0, 1]
  (``linear_depth`` is the same formula in numpy, for tests and the legend).

The depth buffer itself is left as it was, so overlays drawn afterwards still depth-test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from OpenGL import GL

from .passes import Frame, Pass
from .targets import RenderTarget

__all__ = ["DepthViewPass", "DEPTH_VIEWS", "near_far", "linear_depth"]

DEPTH_VIEWS = ("off", "raw", "linear")


def near_far(projection: np.ndarray) -> tuple[bool, float, float]:
    """``(perspective, near, far)`` read back from an OpenGL projection matrix (glFrustum /
    gluPerspective or glOrtho form)."""
    p = np.asarray(projection, dtype=np.float64)
    a, b = p[2, 2], p[2, 3]
    perspective = abs(p[3, 3]) < 1e-12 and abs(p[3, 2]) > 1e-12
    if perspective:
        return True, b / (a - 1.0), b / (a + 1.0)
    return False, (b + 1.0) / a, (b - 1.0) / a


def linear_depth(depth: np.ndarray, projection: np.ndarray) -> np.ndarray:
    """Window depths (0..1) to distances in [0, 1] between the near and far planes; 1 stays 1."""
    persp, n, f = near_far(projection)
    p = np.asarray(projection, dtype=np.float64)
    d = np.asarray(depth, dtype=np.float64)
    ndc = 2.0 * d - 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        ze = -p[2, 3] / (ndc + p[2, 2]) if persp else (ndc - p[2, 3]) / p[2, 2]
    out = np.clip((-ze - n) / (f - n), 0.0, 1.0)
    return np.where(d >= 1.0, 1.0, out)


@dataclass(frozen=True)
class _DepthKey:
    def defines(self) -> dict[str, int]:
        return {}


def _target(width: int, height: int) -> RenderTarget:
    return RenderTarget(width, height, color=(), depth="depth_stencil_texture", label="depth view")


class DepthViewPass(Pass):
    """Replace the colour image of the bound framebuffer by its depth buffer (``mode`` raw or
    linear)."""

    name = "depth view"

    def __init__(self, mode: str = "raw"):
        if mode not in DEPTH_VIEWS[1:]:
            raise ValueError(f"depth view must be one of {', '.join(DEPTH_VIEWS[1:])}, got {mode!r}")
        self.mode = mode

    def run(self, frame: Frame) -> None:
        fbo = int(GL.glGetIntegerv(GL.GL_DRAW_FRAMEBUFFER_BINDING))
        vx, vy, vw, vh = (int(v) for v in np.asarray(GL.glGetIntegerv(GL.GL_VIEWPORT)).ravel())
        if vw <= 0 or vh <= 0:
            return
        # a target covering the viewport's rectangle at its own place (the same rectangle on
        # both sides of the blit, as a multisampled source requires), grown but never shrunk,
        # so the panes of the compare view share one
        old = frame.gpu.targets.get("depth_view")
        w, h = vx + vw, vy + vh
        if old is not None:
            w, h = max(w, old.width), max(h, old.height)
        target = frame.gpu.target("depth_view", w, h, _target)
        scissor = bool(GL.glIsEnabled(GL.GL_SCISSOR_TEST))
        GL.glDisable(GL.GL_SCISSOR_TEST)  # (a blit is scissored too: the compare view's panes)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, fbo)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, target.fbo)
        GL.glBlitFramebuffer(vx, vy, vx + vw, vy + vh, vx, vy, vx + vw, vy + vh,
                             GL.GL_DEPTH_BUFFER_BIT | GL.GL_STENCIL_BUFFER_BIT, GL.GL_NEAREST)
        if scissor:
            GL.glEnable(GL.GL_SCISSOR_TEST)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
        GL.glViewport(vx, vy, vw, vh)
        prog = frame.programs.get(_DepthKey(), "outline.vert", "depth_view.frag")
        persp, n, f = near_far(frame.projection)
        p = frame.projection
        GL.glDisable(GL.GL_DEPTH_TEST)
        GL.glDisable(GL.GL_STENCIL_TEST)
        GL.glDisable(GL.GL_BLEND)
        GL.glDisable(GL.GL_CULL_FACE)
        GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
        GL.glUseProgram(prog.id)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, target.depth)
        GL.glUniform1i(prog.loc("u_depth"), 0)
        GL.glUniform1i(prog.loc("u_linear"), int(self.mode == "linear"))
        GL.glUniform1i(prog.loc("u_perspective"), int(persp))
        GL.glUniform4f(prog.loc("u_proj"), float(p[2, 2]), float(p[2, 3]), n, f)
        GL.glBindVertexArray(frame.gpu.empty_vao())
        GL.glDrawArrays(GL.GL_TRIANGLES, 0, 3)
        GL.glBindVertexArray(0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
        GL.glUseProgram(0)
        GL.glEnable(GL.GL_DEPTH_TEST)
