"""The Geometry panel (primitive parameters, the imported file, its colour, own material and
own texture) and the Material panel (presets and the four colours with shininess).

A geometry's own material and own texture are not nodes of the scene (``scene.find`` does not
know them), so their panels edit them through an editor that turns each edit into an edit of
the geometry (``_OwnEditor``): one undo step, named after the geometry."""

from __future__ import annotations

from PySide6.QtCore import QSignalBlocker
from PySide6.QtWidgets import QCheckBox, QHBoxLayout, QLabel, QLineEdit, QVBoxLayout, QWidget

from renderer.geometry import PRIMITIVES
from renderer.scene import MATERIAL_PRESETS

from ..controls import IntEdit, NumberEdit
from ..image_drop import new_own_texture
from ..inputs import Combo
from ..inspector import FieldsPanel, compact_form
from ..ranges import int_param_range, param_range
from .base import Panel, note_label
from .texture import TexturePanel

__all__ = ["GeometryPanel", "MaterialPanel", "effective_state", "NORMALS_FIELDS"]

NORMALS_FIELDS = ("normals", "crease_angle", "flip_normals")


def effective_state(scene, node, names=("lighting", "color_material")) -> dict:
    """The values of render-state ``names`` where ``node`` is drawn (its first path): the scene
    settings, then each enclosing RenderState that sets them, as the render list resolves them."""
    out = {n: getattr(scene.settings, n) for n in names}
    paths = scene.paths(node) if node in scene else []
    for anc in paths[0][:-1] if paths else ():
        if anc.kind == "render_state":
            for n in names:
                v = getattr(anc, n)
                if v is not None:
                    out[n] = v
    return out


def _material_in_scope(scene, geometry):
    if geometry.material is not None:
        return "its own material"
    paths = scene.paths(geometry) if geometry in scene else []
    for anc in reversed(paths[0][:-1] if paths else ()):
        if anc.kind == "material":
            return f"material '{anc.name}'"
    return "OpenGL's default material"


class GeometryPanel(Panel):
    skip_fields = ()  # fields a subclass edits with controls of its own (a Shape's vertices)

    def __init__(self, *a):
        super().__init__(*a)
        g = self.node
        self.fields = self.add(FieldsPanel(g, self.editor, self.report,
                                           skip=NORMALS_FIELDS + tuple(self.skip_fields)))
        self.color_note = note_label()
        self.fields.form.addRow("", self.color_note)
        self.info = QLabel()
        self.info.setWordWrap(True)
        self.add(self.info)
        # the normals drawn (course 1.6: equation 1.80, weights, crease, flip); Edit > Normals
        # does the same for a whole selection
        self.normals = self.normals_note = None
        if g.takes_normals:  # (a Shape's vertices give their own normals)
            self.normals = self.add(FieldsPanel(g, self.editor, self.report, fields=NORMALS_FIELDS),
                                    "Normals")
            self.normals_note = note_label()
            self.normals.form.addRow("", self.normals_note)
        self.source = None
        if g.source:
            self.source = QLineEdit(str(g.source))
            self.source.setReadOnly(True)
            self.source.setToolTip(f"imported from {g.source}")
            self.source.setCursorPosition(0)
            row = QWidget()
            h = QHBoxLayout(row)
            h.setContentsMargins(0, 0, 0, 0)
            h.addWidget(QLabel("file"))
            h.addWidget(self.source, 1)
            self.add(row)
        self.params = {}
        if g.primitive is not None and PRIMITIVES[g.primitive][1]:
            box = QWidget()
            form = compact_form(box)
            for name, (default, check) in PRIMITIVES[g.primitive][1].items():
                if isinstance(default, int):
                    c = IntEdit(*int_param_range(check))
                else:
                    c = NumberEdit(rng=param_range(name))
                c.edited.connect(
                    lambda v, k, n=name: self.guard(lambda: self.editor.set_params(g, {n: v}, merge=k))
                )
                form.addRow(name, c)
                self.params[name] = c
            self.add(box, f"Primitive: {g.primitive.replace('_', ' ')}")
        self.own = QCheckBox("its own material (getMaterial())")
        self.own.setToolTip("the course's Primitive::getMaterial(): a material only this geometry uses")
        self.own.toggled.connect(lambda on: self.guard(lambda: self.editor.set_own_material(g, on)))
        self.add(self.own)
        self.mat_box = QWidget()
        self.mat_lay = QVBoxLayout(self.mat_box)
        self.mat_lay.setContentsMargins(0, 0, 0, 0)
        self.add(self.mat_box)
        self._mat_panel = None
        self.own_texture = QCheckBox("its own texture")
        self.own_texture.setToolTip("a texture only this geometry uses; it beats a Texture node "
                                    "above it (drop an image file on the geometry to set one)")
        self.own_texture.toggled.connect(lambda on: self.guard(lambda: self._set_own_texture(on)))
        self.add(self.own_texture)
        self.tex_box = QWidget()
        self.tex_lay = QVBoxLayout(self.tex_box)
        self.tex_lay.setContentsMargins(0, 0, 0, 0)
        self.add(self.tex_box)
        self._tex_panel = None
        self.finish()

    def _set_own_texture(self, on: bool) -> None:
        g = self.node

        paths = self.scene.paths(g) if g in self.scene else []
        # the new texture starts as the one in scope: env mode, texgen and the texture matrix
        # are texture-unit state in OpenGL, which binding another texture keeps
        new = new_own_texture(g, paths[0] if paths else None) if on else None

        def change(n):
            n.texture = new
        if on == (g.texture is not None):
            return
        self.editor.edit(g, change, f"Give {g.name} its own texture" if on
                         else f"Remove {g.name}'s own texture")

    def _color_note(self) -> str:
        g = self.node
        if g.mesh.colors is not None:
            return "not drawn: the mesh has its own vertex colours"
        st = effective_state(self.scene, g)
        if st["lighting"] and not st["color_material"]:
            return (f"not drawn while lighting is on: {_material_in_scope(self.scene, g)} gives "
                    "the colour. This is the glColor used with lighting off or colour material on.")
        return "drawn: " + ("colour material is on" if st["lighting"] else "lighting is off")

    def _normals_note(self) -> str:
        g = self.node
        method = g.normals_method
        text = {None: "the mesh's own normals", "average": "equation 1.80: the mean of the faces' "
                "normals at each vertex", "area": "weighted by the faces' areas",
                "angle": "weighted by the faces' corner angles", "face": "one normal per face (flat)"}
        out = ("auto: " if g.normals == "auto" else "") + text[method]
        if method not in (None, "face") and g.crease_angle < 180:
            out += f"; sharp where faces meet at more than {g.crease_angle:g} degrees"
        if g.flip_normals:
            out += "; flipped (inside out)"
        if g.base_mesh.mode == "triangles" and g.base_mesh.normals is None and method is None:
            out += " (none: lighting is off for it)"
        return out

    def refresh(self):
        super().refresh()
        g = self.node
        m = g.mesh
        self.info.setText(f"{m.vertex_count:,} vertices, {m.triangle_count:,} triangles")
        if self.normals_note is not None:
            self.normals_note.setText(self._normals_note())
        self.color_note.setText(self._color_note())
        if self.source is not None and self.source.text() != str(g.source):
            self.source.setText(str(g.source))
        for n, c in self.params.items():
            c.set_value(g.params[n])
        for box, own in ((self.own, g.material), (self.own_texture, g.texture)):
            with QSignalBlocker(box):
                box.setChecked(own is not None)
        self._mat_panel = self._own_panel(self._mat_panel, g.material, MaterialPanel, "material",
                                          self.mat_lay)
        self._tex_panel = self._own_panel(self._tex_panel, g.texture, TexturePanel, "texture",
                                          self.tex_lay)

    def _own_panel(self, panel, node, cls, attr, lay):
        """The sub-panel of the own ``attr`` (``node``, or None): made, replaced, dropped or
        refreshed as the node now is."""
        if panel is not None and panel.node is node:
            panel.refresh()
            return panel
        if panel is not None:
            panel.setParent(None)
            panel = None
        if node is not None:
            panel = cls(node, _OwnEditor(self.editor, self.node, attr), self.report, self.scene)
            lay.addWidget(panel)
        return panel


def _fields(values) -> str:
    return ", ".join(k.replace("_", " ") for k in values)


class _OwnEditor:
    """Edits of a geometry's own material or texture (``attr``) are edits of the geometry (one
    undo snapshot, which holds the own material or texture too)."""

    def __init__(self, editor, geometry, attr="material"):
        self.editor, self.geometry, self.attr = editor, geometry, attr

    def set_fields(self, node, values, text="", merge=None):
        self.editor.edit(
            self.geometry,
            lambda g: getattr(g, self.attr).set_fields(**values),
            self._named(text or f"Edit {self.geometry.name} {self.attr} {_fields(values)}"),
            merge,
        )

    def _named(self, text: str) -> str:
        """The History entry names the geometry (its material's name may not say it)."""
        name = self.geometry.name
        return text if name in text else f"{name} {self.attr}: {text}"

    def edit(self, node, change, text, merge=None):
        self.editor.edit(self.geometry, lambda g: change(getattr(g, self.attr)), self._named(text),
                         merge)


_OwnMaterialEditor = _OwnEditor  # the name it had when only the material was own


CUSTOM = "(custom)"


def matching_preset(material) -> str:
    """The preset whose ambient, diffuse, specular and shininess ``material`` has (to 1e-6), or
    ``CUSTOM``."""

    def close(a, b):
        a = a if isinstance(a, tuple | list) else (a,)
        b = b if isinstance(b, tuple | list) else (b,)
        return len(a) == len(b) and all(abs(float(x) - float(y)) <= 1e-6 for x, y in zip(a, b, strict=True))

    have = (material.ambient, material.diffuse, material.specular, material.shininess)
    for name, values in MATERIAL_PRESETS.items():
        if all(close(h, v) for h, v in zip(have, values, strict=True)):
            return name
    return CUSTOM


class MaterialPanel(Panel):
    """Presets and the colours; the preset combo shows the preset the material's values match
    (``(custom)`` when none does), after every refresh, undo included."""

    def __init__(self, *a):
        super().__init__(*a)
        m = self.node
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(4, 0, 4, 0)
        h.addWidget(QLabel("preset"))
        self.presets = Combo(8)
        self.presets.addItem(CUSTOM)
        self.presets.addItems(list(MATERIAL_PRESETS))
        self.presets.activated.connect(self._preset)
        h.addWidget(self.presets, 1)
        self.add(row)
        self.fields = self.add(FieldsPanel(m, self.editor, self.report, skip=("pbr",)))
        self.face_note = note_label()
        self.fields.form.addRow("", self.face_note)
        self.pbr_note = note_label()  # an imported glTF material's own values (Material.pbr)
        self.fields.form.addRow("", self.pbr_note)
        self.finish()

    def _pbr_note(self) -> str:
        """What an imported glTF material was, and what export does with it."""
        from renderer.interchange.pbr import imported_factors, written_back

        f = imported_factors(self.node)
        if f is None:
            return ""
        base = ", ".join(f"{v:.3g}" for v in f["baseColorFactor"])
        kept = ("export writes these back unchanged" if written_back(self.node) else
                "edited since: export maps the colours above instead")
        return (f"glTF metallic-roughness: base colour ({base}), metallic {f['metallicFactor']:.3g}, "
                f"roughness {f['roughnessFactor']:.3g}; shown as the Blinn-Phong colours above; "
                f"{kept}")

    def _face_note(self) -> str:
        """What ``face`` does here: a back material is drawn only with two-sided lighting."""
        m = self.node
        target = m._owner if m._owner is not None else m
        two = effective_state(self.scene, target, ("two_sided",))["two_sided"] if self.scene else False
        if m.face == "front_and_back":
            side = "front and back faces"
        else:
            side = f"{m.face} faces only (glMaterial(GL_{m.face.upper()}))"
        if m.face != "front" and not two:
            return (f"{side}; back faces are lit with the front material while two-sided "
                    "lighting is off (render state: two sided)")
        return side + ("; two-sided lighting is on" if two else "")

    def _preset(self, i):
        name = self.presets.itemText(i)
        if i <= 0 or name == matching_preset(self.node):
            self.refresh()
            return
        a, d, s, sh = MATERIAL_PRESETS[name]
        self.guard(
            lambda: self.editor.set_fields(
                self.node,
                {"ambient": a, "diffuse": d, "specular": s, "shininess": sh},
                f"Set {self.node.name} preset {name}",
            )
        )
        self.refresh()

    def refresh(self):
        super().refresh()
        with QSignalBlocker(self.presets):
            self.presets.setCurrentText(matching_preset(self.node))
        self.face_note.setText(self._face_note())
        text = self._pbr_note()
        self.pbr_note.setText(text)
        self.pbr_note.setVisible(bool(text))
