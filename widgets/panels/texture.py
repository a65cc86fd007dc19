"""The Texture panel: the image, and every parameter of the course's section 3.2, grouped as
OpenGL sets them.

* Image: the picture the right way up, its size, channels and source format, and in red why
  the placeholder is drawn; a built-in image from the combo or a file (PNG, JPEG, BMP, TGA,
  GIF) from the dialog; whether the scene file embeds its bytes.
* Wrap and filter (``glTexParameter``): wrap s/t, the border colour (shown while a wrap mode
  clamps to the border), magnification and minification filters, anisotropy.
* Environment (``glTexEnv``): the mode, the environment colour (blend and combine use it),
  and, in combine mode only, the combine functions, sources, operands and scales.
* Texture coordinates (``glTexGen``): the mode of s, t, r, q, the plane each mode uses, and
  the course's plane presets (figure 3.3, Example 7).
* Texture matrix: offset, rotation and scale (and the matrix they make), or a raw 4x4; the
  scroll and spin animation.
* Mipmap levels: every level ``mipmap_chain`` makes with the texture's filter, labelled.

Every edit goes through the ``SceneEditor`` (one undo step; drags and arrow bursts merge by the
controls' keys); a refused edit is reported in one line and the panel shows the node as it is.
The thumbnail and the mip levels are remade only when the image or the filter changes, since
the panel refreshes on every change of the node (an animated texture changes every frame).
"""

from __future__ import annotations

import os

from PySide6.QtCore import QSettings, QSignalBlocker, QTimer
from PySide6.QtWidgets import (
    QFileDialog,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from renderer import imaging
from renderer.scene import fields_of
from renderer.scene.texture import (
    ALPHA_OPERANDS,
    BUILTIN_PREFIX,
    COMBINE_SOURCES,
    RGB_OPERANDS,
    TEXGEN_PRESETS,
)

from ..busy import busy
from ..controls import BoolEdit, MatrixEdit, control_for
from ..image_drop import IMAGE_FILTER
from ..inputs import Combo
from ..inspector import FieldsPanel, compact_form
from ..ranges import range_for
from .base import Panel, note_label
from .texture_controls import LabelledChoice, PlaneEdit, TripleChoice
from .texture_view import SYNC_TEXELS, ImageView, MipStrip, cached_levels, mip_levels

__all__ = ["TexturePanel", "CUSTOM", "matching_texgen_preset"]

CUSTOM = "(custom)"
COORDS = "strq"
LAST_IMAGE_DIR = "texture/last_image_folder"  # QSettings key: where File... last found an image
LABELS = {"border_color": "border color", "mag_filter": "magnify", "min_filter": "minify",
          "env_mode": "mode", "env_color": "env color", "combine_rgb": "rgb function",
          "combine_alpha": "alpha function", "matrix_mode": "matrix from",
          "mipmap_filter": "made with", **{f"texgen_{c}": f"{c} mode" for c in COORDS},
          **{f"object_plane_{c}": f"{c} object plane" for c in COORDS},
          **{f"eye_plane_{c}": f"{c} eye plane" for c in COORDS}}


def _close(a, b, tol=1e-9) -> bool:
    return len(a) == len(b) and all(abs(float(x) - float(y)) <= tol for x, y in zip(a, b, strict=True))


def _plane_field(texture, c: str) -> str:
    """The plane field coordinate ``c`` uses in its mode (eye plane for eye linear)."""
    return f"eye_plane_{c}" if getattr(texture, f"texgen_{c}") == "eye_linear" else f"object_plane_{c}"


def matching_texgen_preset(texture) -> str:
    """The ``TEXGEN_PRESETS`` entry whose s and t planes the texture generates with, or CUSTOM."""
    if any(getattr(texture, f"texgen_{c}") not in ("object_linear", "eye_linear") for c in "st"):
        return CUSTOM
    have = [getattr(texture, _plane_field(texture, c)) for c in "st"]
    for name, planes in TEXGEN_PRESETS.items():
        if all(_close(h, p) for h, p in zip(have, planes, strict=True)):
            return name
    return CUSTOM


class TexturePanel(Panel):
    def __init__(self, *a):
        super().__init__(*a)
        t = self.node
        self._fields = fields_of(type(t))
        self.ctls: dict = {}
        self.forms: dict = {}
        self.add(FieldsPanel(t, self.editor, self.report, fields=("name", "visible", "enabled")))
        self._image_section()
        box = self._rows(("wrap_s", "wrap_t", "border_color", "mag_filter", "min_filter",
                          "anisotropy"))
        self.add(box, "Wrap and filter", "glTexParameter; anisotropy 1 is off")
        self._env_section()
        self._texgen_section()
        self._matrix_section()
        self._mip_section()
        self._mips_key = None
        self._mip_error = None
        self._mip_pending = False
        self.finish()

    # building ---------------------------------------------------------------------------------
    def _control(self, name):
        ctl = control_for(self._fields[name].check, name=name)
        ctl.edited.connect(lambda v, k, n=name: self._set({n: v}, k))
        return ctl

    def _rows(self, names, form=None, box=None, make=None) -> QWidget:
        """A compact form of one control per field in ``names`` (``make(name)`` may build a
        special one); the controls go to ``self.ctls`` for refresh and row visibility."""
        if form is None:
            box = QWidget()
            form = compact_form(box)
        for name in names:
            ctl = (make(name) if make else None) or self._control(name)
            doc = getattr(self._fields.get(name), "__doc__", "") or ""
            if doc and not doc.startswith("Validated"):
                ctl.setToolTip(doc)
            form.addRow(LABELS.get(name, name.replace("_", " ")), ctl)
            self.ctls[name] = ctl
            self.forms[name] = form
        return box

    def _image_section(self) -> None:
        box = QWidget()
        v = QVBoxLayout(box)
        v.setContentsMargins(0, 0, 0, 0)
        v.setSpacing(3)
        self.view = ImageView()
        v.addWidget(self.view)
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        h.setSpacing(3)
        self.source = Combo(8)
        for name, desc in imaging.BUILTIN_IMAGES.items():
            self.source.addItem(f"built-in: {name}", BUILTIN_PREFIX + name)
            self.source.setItemData(self.source.count() - 1, desc, 3)  # Qt.ToolTipRole
        self.source.addItem("file", None)
        self.source.setToolTip("a built-in procedural image, or the file in use")
        self.source.activated.connect(self._source_picked)
        h.addWidget(self.source, 1)
        self.choose = QPushButton("File...")
        self.choose.setToolTip("choose an image file: PNG, JPEG, BMP, TGA or GIF")
        self.choose.clicked.connect(self.choose_file)
        h.addWidget(self.choose)
        v.addWidget(row)
        self.path = QLineEdit()
        self.path.setReadOnly(True)
        v.addWidget(self.path)
        self.embed = BoolEdit(text="embed in the scene file")
        self.embed.setToolTip(self._fields["embed"].__doc__ or "")
        self.embed.edited.connect(lambda val, k: self._set({"embed": val}, k))
        v.addWidget(self.embed)
        self.refusal = QLabel()
        self.refusal.setWordWrap(True)
        self.refusal.setStyleSheet("color: #c00000;")
        self.refusal.hide()
        v.addWidget(self.refusal)
        self.add(box, "Image")

    def _env_section(self) -> None:
        box = self._rows(("env_mode", "env_color"))
        self.combine = QWidget()
        form = compact_form(self.combine)
        form.setContentsMargins(0, 0, 0, 0)
        self._rows(("combine_rgb",), form)
        form.addRow(self._args("rgb_sources", "rgb_operands", RGB_OPERANDS))
        self._rows(("combine_alpha",), form)
        form.addRow(self._args("alpha_sources", "alpha_operands", ALPHA_OPERANDS))
        scales = (1.0, 2.0, 4.0)
        self._rows(("rgb_scale", "alpha_scale"), form,
                   make=lambda n: self._hook(n, LabelledChoice(scales, ("1x", "2x", "4x"))))
        box.layout().addRow(self.combine)
        self.add(box, "Environment", "glTexEnv: how the texture meets the fragment's colour")

    def _hook(self, name, ctl):
        ctl.edited.connect(lambda v, k, n=name: self._set({n: v}, k))
        return ctl

    def _args(self, src, op, operands) -> QWidget:
        w = QWidget()
        h = QHBoxLayout(w)
        h.setContentsMargins(0, 0, 0, 0)
        h.setSpacing(4)
        for name, ctl in ((src, TripleChoice(COMBINE_SOURCES, ("0", "1", "2"), "source")),
                          (op, TripleChoice(operands, title="operand"))):
            self._hook(name, ctl)
            ctl.setToolTip(self._fields[name].__doc__ or "")
            self.ctls[name] = ctl
            h.addWidget(ctl, 1)
        return w

    def _texgen_section(self) -> None:
        box = QWidget()
        form = compact_form(box)
        self.presets = Combo(8)
        self.presets.addItem(CUSTOM)
        self.presets.addItems(list(TEXGEN_PRESETS))
        self.presets.setToolTip("the course's s and t plane coefficients (figure 3.3, Example 7)")
        self.presets.activated.connect(self._preset)
        form.addRow("preset", self.presets)
        self._rows([f"texgen_{c}" for c in COORDS], form)
        self._rows([f"{k}_plane_{c}" for c in COORDS for k in ("object", "eye")], form,
                   make=self._plane)
        self.add(box, "Texture coordinates", "glTexGen; off uses the mesh's own (glTexCoord). "
                 "A plane (p1, p2, p3, p4) gives s = p1 x + p2 y + p3 z + p4 w")

    def _plane(self, name) -> PlaneEdit:
        """A plane's four fields, wide enough for 0.125 and -0.0625 (two rows when narrow)."""
        ctl = PlaneEdit(rng=range_for(name))
        ctl.edited.connect(lambda v, k, n=name: self._set({n: v}, k))
        return ctl

    def _matrix_section(self) -> None:
        box = QWidget()
        form = compact_form(box)
        mode = self._control("matrix_mode")
        mode.edited.disconnect()
        mode.edited.connect(self._mode)
        self._rows(("matrix_mode",), form, make=lambda n: mode)
        self._rows(("offset", "rotation", "scale"), form)
        self.result = MatrixEdit(editable=False)
        self.result.setToolTip("the texture matrix these make: translate, rotate about r, scale")
        form.addRow("makes", self.result)
        self._matrix_form = form
        self._rows(("matrix",), form, make=lambda n: self._hook_matrix(MatrixEdit()))
        self._rows(("scroll", "spin"), form)
        self.add(box, "Texture matrix", "glMatrixMode(GL_TEXTURE), applied after texgen; "
                 "scroll and spin animate it (per second)")

    def _hook_matrix(self, ctl):
        ctl.edited.connect(lambda m, k: self._set({"matrix": tuple(float(x) for r in m for x in r)}, k))
        return ctl

    def _mip_section(self) -> None:
        box = QWidget()
        v = QVBoxLayout(box)
        v.setContentsMargins(0, 0, 0, 0)
        self.mip_note = note_label()
        v.addWidget(self.mip_note)
        row = QWidget()
        form = compact_form(row)
        form.setContentsMargins(0, 0, 0, 0)
        self._rows(("mipmap_filter",), form)
        v.addWidget(row)
        self.mips = MipStrip()
        v.addWidget(self.mips)
        self.add(box, "Mipmap levels")

    # edits ------------------------------------------------------------------------------------
    def _set(self, values: dict, key=None, text: str | None = None) -> None:
        what = ", ".join(k.replace("_", " ") for k in values)
        self.guard(lambda: self.editor.set_fields(self.node, values, text or f"Set {self.node.name} "
                                                  f"{what}", merge=key))

    def _mode(self, mode, key) -> None:
        values = {"matrix_mode": mode}
        if mode == "matrix":  # start the raw matrix from the one the components make
            values["matrix"] = tuple(float(x) for x in self.node.texture_matrix.reshape(-1))
        self._set(values, key, f"Set {self.node.name} texture matrix from {mode}")

    def set_image(self, ref: str) -> bool:
        """Use image ``ref`` (a file or ``builtin:NAME``) as one undo step; a refused image
        (missing, corrupt, too large) is reported in one line and nothing changes."""
        t = self.node
        label = ref[len(BUILTIN_PREFIX):] if ref.startswith(BUILTIN_PREFIX) else os.path.basename(ref)
        try:
            with busy():  # reading and decoding an 8192x8192 file takes seconds
                self.editor.edit(t, lambda n: n.set_image(ref), f"Set {t.name} image {label}")
        except ValueError as exc:
            msg = str(exc).splitlines()[0] if str(exc) else repr(exc)
            self.report(msg)
            self.refusal.setText(f"not changed: {msg}")
            self.refusal.show()
            self.refresh()
            return False
        self.refusal.hide()
        with busy():  # (the mipmap levels of a small image are made at once)
            self.refresh()
        return True

    def dialog_folder(self) -> str:
        """Where the image dialog starts: the folder of the texture's image file, else the
        folder an image was last chosen from (QSettings), else the home folder."""
        ref = self.node.image
        if not ref.startswith(BUILTIN_PREFIX):
            folder = os.path.dirname(os.path.abspath(ref))
            if os.path.isdir(folder):
                return folder
        last = QSettings().value(LAST_IMAGE_DIR, "")
        if isinstance(last, str) and last and os.path.isdir(last):
            return last
        return os.path.expanduser("~")

    def ask_image_file(self) -> str:
        """The image file the user picks ("" if cancelled); its folder is remembered."""
        path, _ = QFileDialog.getOpenFileName(self, "Texture image", self.dialog_folder(),
                                              IMAGE_FILTER)
        if path:
            QSettings().setValue(LAST_IMAGE_DIR, os.path.dirname(os.path.abspath(path)))
        return path

    def choose_file(self) -> None:
        path = self.ask_image_file()
        if path:
            self.set_image(path)
        else:
            self.refresh()

    def _source_picked(self, i: int) -> None:
        ref = self.source.itemData(i)
        if ref is None:  # "file": pick one (cancel shows what is in use again)
            self.choose_file()
        elif ref != self.node.image:
            self.set_image(ref)

    def _preset(self, i: int) -> None:
        name = self.presets.itemText(i)
        t = self.node
        if i <= 0 or name == matching_texgen_preset(t):
            self.refresh()
            return
        values = {}
        for c, plane in zip("st", TEXGEN_PRESETS[name], strict=True):
            mode = getattr(t, f"texgen_{c}")
            if mode not in ("object_linear", "eye_linear"):
                mode = values[f"texgen_{c}"] = "object_linear"
            values[f"eye_plane_{c}" if mode == "eye_linear" else f"object_plane_{c}"] = tuple(plane)
        self._set(values, None, f"Set {t.name} texgen preset {name}")
        self.refresh()

    # refresh ----------------------------------------------------------------------------------
    def _show_row(self, name, visible: bool) -> None:
        self.forms[name].setRowVisible(self.ctls[name], visible)

    def refresh(self):
        super().refresh()
        t = self.node
        for name, ctl in self.ctls.items():
            v = getattr(t, name)
            ctl.set_value([list(v[r * 4:r * 4 + 4]) for r in range(4)] if name == "matrix" else v)
        border = bool({"clamp_to_border", "clamp"} & {t.wrap_s, t.wrap_t})  # GL_CLAMP uses it too
        self._show_row("border_color", border)
        self._show_row("env_color", t.env_mode in ("blend", "combine"))
        self.combine.setVisible(t.env_mode == "combine")
        for c in COORDS:
            mode = getattr(t, f"texgen_{c}")
            self._show_row(f"object_plane_{c}", mode == "object_linear")
            self._show_row(f"eye_plane_{c}", mode == "eye_linear")
        with QSignalBlocker(self.presets):
            self.presets.setCurrentText(matching_texgen_preset(t))
        comp = t.matrix_mode == "components"
        for name in ("offset", "rotation", "scale"):
            self._show_row(name, comp)
        self._show_row("matrix", not comp)
        self._matrix_form.setRowVisible(self.result, comp)
        if comp:
            self.result.set_value(t.texture_matrix.tolist())
        self._refresh_image()

    def _refresh_image(self) -> None:
        t = self.node
        img, err = t.resolve(), t.error
        self.view.show_image(img, err)
        builtin = t.image.startswith(BUILTIN_PREFIX)
        with QSignalBlocker(self.source):
            i = self.source.findData(t.image) if builtin else self.source.count() - 1
            self.source.setItemText(self.source.count() - 1,
                                    "file" if builtin else f"file: {os.path.basename(t.image)}")
            self.source.setCurrentIndex(max(i, 0))
        self.path.setVisible(not builtin)
        if not builtin and self.path.text() != t.image:
            self.path.setText(t.image)
            self.path.setCursorPosition(0)
            self.path.setToolTip(t.image)
        self.embed.setEnabled(not builtin)
        self.embed.set_value(t.embed)
        if builtin:
            self.embed.setToolTip("a built-in image is made, not read: nothing to embed")
        self._refresh_mips(img)

    def _refresh_mips(self, img) -> None:
        t = self.node
        key = (img, t.mipmap_filter)
        if self._mips_key is None or self._mips_key[0] is not img or self._mips_key[1] != key[1]:
            self._mips_key = key
            levels = cached_levels(img, t.mipmap_filter)
            if levels is None and img.width * img.height > SYNC_TEXELS:
                # a large image takes a while (GLU's box filter: about 1 s for 3000x2000): show
                # the panel first, then the levels
                self.mips.set_levels([])
                self._mip_error = None
                self._mip_pending = True
                QTimer.singleShot(0, self, lambda k=key: self._make_mips(k))
            else:
                self._make_mips(key, levels)
        self._mip_text()

    def _make_mips(self, key, levels=None) -> None:
        if self._mips_key is None or self._mips_key[0] is not key[0] or self._mips_key[1] != key[1]:
            return  # the image or the filter changed meanwhile
        try:
            if levels is None:
                with busy():
                    levels = mip_levels(*key)
            self._mip_error = None
        except (ValueError, TypeError, NotImplementedError) as exc:
            levels, self._mip_error = [], str(exc).splitlines()[0] if str(exc) else repr(exc)
        self._mip_pending = False
        self.mips.set_levels(levels)
        self._mip_text()

    def _mip_text(self) -> None:
        t = self.node
        sizes = self.mips.sizes
        n = len(sizes)
        if self._mip_pending:
            text = "making the mipmap levels..."
        elif self._mip_error:
            text = f"cannot make the levels: {self._mip_error}"
        elif "mipmap" in t.min_filter:
            text = (f"{n} level{'s' if n != 1 else ''}, each half the one before, made with the "
                    f"{t.mipmap_filter} filter; the {t.min_filter.replace('_', ' ')} filter "
                    "picks between them")
        else:
            text = (f"not used while the minify filter is {t.min_filter} (no mipmaps); these "
                    f"{n} levels are what a mipmapped filter would use")
        img = self._mips_key[0] if self._mips_key else None
        if sizes and img is not None and sizes[0] != (img.width, img.height):
            text += (f". Level 0 is the {img.width}x{img.height} image scaled to "
                     f"{sizes[0][0]}x{sizes[0][1]}, as gluBuild2DMipmaps does")
        self.mip_note.setText(text)
