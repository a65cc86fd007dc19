"""The selection outline: a ring of pixels round the visible silhouette of the selected instances.

Blender and three.js's ``OutlinePass`` draw a selection as an outline over a mask of the selected
objects.  Drawing the selected geometry a second time to make that mask would cost as much as
the dense mesh itself, so the mask is made during the main pass, for free:

1. **Stencil marks** (``Renderer.render(..., selected=...)``): with a selection, every draw
   writes the stencil where its fragments pass the depth test, 1 for a selected instance and 0
   for any other, so the stencil ends up 1 exactly where a selected instance is the visible
   surface.  A draw group with both kinds of instance uploads its selected instances first
   (``partition``) and is drawn as two instanced calls, re-pointing the instance attributes in
   between (OpenGL 3.3 has no base instance).
2. **Mask** (``OutlinePass.draw``): the depth and stencil of the bound framebuffer are blitted
   into the mask target's depth-stencil buffer (both: with equal formats that is a plain copy,
   a stencil-only blit is a slow per-pixel path on llvmpipe), and a full-screen triangle drawn
   with the stencil test ``== 1`` writes 1 into the target's R8 texture.  (Core OpenGL 3.3
   cannot sample a stencil buffer, hence the copy.)
3. **Coarse mask**: one R8 texel per 4x4 block, the block's mean (4 bilinear taps).
4. **Ring**: one 4-pixel point per block, drawn into the bound framebuffer only when the block
   or a neighbour holds mask pixels and not all its own pixels are mask (otherwise the vertex
   shader culls it).  Only the blocks along the silhouette run the fragment shader, which
   gives each pixel outside the mask with a mask pixel within 2 pixels the outline colour and
   discards every other pixel: the model itself is left exactly as drawn.  (A full-screen edge
   pass samples the mask at every pixel: on llvmpipe that alone cost more than the 10% of a
   frame the outline may take.)

All of it is scissored to the selection's bounding box projected to the screen (``screen_rect``),
so its cost follows the selection's size on screen, not the scene's triangle count.  The
framebuffer must have a depth24/stencil8 buffer (QOpenGLWidget's, the screenshot FBO's and the
offscreen context's do); without a stencil the stencil reads 0 and no outline appears.  GL
objects come from the one ``GpuCache`` (``target``, ``empty_vao``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from OpenGL import GL

from .targets import RenderTarget

__all__ = ["OutlinePass", "MaskTarget", "partition", "screen_rect", "RADIUS"]

RADIUS = 2  # outline width in pixels (the ring shader's 3 x 3 bilinear taps cover 2 pixels)


def partition(groups, selected: np.ndarray) -> dict[int, tuple[np.ndarray | None, int]]:
    """For each draw group with a selected instance: ``(order, k)``, where ``order`` puts its
    ``k`` selected instances first (None when every instance is selected).

    ``selected`` holds WorldCache instance indices."""
    out = {}
    if selected is None or len(selected) == 0:
        return out
    for g in groups:
        idx = np.asarray(g.instances, dtype=np.int64)
        mark = np.isin(idx, selected, assume_unique=False)
        k = int(mark.sum())
        if k == 0:
            continue
        if k == len(idx):
            out[id(g)] = (None, k)
        else:
            out[id(g)] = (np.concatenate([np.flatnonzero(mark), np.flatnonzero(~mark)]), k)
    return out


def screen_rect(bounds, viewproj: np.ndarray, width: int, height: int, pad: int):
    """The pixel rectangle ``(x, y, w, h)`` (lower-left origin, within ``width`` x ``height``)
    covering the world box ``bounds`` (2, 3) seen through ``viewproj``, grown by ``pad``
    pixels; the whole viewport when the box reaches behind the eye or ``bounds`` is None, and
    None when the box is entirely off screen."""
    if bounds is None:
        return (0, 0, width, height)
    lo, hi = np.asarray(bounds, dtype=np.float64)
    corners = np.array(
        [(x, y, z, 1.0) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )
    clip = corners @ np.asarray(viewproj, dtype=np.float64).T
    w = clip[:, 3]
    if not np.all(np.isfinite(clip)) or np.any(w <= 1e-9):
        return (0, 0, width, height)
    ndc = clip[:, :2] / w[:, None]
    x0 = int(np.floor((ndc[:, 0].min() + 1) * 0.5 * width)) - pad
    x1 = int(np.ceil((ndc[:, 0].max() + 1) * 0.5 * width)) + pad
    y0 = int(np.floor((ndc[:, 1].min() + 1) * 0.5 * height)) - pad
    y1 = int(np.ceil((ndc[:, 1].max() + 1) * 0.5 * height)) + pad
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, width), min(y1, height)
    if x1 <= x0 or y1 <= y0:
        return None
    return (x0, y0, x1 - x0, y1 - y0)


@dataclass(frozen=True)
class _OutlineKey:
    """Program key of the outline's programs (``ProgramCache`` wants ``defines()``)."""

    def defines(self) -> dict[str, int]:
        return {}


class MaskTarget:
    """The outline's render targets for a ``width`` x ``height`` viewport (made and released only
    through ``GpuCache.target``), two ``RenderTarget``s:

    - ``mask``: an R8 texture filtered linearly, and a depth24/stencil8 renderbuffer (the copy
      of the stencil);
    - ``coarse_mask``: R8 filtered linearly, one texel per 4x4 block.

    Sizes are rounded up to a multiple of 4 so that blocks tile the mask exactly; the padding
    stays 0."""

    def __init__(self, width: int, height: int):
        self.width, self.height = width, height
        w4, h4 = (width + 3) & ~3, (height + 3) & ~3
        self.mask = RenderTarget(w4, h4, color=("r8",), depth="depth_stencil", label="selection mask")
        try:
            self.coarse_mask = RenderTarget(w4 // 4, h4 // 4, color=("r8",), label="coarse selection mask")
        except Exception:
            self.mask.release()
            raise
        self.fbo, self.texture = self.mask.fbo, self.mask.texture
        self.coarse_fbo, self.coarse = self.coarse_mask.fbo, self.coarse_mask.texture

    def release(self) -> None:
        self.mask.release()
        self.coarse_mask.release()
        self.fbo = self.texture = self.coarse_fbo = self.coarse = 0


class OutlinePass:
    """Draws the outline of what the last ``render(..., selected=...)`` marked in the stencil:
    a pass drawn on request, after the scene and its overlay (``Renderer.outline``), into the
    bound framebuffer, with its own targets."""

    def __init__(self, gpu, programs):
        self.gpu, self.programs = gpu, programs
        key = _OutlineKey()
        self.mask_prog = programs.get(key, "outline.vert", "outline_mask.frag")
        self.coarse_prog = programs.get(key, "outline.vert", "outline_coarse.frag")
        self.ring_prog = programs.get(key, "outline_ring.vert", "outline_ring.frag")

    def draw(self, color, bounds=None, viewproj=None) -> bool:
        """Outline the stencil-marked pixels of the bound framebuffer in ``color``; ``bounds``
        (the selection's world box) and ``viewproj`` limit the work to its rectangle on screen.
        Returns False when there was nothing on screen to outline."""
        target_fbo = int(GL.glGetIntegerv(GL.GL_DRAW_FRAMEBUFFER_BINDING))
        vx, vy, vw, vh = (int(v) for v in np.asarray(GL.glGetIntegerv(GL.GL_VIEWPORT)).ravel())
        r = RADIUS
        vp = viewproj if viewproj is not None else np.eye(4)
        box = bounds if viewproj is not None else None
        rect = screen_rect(box, vp, vw, vh, 2 * r + 1)  # the mask, with room for the ring's taps
        ring = screen_rect(box, vp, vw, vh, r + 1)  # where the ring can be
        if rect is None or ring is None:
            return False
        x, y, w, h = rect
        mask = self.gpu.target("selection_mask", vw, vh, MaskTarget)
        # 1. the depth and stencil of the bound framebuffer -> the mask target (the rectangle;
        #    both, so that equal formats make it a plain copy)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, target_fbo)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, mask.fbo)
        GL.glBlitFramebuffer(vx + x, vy + y, vx + x + w, vy + y + h, x, y, x + w, y + h,
                             GL.GL_DEPTH_BUFFER_BIT | GL.GL_STENCIL_BUFFER_BIT, GL.GL_NEAREST)
        # 2. mask texture = (stencil == 1), cleared to 0 elsewhere in the rectangle
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, mask.fbo)
        GL.glViewport(0, 0, vw, vh)
        GL.glEnable(GL.GL_SCISSOR_TEST)
        GL.glScissor(x, y, w, h)
        GL.glDisable(GL.GL_DEPTH_TEST)
        GL.glDisable(GL.GL_BLEND)
        GL.glDisable(GL.GL_CULL_FACE)
        GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
        GL.glColorMask(GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE)
        GL.glClearColor(0.0, 0.0, 0.0, 0.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT)
        GL.glEnable(GL.GL_STENCIL_TEST)
        GL.glStencilMask(0x00)
        GL.glStencilFunc(GL.GL_EQUAL, 1, 0xFF)
        GL.glStencilOp(GL.GL_KEEP, GL.GL_KEEP, GL.GL_KEEP)
        GL.glBindVertexArray(self.gpu.empty_vao())
        GL.glUseProgram(self.mask_prog.id)
        GL.glDrawArrays(GL.GL_TRIANGLES, 0, 3)
        GL.glDisable(GL.GL_STENCIL_TEST)
        GL.glStencilMask(0xFF)
        # 3. the coarse mask: the mean of each 4x4 block of the rectangle (and one block round)
        bx0, by0 = max(ring[0] // 4 - 1, 0), max(ring[1] // 4 - 1, 0)
        bx1 = min(-(-(ring[0] + ring[2]) // 4) + 1, (vw + 3) // 4)
        by1 = min(-(-(ring[1] + ring[3]) // 4) + 1, (vh + 3) // 4)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, mask.coarse_fbo)
        GL.glViewport(0, 0, (vw + 3) // 4, (vh + 3) // 4)
        GL.glScissor(bx0, by0, bx1 - bx0, by1 - by0)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, mask.texture)
        GL.glUseProgram(self.coarse_prog.id)
        GL.glUniform1i(self.coarse_prog.loc("u_mask"), 0)
        GL.glDrawArrays(GL.GL_TRIANGLES, 0, 3)
        # 4. the ring, into the bound framebuffer: a 4-pixel point per block of its rectangle,
        #    culled unless the block is on the silhouette; taps stay inside the mask's rectangle
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, target_fbo)
        GL.glViewport(vx, vy, vw, vh)
        GL.glScissor(vx + ring[0], vy + ring[1], ring[2], ring[3])
        bx0, by0 = ring[0] // 4, ring[1] // 4
        bx1, by1 = -(-(ring[0] + ring[2]) // 4), -(-(ring[1] + ring[3]) // 4)
        prog = self.ring_prog
        GL.glUseProgram(prog.id)
        GL.glActiveTexture(GL.GL_TEXTURE1)
        GL.glBindTexture(GL.GL_TEXTURE_2D, mask.coarse)
        GL.glUniform1i(prog.loc("u_mask"), 0)
        GL.glUniform1i(prog.loc("u_coarse"), 1)
        GL.glUniform3i(prog.loc("u_blocks"), bx0, by0, bx1 - bx0)
        GL.glUniform2f(prog.loc("u_viewport"), float(vw), float(vh))
        GL.glUniform2i(prog.loc("u_origin"), vx, vy)
        GL.glUniform4f(prog.loc("u_color"), *color)
        GL.glEnable(GL.GL_PROGRAM_POINT_SIZE)
        GL.glDrawArrays(GL.GL_POINTS, 0, (bx1 - bx0) * (by1 - by0))
        GL.glDisable(GL.GL_PROGRAM_POINT_SIZE)
        GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
        GL.glBindVertexArray(0)
        GL.glUseProgram(0)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        return True
