"""The inspector panel of a ``Shape`` (a ``glBegin(mode)`` block): the Geometry panel's rows
(name, colour, own material and texture) with the draw mode, point size, line width and the
front and back polygon modes, what OpenGL makes of the vertices in that mode, and the vertex
table (``widgets.vertex_table``).

The fields are ordinary field controls (each edit one undo step through the editor); the note
under them says how many primitives and triangles the mode makes of the vertices, which vertex
flat shading takes, and where a setting has no effect (a point size on triangles filled).
"""

from __future__ import annotations

from PySide6.QtWidgets import QHBoxLayout, QWidget

from renderer.geometry import draw_modes as dm
from renderer.scene import STATE_DEFAULTS, Shape, fields_of

from .controls import BoolEdit, control_for
from .panels.base import note_label
from .panels.geometry import GeometryPanel
from .vertex_table import VertexTable

__all__ = ["ShapePanel"]

_WHAT = {
    "points": "each vertex a point",
    "lines": "each pair of vertices a segment",
    "line_strip": "segments from each vertex to the next",
    "line_loop": "segments from each vertex to the next, and the last back to the first",
    "triangles": "each three vertices a triangle",
    "triangle_strip": "each vertex with the two before it a triangle",
    "triangle_fan": "vertex 0 with each next two a triangle",
    "quads": "each four vertices a quad, split into two triangles",
    "quad_strip": "each new pair with the pair before a quad",
    "polygon": "one polygon, filled as a fan of triangles from vertex 0 (convex only!)",
}
_UNIT = {"points": "point", "lines": "segment", "triangles": "triangle", "quads": "quad",
         "quad_strip": "quad", "polygon": "polygon"}


_SIZES = {"point_size": "glPointSize for GL_POINTS and polygon mode point (unchecked: inherit)",
          "line_width": "glLineWidth for the line modes and polygon mode line (unchecked: inherit)"}


class ShapePanel(GeometryPanel):
    skip_fields = ("vertices", "point_size", "line_width")

    def __init__(self, node, editor, report, scene, view_state=None):
        super().__init__(node, editor, report, scene, view_state)
        self.sizes = {}
        form = self.fields.form
        at = form.getWidgetPosition(self.fields.controls["draw_mode"])[0] + 1
        for k, (name, tip) in enumerate(_SIZES.items()):
            form.insertRow(at + k, name.replace("_", " "), self._size_row(name, tip))
        self.mode_note = note_label()
        self.fields.form.insertRow(self.fields.form.rowCount(), "", self.mode_note)
        self.table = VertexTable(node, editor, report)
        at = self.lay.indexOf(self.info) + 1
        box = self._boxed(self.table, "Vertices (glBegin order)",
                          "Row n is vertex n: the numbers the triangulation and flat shading's "
                          "provoking vertex refer to.")
        self.lay.insertWidget(at, box)
        self.parts.append(self.table)
        self.refresh()

    def _size_row(self, name: str, tip: str) -> QWidget:
        """A check box (set here, or inherit) and the value, as the RenderState panel has them."""
        holder = QWidget()
        h = QHBoxLayout(holder)
        h.setContentsMargins(0, 0, 0, 0)
        h.setSpacing(3)
        over = BoolEdit()
        over.setToolTip("set here (unchecked: inherit)")
        ctl = control_for(fields_of(Shape)[name].check, name=name)
        ctl.setToolTip(tip)
        node = self.node

        def put(value, merge=None):
            self.guard(lambda: self.editor.set_fields(node, {name: value},
                                                      f"Set {node.name} {name.replace('_', ' ')}", merge))

        over.edited.connect(lambda on, _k: put(ctl.value() if on else None))
        ctl.edited.connect(lambda v, k: put(v, k))
        h.addWidget(over)
        h.addWidget(ctl, 1)
        self.sizes[name] = (over, ctl)
        return holder

    def _boxed(self, widget, title, note):
        from PySide6.QtWidgets import QGroupBox, QVBoxLayout

        box = QGroupBox(title)
        v = QVBoxLayout(box)
        v.setContentsMargins(4, 8, 4, 4)
        v.setSpacing(2)
        v.addWidget(note_label(note))
        v.addWidget(widget)
        return box

    def mode_text(self) -> str:
        """What OpenGL draws of the vertices in this mode, in a sentence or two."""
        g = self.node
        mode, n = g.draw_mode, len(g.vertices)
        count = dm.primitive_count(mode, n)
        unit = _UNIT.get(mode, _UNIT.get(dm.primitive_kind(mode), "triangle"))
        text = f"{dm.GL_NAMES[mode]}: {_WHAT[mode]}. {n} vertices make {count} {unit}{'s' * (count != 1)}"
        kind = dm.primitive_kind(mode)
        if kind == "triangles" and mode not in ("triangles", "triangle_strip", "triangle_fan"):
            text += f" ({len(dm.triangles(mode, n))} triangles)"
        text += "."
        if mode == "lines" and n % 2 or mode == "triangles" and n % 3 or mode == "quads" and n % 4 \
                or mode == "quad_strip" and n > 3 and n % 2:
            text += " The last incomplete primitive is not drawn, as in OpenGL."
        if kind == "triangles":
            if mode == "polygon":
                text += " Flat shading takes vertex 0's colour (a polygon's first vertex)."
            else:
                text += " Flat shading takes each primitive's last vertex."
            if mode == "quads":
                text += (" Mesa splits a quad along 0-2 when smooth shaded and filled, along 1-3 "
                         "when flat shaded or a face is not filled.")
        else:
            text += " Polygon modes apply to polygons only."
        return text

    def refresh(self):
        super().refresh()
        if hasattr(self, "mode_note"):
            self.mode_note.setText(self.mode_text())
            for name, (over, ctl) in self.sizes.items():
                v = getattr(self.node, name)
                over.set_value(v is not None)
                ctl.setEnabled(v is not None)
                ctl.set_value(v if v is not None else STATE_DEFAULTS[name])
