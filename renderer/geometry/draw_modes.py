"""OpenGL's ten primitive types (the course's section 1.3.1) as the triangles, lines and points
a core profile draws.

A core profile has no ``GL_QUADS``, ``GL_QUAD_STRIP`` or ``GL_POLYGON``, and Frustum draws every
mesh indexed as independent triangles, lines or points.  This module turns a vertex list and a
draw mode into those, in exactly the order and with exactly the vertex order OpenGL (and Mesa's
fixed function, which is the reference) uses, so that what the shaders draw is what
``glBegin(mode) ... glEnd()`` draws, pixel for pixel:

* every triangle lists its *provoking vertex* last (the vertex whose colour a flat-shaded
  primitive takes; OpenGL's default ``GL_LAST_VERTEX_CONVENTION``), keeping the winding OpenGL
  gives the primitive (so front and back faces are the same);
* a triangle strip's odd triangles are ``(i+1, i, i+2)``, a fan's are ``(0, i+1, i+2)``;
* a quad ``(0, 1, 2, 3)`` is split as Mesa splits it, which depends on the shading model (seen
  in Mesa's compatibility context on llvmpipe, and pixel-tested): smooth shaded and filled
  along the diagonal from 0 to 2, ``(0, 1, 2), (0, 2, 3)``; flat shaded, or with a face in line
  or point mode (Mesa's draw module decomposes it then), along the diagonal from 1 to 3,
  ``(0, 1, 3), (1, 2, 3)``, so that both triangles end with the quad's provoking vertex 3.  A
  non-planar or concave quad therefore folds where Mesa folds it.  A quad strip's quad
  ``(2i, 2i+1, 2i+3, 2i+2)`` is ``(2i+2, 2i, 2i+3), (2i, 2i+1, 2i+3)`` either way;
* a polygon is a fan from vertex 0, each triangle ``(i+1, i+2, 0)``: vertex 0 is its provoking
  vertex (OpenGL flat-shades a polygon with its *first* vertex), and a concave polygon is
  filled wrongly the way OpenGL fills it (the fan covers the notch; figure 1.6);
* line strips and loops become independent segments ``(i, i+1)`` (and ``(n-1, 0)`` closing a
  loop), each with its provoking vertex last as OpenGL has it;
* incomplete primitives are dropped as OpenGL drops them (a third vertex of ``GL_LINES``, the
  last two of seven ``GL_QUADS`` vertices, a polygon of two vertices).

``polygon_edges`` gives the edges ``glPolygonMode(GL_LINE)`` draws: each polygon's outline with
the edges inside a quad or polygon left out (Mesa's edge flags), so a wireframe quad has no
diagonal.  Nothing here imports GL or Qt.
"""

from __future__ import annotations

import numpy as np

__all__ = ["DRAW_MODES", "GL_NAMES", "VERTEX_COLUMNS", "primitive_kind", "triangles", "lines",
           "points", "polygon_edges", "edge_provoking", "edge_triangles", "primitive_count",
           "shape_mesh",
           "check_vertices"]

DRAW_MODES = ("points", "lines", "line_strip", "line_loop", "triangles", "triangle_strip",
              "triangle_fan", "quads", "quad_strip", "polygon")
GL_NAMES = {m: "GL_" + m.upper() for m in DRAW_MODES}
# one vertex: position, colour (RGBA), normal, texture coordinate
VERTEX_COLUMNS = ("x", "y", "z", "r", "g", "b", "a", "nx", "ny", "nz", "u", "v")

_POINTS = ("points",)
_LINES = ("lines", "line_strip", "line_loop")


def _check_mode(mode: str) -> str:
    if mode not in DRAW_MODES:
        raise ValueError(f"unknown draw mode {mode!r} (known: {', '.join(DRAW_MODES)})")
    return mode


def primitive_kind(mode: str) -> str:
    """``"points"``, ``"lines"`` or ``"triangles"``: what ``mode`` rasterises as."""
    _check_mode(mode)
    return "points" if mode in _POINTS else "lines" if mode in _LINES else "triangles"


def _empty(cols: int) -> np.ndarray:
    return np.zeros((0, cols), dtype=np.int64)


def triangles(mode: str, n: int, flat: bool = False) -> np.ndarray:
    """``(M, 3)`` vertex indices of the triangles ``mode`` makes of ``n`` vertices, in OpenGL's
    order, each with its provoking vertex last (empty for point and line modes); ``flat``: as
    Mesa splits quads for flat shading or an unfilled face (the only mode whose split varies)."""
    _check_mode(mode)
    i = np.arange(max(n - 2, 0))
    if mode == "triangles":
        return np.arange(n - n % 3).reshape(-1, 3)
    if mode == "triangle_strip":
        odd = i % 2 == 1
        return np.stack([np.where(odd, i + 1, i), np.where(odd, i, i + 1), i + 2], axis=1)
    if mode == "triangle_fan":
        return np.stack([np.zeros_like(i), i + 1, i + 2], axis=1)
    if mode == "polygon":
        return np.stack([i + 1, i + 2, np.zeros_like(i)], axis=1)
    if mode == "quads":
        q = np.arange(n // 4) * 4
        if not flat:
            return np.stack([np.stack([q, q + 1, q + 2], 1), np.stack([q, q + 2, q + 3], 1)],
                            axis=1).reshape(-1, 3)
        return np.stack([np.stack([q, q + 1, q + 3], 1), np.stack([q + 1, q + 2, q + 3], 1)],
                        axis=1).reshape(-1, 3)
    if mode == "quad_strip":
        q = np.arange(max(n // 2 - 1, 0)) * 2
        return np.stack([np.stack([q + 2, q, q + 3], 1), np.stack([q, q + 1, q + 3], 1)],
                        axis=1).reshape(-1, 3)
    return _empty(3)


def lines(mode: str, n: int) -> np.ndarray:
    """``(M, 2)`` segments of a line mode, in order, provoking vertex last (empty otherwise)."""
    _check_mode(mode)
    if mode == "lines":
        return np.arange(n - n % 2).reshape(-1, 2)
    if mode == "line_strip" and n >= 2:
        i = np.arange(n - 1)
        return np.stack([i, i + 1], axis=1)
    if mode == "line_loop" and n >= 2:
        i = np.arange(n)
        return np.stack([i, (i + 1) % n], axis=1)
    return _empty(2)


def points(mode: str, n: int) -> np.ndarray:
    """``(M, 1)``: every vertex for ``GL_POINTS`` (empty otherwise)."""
    _check_mode(mode)
    return np.arange(n).reshape(-1, 1) if mode == "points" else _empty(1)


def polygon_edges(mode: str, n: int) -> np.ndarray:
    """``(M, 2)`` edges ``glPolygonMode(GL_LINE)`` draws for a polygon mode: every triangle's
    three edges for triangles, strips and fans; each quad's or polygon's outline (its
    boundary, in its vertex order) for quads, quad strips and polygons.  Empty otherwise."""
    _check_mode(mode)
    if mode in ("triangles", "triangle_strip", "triangle_fan"):
        t = triangles(mode, n)
        return np.stack([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]], axis=1).reshape(-1, 2)
    if mode == "quads":
        q = np.arange(n // 4)[:, None] * 4 + np.array([0, 1, 2, 3])
    elif mode == "quad_strip":
        q = np.arange(max(n // 2 - 1, 0))[:, None] * 2 + np.array([0, 1, 3, 2])
    elif mode == "polygon" and n >= 3:
        q = np.arange(n)[None, :]
    else:
        return _empty(2)
    return np.stack([q, np.roll(q, -1, axis=1)], axis=2).reshape(-1, 2)


def edge_provoking(mode: str, n: int) -> np.ndarray:
    """For each edge of ``polygon_edges`` (quads, quad strips, polygons), the provoking vertex
    of its polygon: the colour flat shading gives the whole outline (quad ``i``: ``4i+3``; a
    quad strip's quad ``i``: ``2i+3``; a polygon: vertex 0)."""
    _check_mode(mode)
    if mode == "quads":
        return np.repeat(np.arange(n // 4) * 4 + 3, 4)
    if mode == "quad_strip":
        return np.repeat(np.arange(max(n // 2 - 1, 0)) * 2 + 3, 4)
    if mode == "polygon" and n >= 3:
        return np.zeros(n, dtype=np.int64)
    return np.zeros(0, dtype=np.int64)


def edge_triangles(mode: str, n: int, flat: bool = False) -> np.ndarray:
    """For each edge of ``polygon_edges`` (quads, quad strips, polygons), the index of the
    triangle of ``triangles(mode, n, flat)`` that draws it (Mesa's edge flags): with one face
    drawn in line mode, an edge is drawn when that triangle faces that way."""
    _check_mode(mode)
    if mode == "quads":
        own = (0, 1, 1, 0) if flat else (0, 0, 1, 1)
        return (np.arange(n // 4)[:, None] * 2 + np.array(own)).reshape(-1)
    if mode == "quad_strip":  # edges (0, 1), (1, 3), (3, 2), (2, 0) of quad i
        return (np.arange(max(n // 2 - 1, 0))[:, None] * 2 + np.array([1, 1, 0, 0])).reshape(-1)
    if mode == "polygon" and n >= 3:  # triangle i is (i+1, i+2, 0)
        return np.concatenate([[0], np.arange(n - 2), [n - 3]])
    return np.zeros(0, dtype=np.int64)


def primitive_count(mode: str, n: int) -> int:
    """How many primitives OpenGL draws: points, segments, triangles, quads or polygons."""
    kind = primitive_kind(mode)
    if kind == "points":
        return n
    if kind == "lines":
        return len(lines(mode, n))
    if mode == "quads":
        return n // 4
    if mode == "quad_strip":
        return max(n // 2 - 1, 0)
    if mode == "polygon":
        return int(n >= 3)
    return len(triangles(mode, n))


def check_vertices(value, label="vertices") -> tuple:
    """A vertex list as a tuple of 12-float tuples (``VERTEX_COLUMNS``); a row of 3 (a position)
    gets white, a zero normal and uv (0, 0).  Anything else is a one-line ``ValueError``."""
    if isinstance(value, str | bytes) or not hasattr(value, "__len__"):
        raise ValueError(f"{label}: expected a list of vertices, got {value!r:.60}")
    out = []
    for k, row in enumerate(value):
        if isinstance(row, str | bytes) or not hasattr(row, "__len__") or len(row) not in (3, 12):
            raise ValueError(f"{label}: vertex {k} must have 3 or 12 numbers "
                             f"({', '.join(VERTEX_COLUMNS)}), got {row!r:.60}")
        if any(isinstance(x, bool | str | bytes) for x in row):
            raise ValueError(f"{label}: vertex {k} has a value that is not a number: {row!r:.60}")
        try:
            r = tuple(float(x) for x in row)
        except (TypeError, ValueError, OverflowError):
            raise ValueError(f"{label}: vertex {k} has a value that is not a number: {row!r:.60}") from None
        if not all(np.isfinite(r)):
            raise ValueError(f"{label}: vertex {k} contains NaN or infinity")
        if len(r) == 3:  # OpenGL's initial current colour, normal (0, 0, 1) and uv
            r = r + (1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0)
        out.append(r)
    if len(out) > MAX_VERTICES:
        raise ValueError(f"{label}: {len(out):,} vertices, more than the limit of {MAX_VERTICES:,}")
    return tuple(out)


MAX_VERTICES = 100_000


def shape_mesh(mode: str, vertices, name: str = "shape", flat: bool = False,
               flat_outline: bool | None = None):
    """The ``MeshData`` that draws ``vertices`` (rows of ``VERTEX_COLUMNS``) as ``mode`` does:
    triangles (a quad's or polygon's outline, ``polygon_edges``, as its wireframe, with
    ``edge_faces`` saying which triangle draws each edge), lines or points, with per-vertex
    colours, normals and uvs.  ``flat``: quads split as for flat shading (``triangles``);
    ``flat_outline`` (default ``flat``): each outline edge joins copies of its vertices with
    its polygon's provoking colour and normal, as flat shading colours an outline."""
    if flat_outline is None:
        flat_outline = flat
    from .mesh import MeshData

    kind = primitive_kind(mode)
    v = np.asarray(check_vertices(vertices), dtype=np.float64).reshape(-1, 12)
    n = len(v)
    if kind == "triangles":
        idx = triangles(mode, n, flat)
    else:
        idx = (points if kind == "points" else lines)(mode, n)
    # a triangle's wireframe is glPolygonMode(GL_LINE) on it (culled with it, flat-shaded with
    # its provoking vertex); quads and polygons need their outlines, without the diagonals
    edges = polygon_edges(mode, n) if mode in ("quads", "quad_strip", "polygon") else None
    if flat_outline and edges is not None and len(edges):
        # flat shading colours a polygon's whole outline with its provoking vertex: each edge
        # joins copies of its ends with the provoking vertex's colour and normal (an edge drawn
        # as a line would take its own last vertex's).  Lit, the copy is lit where it is, not
        # at the provoking vertex: with a positional light or a local viewer a flat-shaded lit
        # outline is not OpenGL's (unlit, or with directional light only, it is)
        k = len(edges)
        ends = v[edges.reshape(-1)].copy()  # both ends: a point drawn for an edge is its start
        ends[:, 3:10] = np.repeat(v[edge_provoking(mode, n)][:, 3:10], 2, axis=0)
        edges = n + np.arange(2 * k).reshape(k, 2)
        v = np.vstack([v, ends])
    mesh = MeshData(v[:, 0:3], idx, normals=v[:, 7:10], uvs=v[:, 10:12], colors=v[:, 3:7],
                    mode=kind, edges=edges, name=name)
    if edges is not None:  # which triangle draws each edge (renderer.gl.face_edges)
        mesh.edge_faces = edge_triangles(mode, n, flat)
        mesh.edge_faces.flags.writeable = False
    return mesh
