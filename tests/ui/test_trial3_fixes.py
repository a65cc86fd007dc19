"""Fixes from the texturing new-user trial: scientific notation in number fields, a geometry's
own texture starting from the one in scope, filtered thumbnails, readable texgen planes, the
read-only "makes" matrix, copy (never move) drops, the busy cursor, the File... dialog's
folder, wording, and the texture-debug legend."""

import math
import os

import pytest
from inspector_helpers import fields as _fields
from inspector_helpers import node_named as _node
from inspector_helpers import row_pos as _row_pos
from inspector_helpers import show as _show
from inspector_helpers import type_into as _type
from PySide6.QtCore import QMimeData, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QDropEvent
from PySide6.QtWidgets import QApplication

from renderer.scene import Material, Texture

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _raw_matrix(qtbot, win):
    tex = Texture("Tex", matrix_mode="matrix")
    win.doc.add_node(win.doc.scene.root, tex)
    return tex, _show(qtbot, win, tex)


# 1. scientific notation ----------------------------------------------------------------------
def test_scientific_notation_in_a_raw_matrix_cell(qtbot, win):
    tex, panel = _raw_matrix(qtbot, win)
    cell = panel.ctls["matrix"].cells[0][0]
    count = win.doc.undo_stack.count()
    assert _type(qtbot, cell, "2.5e-1") == "2.5e-1"  # the "e" is not eaten
    assert tex.matrix[0] == pytest.approx(0.25)
    assert cell.value() == pytest.approx(0.25)
    assert win.doc.undo_stack.count() == count + 1


def test_a_non_finite_number_is_refused_in_one_line_and_nothing_changes(qtbot, win):
    tex, panel = _raw_matrix(qtbot, win)
    cell = panel.ctls["matrix"].cells[0][0]
    before = tuple(tex.matrix)
    count = win.doc.undo_stack.count()
    assert _type(qtbot, cell, "1e400") == "1e400"
    assert tuple(tex.matrix) == before  # never 1400, never 0
    assert cell.value() == 1.0 and cell.lineEdit().text() == "1"
    assert win.doc.undo_stack.count() == count
    msg = win.statusBar().currentMessage()
    assert "1e400" in msg and "\n" not in msg


def test_scientific_notation_in_a_material_field_and_an_integer_field(qtbot, win):
    from widgets.inputs import IntSpin

    mat = Material("Mat")
    win.doc.add_node(win.doc.scene.root, mat)
    spin = _fields(_show(qtbot, win, mat)).controls["shininess"].spin
    _type(qtbot, spin, "1.5e1")
    assert mat.shininess == 15.0
    ispin = IntSpin(0, 5000)
    qtbot.addWidget(ispin)
    ispin.show()
    _type(qtbot, ispin, "1e3")
    assert ispin.value() == 1000
    assert not math.isnan(ispin.value())


# 2. a new own texture starts from the texture in scope ---------------------------------------
_DRAG_WARNINGS = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture()
def png(tmp_path):
    import numpy as np
    from PIL import Image

    path = tmp_path / "leaf.png"
    Image.fromarray(np.full((8, 16, 3), 90, np.uint8)).save(path)
    return str(path)


def _drag(target, pos, paths, action=Qt.CopyAction | Qt.MoveAction, mods=Qt.NoModifier):
    """Drag ``paths`` (files) over ``target`` at ``pos`` and drop them; the three events.
    ``mods`` Shift makes the source propose a move, as a file manager does."""
    md = QMimeData()
    md.setUrls([QUrl.fromLocalFile(p) for p in paths])
    enter = QDragEnterEvent(pos, action, md, Qt.LeftButton, mods)
    QApplication.sendEvent(target, enter)
    move = QDragMoveEvent(pos, action, md, Qt.LeftButton, mods)
    QApplication.sendEvent(target, move)
    drop = QDropEvent(QPointF(pos), action, md, Qt.LeftButton, mods)
    QApplication.sendEvent(target, drop)
    return enter, move, drop


def _example_7_sphere(qtbot, win):
    win.open_example("7")
    qtbot.wait(20)
    sphere = _node(win, "drawSphere()")
    gen = next(t for t in win.doc.scene.paths(sphere)[0] if t.kind == "texture"
               and t.texgen_s == "object_linear")
    return sphere, gen


@_DRAG_WARNINGS
def test_an_image_dropped_on_example_7s_sphere_keeps_its_texgen(qtbot, win, png):
    sphere, gen = _example_7_sphere(qtbot, win)
    assert sphere.texture is None
    _, _, drop = _drag(win.tree.view.viewport(), _row_pos(win, sphere), [png])
    assert drop.isAccepted()
    own = sphere.texture
    assert own is not None and own is not gen and own.image == png
    assert own.texgen_s == "object_linear" and own.texgen_t == "object_linear"
    assert tuple(own.object_plane_s) == tuple(gen.object_plane_s)
    assert tuple(own.object_plane_t) == tuple(gen.object_plane_t)
    assert own.env_mode == gen.env_mode and own.wrap_s == gen.wrap_s
    assert gen.image != png  # the Texture node in scope is untouched


def test_its_own_texture_checkbox_copies_the_texture_in_scope(qtbot, win):
    sphere, gen = _example_7_sphere(qtbot, win)
    panel = _show(qtbot, win, sphere)
    panel.own_texture.setChecked(True)
    own = sphere.texture
    assert own is not None and own is not gen
    assert own.texgen_s == "object_linear"
    assert tuple(own.object_plane_s) == tuple(gen.object_plane_s)
    assert own.image == gen.image and own.min_filter == gen.min_filter
    win.doc.undo_stack.undo()
    assert sphere.texture is None


def test_its_own_texture_with_no_texture_in_scope_is_the_default(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    panel = _show(qtbot, win, sphere)
    panel.own_texture.setChecked(True)
    assert sphere.texture is not None and sphere.texture.texgen_s == Texture().texgen_s


# 3. thumbnails and the mip strip are filtered when shrunk, crisp when enlarged ----------------
def _checker(n):
    import numpy as np

    y, x = np.mgrid[:n, :n]
    a = np.where(((x + y) % 2)[..., None] == 1, 255, 0).astype(np.uint8)
    return np.repeat(a, 3, axis=2)


def _grey(qimg):
    import numpy as np

    qimg = qimg.convertToFormat(qimg.Format.Format_RGB888)
    w, h = qimg.width(), qimg.height()
    a = np.frombuffer(qimg.constBits(), np.uint8).reshape(h, qimg.bytesPerLine())[:, : w * 3]
    return a.reshape(h, w, 3)[..., 1].astype(float)


def test_a_fine_checker_thumbnail_is_grey_and_a_small_one_keeps_its_texels(qtbot):
    from widgets.panels.texture_view import thumbnail, to_qimage

    big = _grey(thumbnail(to_qimage(_checker(256)), 64).toImage())
    assert 90 < big.mean() < 165 and 40 < big.min() and big.max() < 215  # no pure white/black
    small = _grey(thumbnail(to_qimage(_checker(16)), 128).toImage())
    assert set(map(int, small.ravel())) <= {0, 255}  # nearest: 8 x 8 squares, not blurred
    assert small[:8, :8].std() == 0 and small[0, 0] != small[0, 8]


def test_the_mip_strip_draws_level_0_of_a_fine_checker_filtered(qtbot):
    from widgets.panels.texture_view import MipStrip

    strip = MipStrip()
    qtbot.addWidget(strip)
    strip.resize(400, 200)
    strip.set_levels([_checker(256), _checker(128)])  # level 0 drawn at 64 x 64
    strip.show()
    qtbot.waitExposed(strip)
    pics, _texts, _h = strip._layout(strip.width())
    shot = _grey(strip.grab().toImage())
    r = pics[0]
    cell = shot[r.top() + 2: r.bottom() - 2, r.left() + 2: r.right() - 2]
    assert 90 < cell.mean() < 165 and cell.max() < 215 and cell.min() > 40


def test_a_fine_checker_preview_stands_out_from_its_frame(qtbot):
    from types import SimpleNamespace

    from widgets.panels.texture_view import ImageView

    view = ImageView()
    qtbot.addWidget(view)
    view.resize(300, 200)
    img = SimpleNamespace(pixels=_checker(256), width=256, height=256, channels=3,
                          source_format="", warnings=())
    view.show_image(img, None)
    view.show()
    qtbot.waitExposed(view)
    shot = _grey(view.picture.grab().toImage())
    h, w = shot.shape
    inside = shot[h // 2 - 20: h // 2 + 20, w // 2 - 20: w // 2 + 20]
    outside = shot[h // 2 - 20: h // 2 + 20, 3:8]  # beside the square picture
    assert 90 < inside.mean() < 165
    assert abs(inside.mean() - outside.mean()) > 40  # the grey picture does not vanish


# 4. texgen plane fields show the course's values in full -------------------------------------
@pytest.mark.parametrize("size", [(1280, 800), (1024, 700)])
def test_texgen_planes_show_0_125_and_0_0625_in_full(qtbot, win, size):
    win.resize(*size)
    win.reset_layout()
    win.resize(*size)
    tex = Texture("Tex", texgen_s="object_linear", texgen_t="eye_linear",
                  object_plane_s=(0.125, -0.0625, 0.0, 0.0), eye_plane_t=(-0.0625, 0.125, 0, 1))
    win.doc.add_node(win.doc.scene.root, tex)
    panel = _show(qtbot, win, tex)
    qtbot.wait(50)
    for name in ("object_plane_s", "eye_plane_t"):
        for sp in panel.ctls[name].spins:
            line = sp.lineEdit()
            text = line.text()
            assert text in ("0", "1", "0.125", "-0.0625"), text
            room = line.contentsRect().width() - 4  # QLineEdit's own horizontal margin
            assert line.fontMetrics().horizontalAdvance(text) <= room, (name, text, room)
    assert win.inspector.horizontalScrollBar().maximum() == 0


# 5. the "makes" matrix looks read-only and takes no focus ------------------------------------
def test_the_makes_matrix_is_visibly_read_only(qtbot, win):
    from PySide6.QtGui import QPalette

    tex = Texture("Tex", offset=(0.5, 0.0))
    win.doc.add_node(win.doc.scene.root, tex)
    panel = _show(qtbot, win, tex)
    cell = panel.result.cells[0][3]
    assert cell.isReadOnly() and cell.lineEdit().text() == "0.5"
    assert cell.focusPolicy() == Qt.NoFocus and not cell.hasFrame()
    pal = cell.lineEdit().palette()
    assert pal.color(QPalette.Base) == pal.color(QPalette.Window)  # no input's white box
    win.activateWindow()
    qtbot.mouseClick(cell.lineEdit(), Qt.LeftButton)
    assert not cell.hasFocus() and not cell.lineEdit().hasFocus()
    editable = panel.ctls["offset"].spins[0]
    assert editable.focusPolicy() == Qt.StrongFocus and editable.hasFrame()


# 6. a file drop is a copy, never a move; a refused drop is ignored ----------------------------
@_DRAG_WARNINGS
def test_an_image_drop_on_the_tree_is_a_copy_and_a_refused_one_is_ignored(qtbot, win, png,
                                                                          tmp_path):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    enter, move, drop = _drag(win.tree.view.viewport(), _row_pos(win, sphere), [png])
    for ev in (enter, move, drop):
        assert ev.isAccepted() and ev.dropAction() == Qt.CopyAction
    assert sphere.texture.image == png
    notes = tmp_path / "notes.txt"
    notes.write_text("hello")
    n = win.doc.undo_stack.count()
    _, _, drop = _drag(win.tree.view.viewport(), _row_pos(win, sphere), [str(notes)])
    assert not drop.isAccepted()  # the file manager is told nothing was done: it keeps the file
    assert win.doc.undo_stack.count() == n and "not an image" in win.statusBar().currentMessage()


@_DRAG_WARNINGS
def test_a_two_file_drop_uses_the_first_and_says_so(qtbot, win, png, tmp_path):
    other = tmp_path / "second.png"
    other.write_bytes(open(png, "rb").read())
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    _, _, drop = _drag(win.tree.view.viewport(), _row_pos(win, sphere), [png, str(other)])
    assert drop.isAccepted() and drop.dropAction() == Qt.CopyAction
    assert sphere.texture.image == png
    msg = win.statusBar().currentMessage()
    assert "one image per drop" in msg and "\n" not in msg


@_DRAG_WARNINGS
def test_an_image_drop_on_the_viewport_is_a_copy_and_a_miss_is_ignored(qtbot, win, png):
    from PySide6.QtCore import QPoint

    vp = win.viewport
    hit = next((QPoint(x, y) for y in range(20, vp.height(), 20) for x in range(20, vp.width(), 20)
                if vp.pick_at(x, y) is not None), None)
    assert hit is not None
    enter, _, drop = _drag(vp, hit, [png])
    assert enter.dropAction() == Qt.CopyAction
    assert drop.isAccepted() and drop.dropAction() == Qt.CopyAction
    miss = next(QPoint(x, 2) for x in range(2, vp.width(), 4) if vp.pick_at(x, 2) is None)
    _, _, drop = _drag(vp, miss, [png])
    assert not drop.isAccepted()


# 7. the wait cursor while an image is read and decoded ----------------------------------------
def _recording_decode(monkeypatch, seen, fail=False):
    from renderer import imaging

    real = imaging.decode_image

    def decode(*a, **kw):
        cur = QApplication.overrideCursor()
        seen.append(None if cur is None else cur.shape())
        if fail:
            raise ValueError("leaf.png is not a PNG this test accepts")
        return real(*a, **kw)

    monkeypatch.setattr(imaging, "decode_image", decode)


def test_choosing_an_image_shows_the_wait_cursor_restored_even_on_error(qtbot, win, png,
                                                                       monkeypatch):
    tex = Texture("Tex")
    win.doc.add_node(win.doc.scene.root, tex)
    panel = _show(qtbot, win, tex)
    monkeypatch.setattr(panel, "ask_image_file", lambda: png)
    seen = []
    _recording_decode(monkeypatch, seen)
    panel.choose_file()
    assert tex.image == png and seen and seen[0] == Qt.WaitCursor
    assert QApplication.overrideCursor() is None
    seen.clear()
    _recording_decode(monkeypatch, seen, fail=True)
    n = win.doc.undo_stack.count()
    panel.set_image(png)
    assert seen == [Qt.WaitCursor] and win.doc.undo_stack.count() == n
    assert QApplication.overrideCursor() is None  # restored after the refusal


@_DRAG_WARNINGS
def test_a_dropped_image_is_decoded_under_the_wait_cursor(qtbot, win, png, monkeypatch):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    seen = []
    _recording_decode(monkeypatch, seen, fail=True)
    _drag(win.tree.view.viewport(), _row_pos(win, sphere), [png])
    assert seen == [Qt.WaitCursor] and sphere.texture is None
    assert QApplication.overrideCursor() is None


# 8. the image dialog starts in the image's folder, else the last one used ---------------------
def test_the_image_dialog_starts_in_the_images_folder_else_the_last_one(qtbot, win, tmp_path,
                                                                       monkeypatch):
    import shutil

    from PIL import Image
    from PySide6.QtWidgets import QFileDialog

    a, b = tmp_path / "photos", tmp_path / "bricks"
    a.mkdir()
    b.mkdir()
    Image.new("RGB", (4, 4), (200, 10, 10)).save(a / "red.png")
    shutil.copy(a / "red.png", b / "wall.png")
    asked = []
    answer = [str(a / "red.png")]

    def dialog(parent, caption, folder, filt):
        asked.append(folder)
        return answer[0], filt

    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(dialog))
    tex = Texture("Tex")  # a built-in image, no folder used yet
    win.doc.add_node(win.doc.scene.root, tex)
    panel = _show(qtbot, win, tex)
    panel.choose_file()
    assert tex.image == str(a / "red.png")
    other = Texture("Other")  # built-in: the folder last used
    win.doc.add_node(win.doc.scene.root, other)
    panel = _show(qtbot, win, other)
    answer[0] = ""
    panel.choose_file()
    assert asked[-1] == str(a)
    win.doc.edit(other, lambda t: t.set_image(str(b / "wall.png")), "wall")
    panel = _show(qtbot, win, other)
    panel.choose_file()
    assert asked[-1] == str(b)  # the image's own folder wins


# 9. wording ------------------------------------------------------------------------------------
def test_a_builtin_image_is_called_a_built_in_image(qtbot, win):
    tex = Texture("Tex")
    win.doc.add_node(win.doc.scene.root, tex)
    info = _show(qtbot, win, tex).view.info.text()
    assert "built-in image" in info and "from built in" not in info


def test_a_state_nodes_visible_box_says_it_draws_its_subtree(qtbot, win):
    from renderer.scene import RenderState, Transform

    for node in (Texture("Tex"), Material("Mat"), RenderState("RS")):
        win.doc.add_node(win.doc.scene.root, node)
        ctl = _fields(_show(qtbot, win, node)).controls["visible"]
        assert "subtree" in ctl.check.text(), node.kind
        assert "geometry" in ctl.toolTip() and "disappears" in ctl.toolTip()
    tr = Transform(name="T")
    win.doc.add_node(win.doc.scene.root, tr)
    panel = _show(qtbot, win, tr)
    from widgets.inspector import FieldsPanel

    ctl = next(p for p in panel.findChildren(FieldsPanel) if "visible" in p.controls).controls["visible"]
    assert "subtree" not in ctl.check.text()


# 10. the texture debug legend ------------------------------------------------------------------
def _pixel(img, x, y):
    c = img.pixelColor(x, y)
    return c.red(), c.green(), c.blue()


def test_the_texture_debug_views_show_a_legend_and_hide_it_when_off(qtbot, win):
    from renderer.gl.textures import tint_colors

    win.open_example("7")
    legend = win.viewport.legend
    assert not legend.isVisible()
    win.actions["texture_debug_levels"].trigger()
    qtbot.waitUntil(legend.isVisible, timeout=2000)
    assert legend.text() == "mip level sampled"
    assert legend.parentWidget() is win.viewport
    assert win.viewport.rect().contains(legend.geometry())
    shot = legend.grab().toImage()
    tints = tint_colors(len(legend.swatch_rects()))  # the levels there are (level 0 here)
    for r, want in zip(legend.swatch_rects(), tints, strict=True):
        got = _pixel(shot, r.center().x(), r.center().y())
        assert max(abs(a - int(b)) for a, b in zip(got, want, strict=True)) <= 2, (got, want)
    win.actions["texture_debug_texel_ratio"].trigger()
    assert legend.isVisible() and "texels per pixel" in legend.text()
    assert "blue" in legend.text() and "red" in legend.text()
    shot = legend.grab().toImage()
    blue, green, red = (_pixel(shot, r.center().x(), r.center().y()) for r in legend.swatch_rects())
    assert blue[2] > 200 > blue[0] and green[1] > 150 > green[0] and red[0] > 200 > red[2]
    win.actions["texture_debug_off"].trigger()
    assert not legend.isVisible()


@_DRAG_WARNINGS
def test_a_mesh_dropped_on_the_window_is_a_copy_and_a_stray_file_is_ignored(qtbot, win, tmp_path):
    """The main window's own drops (meshes, scene files) told the source "move" too."""
    import trimesh
    from PySide6.QtCore import QPoint

    mesh = tmp_path / "box.obj"
    trimesh.creation.box().export(mesh)
    enter, _, drop = _drag(win, QPoint(5, 5), [str(mesh)], mods=Qt.ShiftModifier)
    assert drop.proposedAction() == Qt.MoveAction  # what the source asked for
    assert enter.isAccepted() and enter.dropAction() == Qt.CopyAction
    assert drop.isAccepted() and drop.dropAction() == Qt.CopyAction
    qtbot.waitUntil(lambda: any(n.name.startswith("box") for n in win.doc.scene.nodes), timeout=10000)
    notes = tmp_path / "notes.txt"
    notes.write_text("hello")
    _, _, drop = _drag(win, QPoint(5, 5), [str(notes)])
    assert not drop.isAccepted()
