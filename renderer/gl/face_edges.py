"""One face of a quad or polygon in line or point mode: its outline edges (or their first
vertices), chosen by facing each frame.

``glPolygonMode(GL_BACK, GL_LINE)`` with the front faces filled draws the outline of each
back-facing quad or polygon, without the diagonals of its triangulation (Mesa's edge flags).
A core profile has one polygon mode for both faces, so a shape's faces are drawn apart
(``renderer.gl.draw_state``).  Culling the triangles in ``GL_LINE`` mode would pick the right
faces but draw the diagonals; the outline edges (``MeshData.edges``) are lines, which no cull
removes.  So this pass takes the outline edges and keeps, per instance and per frame, those
whose triangle (``MeshData.edge_faces``: the triangle that draws each edge in Mesa's
decomposition) faces the way the group draws (``edge_faces`` in its state: ``"front"`` or
``"back"``), from the sign of the triangle's area in window coordinates as OpenGL decides
facing (counter-clockwise is front).  Shapes are small: the choice is numpy over their
triangles, and one ``GL_LINES`` draw per instance from a streamed index buffer
(``GpuCache.edge_order``).  In point mode a vertex is drawn where an outline edge it starts
is, as Mesa draws the points of a triangle whose edge flag is set.  Triangles crossing the eye
plane (w <= 0 at a corner) are judged by their projected corners, which OpenGL's clipping may
see differently.  Only the main (opaque) pass does this: a translucent shape (blending on) and
the painter's algorithm draw such a face as ``glPolygonMode(GL_LINE)`` (or ``GL_POINT``) on
its culled triangles, the diagonals (or all their corners) included.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL

__all__ = ["wanted", "facing_edges", "draw"]


def wanted(g, st: dict) -> bool:
    """The group draws one face of a mesh with polygon outlines in line or point mode."""
    return (st["polygon_mode"] in ("line", "point") and st.get("edge_faces") in ("front", "back")
            and getattr(g.mesh, "edge_faces", None) is not None)


def facing_edges(mesh, mvp: np.ndarray, face: str) -> np.ndarray:
    """``(k, 2)`` uint32: the outline edges of ``mesh`` whose triangle faces ``face`` under the
    model-view-projection ``mvp`` (a 4 x 4 matrix, column vectors)."""
    p = np.c_[np.asarray(mesh.positions, np.float64), np.ones(mesh.vertex_count)] @ mvp.T
    w = np.where(np.abs(p[:, 3]) < 1e-12, 1e-12, p[:, 3])
    xy = p[:, :2] / w[:, None]
    t = np.asarray(mesh.indices, dtype=np.int64)
    a, b, c = xy[t[:, 0]], xy[t[:, 1]], xy[t[:, 2]]
    area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    keep = area > 0 if face == "front" else area < 0
    return np.ascontiguousarray(mesh.edges[keep[mesh.edge_faces]], dtype=np.uint32)


def draw(frame, g, ib, va, k: int, marking: bool) -> int:
    """Draw each instance's edges facing the group's way (the first ``k`` instances, the
    selected ones, with stencil 1 when ``marking``); returns the number of draw calls."""
    st = g.uniform_state()
    face, points = st["edge_faces"], st["polygon_mode"] == "point"
    inst = np.asarray(g.instances, dtype=np.int64)
    order = frame.marks.get(id(g), (None, 0))[0]
    if order is not None:
        inst = inst[order]
    world = frame.cache.world[inst[:ib.count]]
    vp = np.asarray(frame.projection, np.float64) @ np.asarray(frame.view, np.float64)
    calls = 0
    for j, w in enumerate(world):
        edges = facing_edges(g.mesh, vp @ w, face)
        if points:  # a vertex is drawn where an edge it starts is (Mesa's edge flags)
            edges = np.ascontiguousarray(edges[:, 0])
        if not len(edges):
            continue
        frame.gpu.edge_order(edges)
        if marking:
            GL.glStencilFunc(GL.GL_ALWAYS, 1 if j < k else 0, 0xFF)
        va.point(ib, j)
        GL.glDrawElementsInstanced(GL.GL_POINTS if points else GL.GL_LINES, int(edges.size),
                                   GL.GL_UNSIGNED_INT, None, 1)
        calls += 1
    return calls
