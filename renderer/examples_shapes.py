"""The shapes tutor: OpenGL's ten primitive types side by side (the course's section 1.3.1,
figures 1.5 and 1.7), and figure 1.6's polygons that OpenGL does not draw correctly.

Each shape is a ``Shape`` node (``renderer.scene.shape``): a ``glBegin(mode)`` block with a
colour per vertex, drawn as OpenGL orders and triangulates it (``renderer.geometry.draw_modes``).
Besides the ten modes the tutor shows figure 1.6's cases: a concave polygon (``GL_POLYGON`` is
a fan from its first vertex, so the notch is filled), a non-simple polygon (a pentagram: the
fan's triangles overlap and turn their backs), and a non-planar quad (Mesa folds it along the
diagonal from vertex 1 to vertex 3); then flat shading's provoking vertices (a polygon takes its
first vertex's colour, a strip each triangle's last) and a band drawn with
``glPolygonMode(GL_FRONT, GL_FILL)`` and ``glPolygonMode(GL_BACK, GL_LINE)``.

``SHAPES`` lists the entries (name, mode, vertices, node fields, shading, rotation); the tests
draw each one against Mesa's fixed function.  Registered in ``renderer.examples.EXAMPLES`` as
``"shapes"``.
"""

from __future__ import annotations

import math

from .scene import Camera, Group, RenderState, Scene, Shape, Transform

__all__ = ["example_shapes", "SHAPES", "make_shape", "vertex"]

_PALETTE = ((1.0, 0.2, 0.2), (1.0, 0.8, 0.1), (0.2, 0.9, 0.3), (0.1, 0.8, 1.0), (0.3, 0.3, 1.0),
            (0.9, 0.3, 1.0), (1.0, 0.55, 0.1), (0.9, 0.9, 0.9))


def vertex(x, y, z=0.0, k=0) -> tuple:
    """One vertex row: position, the ``k``-th palette colour, normal +z, uv from x and y."""
    x, y, z = (round(float(c), 6) + 0.0 for c in (x, y, z))  # (no -0.0 or 1e-17 in the table)
    r, g, b = _PALETTE[k % len(_PALETTE)]
    return (float(x), float(y), float(z), r, g, b, 1.0, 0.0, 0.0, 1.0, (x + 1) / 2, (y + 1) / 2)


def _ring(n, radius=0.9, start=90.0):
    return [(radius * math.cos(math.radians(start + 360.0 * i / n)),
             radius * math.sin(math.radians(start + 360.0 * i / n))) for i in range(n)]


def _rows(points):
    return tuple(vertex(*p, k=k) if len(p) == 3 else vertex(p[0], p[1], 0.0, k)
                 for k, p in enumerate(points))


def _band(segments=12, radius=0.8, height=0.6):
    """A quad strip around a cylinder: (top, bottom) pairs, counter-clockwise from outside."""
    pts = []
    for i in range(segments + 1):
        a = 2 * math.pi * i / segments
        x, z = round(radius * math.sin(a), 6), round(radius * math.cos(a), 6)
        pts += [(x, height, z), (x, -height, z)]
    return tuple(vertex(x, y, z, k=(k // 2) % 2 * 3) for k, (x, y, z) in enumerate(pts))


# name -> (draw mode, vertices, Shape fields, shading, rotation in degrees)
SHAPES = {
    "GL_POINTS": ("points", _rows(_ring(8)), {"point_size": 6.0}, None, None),
    "GL_LINES": ("lines", _rows([(-0.9, -0.8), (-0.3, 0.8), (-0.1, -0.8), (0.4, 0.8), (0.6, -0.8),
                                 (0.9, 0.8), (0.95, 0.0)]), {"line_width": 3.0}, None, None),
    "GL_LINE_STRIP": ("line_strip", _rows([(-0.9, -0.8), (-0.45, 0.8), (0.0, -0.8), (0.45, 0.8),
                                           (0.9, -0.8)]), {"line_width": 3.0}, None, None),
    "GL_LINE_LOOP": ("line_loop", _rows(_ring(5)), {"line_width": 3.0}, None, None),
    "GL_TRIANGLES": ("triangles", _rows([(-0.9, -0.8), (0.1, -0.8), (-0.4, 0.8), (0.0, 0.8),
                                         (0.4, -0.8), (0.9, 0.8), (0.5, 0.5)]), {}, None, None),
    "GL_TRIANGLE_STRIP": ("triangle_strip", _rows([(-0.9, 0.7), (-0.9, -0.7), (-0.3, 0.8),
                                                   (-0.3, -0.6), (0.3, 0.7), (0.3, -0.8),
                                                   (0.9, 0.6), (0.9, -0.7)]), {}, None, None),
    "GL_TRIANGLE_FAN": ("triangle_fan", _rows([(0.0, -0.6)] + _ring(6, 0.9, 0.0)[:5]), {}, None, None),
    "GL_QUADS": ("quads", _rows([(-0.9, -0.7), (-0.1, -0.8), (-0.1, 0.7), (-0.9, 0.8), (0.1, -0.5),
                                 (0.9, -0.8), (0.8, 0.6), (0.2, 0.8), (0.5, 0.9)]), {}, None, None),
    "GL_QUAD_STRIP": ("quad_strip", _rows([(-0.9, 0.7), (-0.9, -0.7), (-0.3, 0.8), (-0.3, -0.6),
                                           (0.3, 0.7), (0.3, -0.8), (0.9, 0.6), (0.9, -0.7),
                                           (0.95, 0.0)]), {}, None, None),
    "GL_POLYGON": ("polygon", _rows(_ring(6)), {}, None, None),
    # figure 1.6: what GL_POLYGON does with a polygon that is not simple, convex and flat
    "concave GL_POLYGON (figure 1.6b)": ("polygon", _rows(
        [(-0.9, 0.8), (-0.9, -0.8), (0.9, -0.8), (0.9, 0.8), (0.35, 0.8), (0.35, -0.3),
         (-0.35, -0.3), (-0.35, 0.8)]), {}, None, None),
    "non-simple GL_POLYGON (figure 1.6c)": ("polygon", _rows(
        [_ring(5)[i] for i in (0, 2, 4, 1, 3)]), {}, None, None),
    "non-planar GL_QUADS": ("quads", _rows([(-0.8, -0.8, 0.5), (0.8, -0.8, -0.5), (0.8, 0.8, 0.5),
                                            (-0.8, 0.8, -0.5)]), {}, None, (-35.0, 25.0, 0.0)),
    "flat GL_POLYGON (first vertex)": ("polygon", _rows(_ring(6)), {}, "flat", None),
    "flat GL_TRIANGLE_STRIP (last vertex)": ("triangle_strip", _rows(
        [(-0.9, 0.7), (-0.9, -0.7), (-0.3, 0.8), (-0.3, -0.6), (0.3, 0.7), (0.3, -0.8), (0.9, 0.6),
         (0.9, -0.7)]), {}, "flat", None),
    "front fill, back line": ("quad_strip", _band(), {"polygon_front": "fill", "polygon_back": "line"},
                              None, (25.0, 0.0, 0.0)),
}


def make_shape(name: str) -> Shape:
    """The ``Shape`` of ``SHAPES[name]`` (named after the entry)."""
    mode, rows, fields, _shading, _rot = SHAPES[name]
    return Shape(mode, rows, name, **fields)


def example_shapes() -> Scene:
    """OpenGL's ten primitive types, figure 1.6's concave, non-simple and non-planar polygons,
    flat shading's provoking vertices and a band with its back faces in line mode, unlit, in a
    4 x 4 grid."""
    root = Group("Root")
    scene = Scene(root)
    scene.settings.clear_color = (0.1, 0.1, 0.13, 1.0)
    scene.settings.lighting = False
    cam = root.add_child(Camera("Camera", fovy=40, near=1.0, far=40.0, eye=(0.0, 0.0, 17.0),
                                center=(0.0, 0.0, 0.0)))
    scene.active_camera = cam
    step, cols = 2.3, 4
    for k, name in enumerate(SHAPES):
        row, col = divmod(k, cols)
        xyz = ((col - (cols - 1) / 2) * step, ((cols - 1) / 2 - row) * step, 0.0)
        rotation = SHAPES[name][4] or (0.0, 0.0, 0.0)
        parent = root.add_child(Transform(translation=xyz, rotation=rotation, name=f"at {name}"))
        if SHAPES[name][3] is not None:
            parent = parent.add_child(RenderState(f"glShadeModel(GL_{SHAPES[name][3].upper()})",
                                                  shading=SHAPES[name][3]))
        parent.add_child(make_shape(name))
    return scene
