"""Several drawings of one scene side by side in the bound framebuffer, one pane each.

The course's figure 2.12 is best understood by looking at the same polygons drawn three ways:
``render_panes`` splits the viewport into equal columns and draws the scene into each with its
own display overrides (``hidden_surface`` zbuffer, depth_sort, bsp, ...), each pane cleared
on its own (scissored) and seen through the whole view's projection letterboxed into the pane, so
each pane shows everything the single view shows.  The CLI's
``--hidden-surface compare`` and the viewport's compare view both call it.
"""

from __future__ import annotations

__all__ = ["render_panes", "pane_rects", "pane_projection", "combine_stats", "COMPARE_MODES",
           "PANE_TITLES"]

COMPARE_MODES = ("zbuffer", "depth_sort", "bsp")
PANE_TITLES = {"zbuffer": "z-buffer", "depth_sort": "depth sort", "bsp": "BSP order"}


def pane_rects(width: int, height: int, n: int) -> list[tuple[int, int, int, int]]:
    """``n`` equal columns ``(x, y, w, h)`` (lower-left origin) covering ``width`` x ``height``."""
    edges = [round(i * width / n) for i in range(n + 1)]
    return [(edges[i], 0, edges[i + 1] - edges[i], height) for i in range(n)]


def pane_projection(projection, aspect: float, pane_aspect: float):
    """The view's ``projection`` (made for ``aspect``) letterboxed into a pane of
    ``pane_aspect``: the pane shows all that the whole view showed, the extra room above and
    below (or beside) it, so a tall narrow pane does not crop the scene to its middle."""
    import numpy as np

    sx, sy = 1.0, 1.0
    if pane_aspect < aspect:  # narrower: keep the width, show more height
        sy = pane_aspect / aspect
    else:  # wider: keep the height, show more width
        sx = aspect / pane_aspect
    return np.diag([sx, sy, 1.0, 1.0]) @ np.asarray(projection, dtype=np.float64)


def render_panes(renderer, scene, view, projection, width: int, height: int,
                 panes: list[dict], x0: int = 0, y0: int = 0, **kw) -> list:
    """Draw ``scene`` once per entry of ``panes`` (a dict of overrides each) into equal columns
    of the ``width`` x ``height`` viewport at (x0, y0); ``projection`` is the whole view's,
    letterboxed into each pane (``pane_projection``).  Returns the panes' ``FrameStats``."""
    from OpenGL import GL  # here: importing this module (for pane_rects) must not pick a GL platform

    stats = []
    GL.glEnable(GL.GL_SCISSOR_TEST)
    try:
        for (x, y, w, h), ov in zip(pane_rects(width, height, len(panes)), panes, strict=True):
            if w <= 0 or h <= 0:
                continue
            GL.glViewport(x0 + x, y0 + y, w, h)
            GL.glScissor(x0 + x, y0 + y, w, h)
            proj = pane_projection(projection, width / max(height, 1), w / h)
            stats.append(renderer.render(scene, view, proj, overrides=ov, **kw))
    finally:
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glViewport(x0, y0, width, height)
    return stats


def combine_stats(stats: list):
    """One ``FrameStats`` for a frame of panes: the first pane's, with every pane's draw calls,
    triangles, instances, culling counts, GL errors and warnings added up."""
    out = stats[0]
    for extra in stats[1:]:
        for name in ("draw_calls", "triangles", "instances", "culled_geometry", "culled_triangles",
                     "culled_nodes", "cull_tested"):
            setattr(out, name, getattr(out, name) + getattr(extra, name))
        out.gl_errors += extra.gl_errors
        out.warnings += [w for w in extra.warnings if w not in out.warnings]
    return out
