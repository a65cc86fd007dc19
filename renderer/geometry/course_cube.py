"""The course appendix's colour cube (4.2.1, ``drawGLColorCube(dia)``), as a ``MeshData``.

Eight shared corners at +-``dia`` (``dia`` is the half edge: the course calls it with 0.5 for
a unit cube), coloured red where z > 0, green where x > 0 and blue where y > 0, drawn the way
the appendix draws them: the four sides as the quad strip 0 1 2 3 4 5 6 7 0 1, then the top and
bottom quads.  ``renderer.geometry.primitives`` registers it as ``course_color_cube``.
"""

from __future__ import annotations

import math

import numpy as np

from .mesh import MeshData

__all__ = ["COURSE_CUBE_CORNERS", "course_color_cube"]


# the appendix's vertices[8] (times dia) and colours[8], in its order
COURSE_CUBE_CORNERS = (
    ((-1, 1, 1), (1.0, 0.0, 1.0), "magenta"), ((-1, -1, 1), (1.0, 0.0, 0.0), "red"),
    ((1, 1, 1), (1.0, 1.0, 1.0), "white"), ((1, -1, 1), (1.0, 1.0, 0.0), "yellow"),
    ((1, 1, -1), (0.0, 1.0, 1.0), "cyan"), ((1, -1, -1), (0.0, 1.0, 0.0), "green"),
    ((-1, 1, -1), (0.0, 0.0, 1.0), "blue"), ((-1, -1, -1), (0.0, 0.0, 0.0), "black"),
)


def course_color_cube(dia: float = 0.5) -> MeshData:
    """The appendix's ``drawGLColorCube(dia)``: eight shared corners at +-``dia`` (the half
    edge; the course calls it with 0.5), the sides as the quad strip 0 1 2 3 4 5 6 7 0 1, then
    the quads 0 2 4 6 and 1 3 5 7.  The course's bottom quad 1 3 5 7 winds clockwise seen from
    outside (a back face); it is reversed here so that every face is a front face.  The normal
    at each corner is the average of its three faces' (equation 1.80)."""
    corners = np.array([c for c, _, _ in COURSE_CUBE_CORNERS], dtype=np.float64)
    pos = corners * dia
    colours = np.array([c for _, c, _ in COURSE_CUBE_CORNERS])
    strip = [0, 1, 2, 3, 4, 5, 6, 7, 0, 1]
    quads = [(strip[i], strip[i + 1], strip[i + 3], strip[i + 2]) for i in range(0, 8, 2)]
    quads += [(0, 2, 4, 6), (7, 5, 3, 1)]
    tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    edges = sorted({tuple(sorted(e)) for q in quads for e in zip(q, q[1:] + q[:1], strict=True)})
    nrm = corners / math.sqrt(3.0)
    uv = (corners[:, :2] + 1) / 2
    return MeshData(pos, tris, nrm, uv, colors=colours, edges=edges, name=f"course_color_cube({dia:g})")
