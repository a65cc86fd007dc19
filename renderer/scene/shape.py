"""``Shape``: a geometry given as ``glBegin(mode)`` and a list of vertices (the course's 1.3.1).

A shape keeps what a ``glBegin``/``glEnd`` block says: the draw mode (one of OpenGL's ten
primitive types, ``renderer.geometry.draw_modes.DRAW_MODES``) and the vertices, each a position,
a colour, a normal and a texture coordinate (``glVertex``, ``glColor``, ``glNormal``,
``glTexCoord``).  Its ``mesh`` is what OpenGL makes of them (``draw_modes.shape_mesh``: the
triangles in OpenGL's order with its provoking vertices, Mesa's split of a quad, a polygon's
fan from vertex 0), rebuilt when the mode or a vertex changes.

Besides, a shape has per-node drawing state: ``point_size`` (``glPointSize``), ``line_width``
(``glLineWidth``) and the polygon modes of its front and back faces separately
(``glPolygonMode(GL_FRONT, ...)``, ``glPolygonMode(GL_BACK, ...)``); each ``None`` inherits the
value in scope (``RenderState``).  ``draw_state`` gives them to the render list, which draws the
two faces of a shape whose modes differ as two draws culled one way and the other
(``renderer.gl.draw_state``).

Like ``CSG`` it keeps the kind ``"geometry"`` (everything that draws, picks and bounds a
geometry works on it unchanged) and says what it is in ``file_kind`` (``"shape"`` in files).
"""

from __future__ import annotations

from ..geometry.draw_modes import DRAW_MODES, check_vertices, shape_mesh
from .fields import Field, _meta, choice, number, optional, quote
from .geometry import Geometry
from .node import Node

__all__ = ["Shape", "POLYGON_MODES"]

POLYGON_MODES = ("fill", "line", "point")


def _vertices(value, label):
    return check_vertices(value, str(label))


_meta(_vertices, "vertices")


class Shape(Geometry):
    """Vertices drawn as one of OpenGL's primitive types, with its own point size, line width and
    front and back polygon modes."""

    file_kind = "shape"
    takes_normals = False  # (each vertex gives its normal, as glNormal3f does)
    draw_mode = Field("triangles", choice(*DRAW_MODES), "the primitive type of glBegin(mode)")
    vertices = Field((), _vertices, "x y z, r g b a, nx ny nz, u v per vertex, in glBegin order")
    point_size = Field(None, optional(number(0.0, 64.0, lo_open=True)), "glPointSize (blank: inherit)")
    line_width = Field(None, optional(number(0.0, 64.0, lo_open=True)), "glLineWidth (blank: inherit)")
    polygon_front = Field(None, optional(choice(*POLYGON_MODES)),
                          "glPolygonMode(GL_FRONT, ...) (blank: inherit)")
    polygon_back = Field(None, optional(choice(*POLYGON_MODES)),
                         "glPolygonMode(GL_BACK, ...) (blank: inherit)")

    def __init__(self, draw_mode: str = "triangles", vertices=(), name: str | None = None, *,
                 material=None, texture=None, **kw):
        self._primitive, self._params, self._mesh, self._source = None, {}, None, None
        self._material = self._texture = None
        self._built = None
        Node.__init__(self, name or str(draw_mode).replace("_", " ").capitalize(), draw_mode=draw_mode,
                      vertices=vertices, **kw)
        if material is not None:
            self.material = material
        if texture is not None:
            self.texture = texture

    @classmethod
    def from_values(cls, node_id: str, values: dict, skip=()) -> Shape:
        """The loader's fast path (see ``Node.from_values``)."""
        node = cls.__new__(cls)
        node._primitive, node._params, node._mesh, node._source = None, {}, None, None
        node._material = node._texture = None
        node._built = None
        node._init_bare(node_id)
        node._assign(values, skip)
        return node

    # Geometry's source API does not apply --------------------------------------------------------
    def set_params(self, **params) -> None:
        raise ValueError(f"Shape {quote(self.name)} has no primitive parameters; edit its vertices")

    def set_primitive(self, primitive: str, params: dict | None = None) -> None:
        raise ValueError(f"Shape {quote(self.name)} is drawn from its vertices; it has no primitive")

    def set_mesh(self, mesh, source=None) -> None:
        raise ValueError(f"Shape {quote(self.name)} is drawn from its vertices; it has no mesh of its own")

    def copy_node(self) -> Shape:
        """A copy of this node alone with a new id (its fields and own material and texture)."""
        from .copy import _values, copy_texture
        from .node import new_id
        from .state import Material

        c = Shape.from_values(new_id(), _values(self))
        if self.material is not None:
            c.material = Material.from_values(new_id(), _values(self.material))
        if self.texture is not None:
            c.texture = copy_texture(self.texture)
        return c

    @property
    def mesh(self):
        """The triangles, lines or points OpenGL draws for the vertices in this draw mode
        (smooth shaded: ``mesh_for`` gives the flat-shaded split of quads)."""
        return self.mesh_for("gouraud")

    def mesh_for(self, shading: str, unfilled: bool = False):
        """The mesh drawn with ``shading`` (and ``unfilled``: a face in line or point mode).
        Mesa splits a quad along 1-3 when it is flat shaded or a face is not filled, else along
        0-2 (``draw_modes.triangles``), and flat shaded, a quad's or polygon's outline takes its
        provoking vertex's colour (``draw_modes.shape_mesh``); other modes have one mesh."""
        mode = self.draw_mode
        split = mode == "quads" and (shading == "flat" or unfilled)
        outline = shading == "flat" and mode in ("quads", "quad_strip", "polygon")
        variant = (split, outline)
        key = (mode, self.vertices)
        built = self._built if self._built is not None and self._built[0] == key else (key, {})
        self._built = built
        mesh = built[1].get(variant)
        if mesh is None:
            mesh = built[1][variant] = shape_mesh(mode, self.vertices, name=self.name, flat=split,
                                                  flat_outline=outline)
        return mesh

    def draw_state(self) -> dict:
        """The drawing state this node sets itself (its ``None`` fields inherit): ``point_size``,
        ``line_width``, ``polygon_front``, ``polygon_back``."""
        names = ("point_size", "line_width", "polygon_front", "polygon_back")
        return {k: getattr(self, k) for k in names if getattr(self, k) is not None}

    @classmethod
    def uniform_field(cls, field: str) -> bool:
        """The draw mode and the vertices make a new mesh, and the drawing state splits or joins
        the two faces' draws: all of them rebuild the render list (shapes are small)."""
        if field in ("draw_mode", "vertices", "point_size", "line_width", "polygon_front",
                     "polygon_back"):
            return False
        return super().uniform_field(field)
