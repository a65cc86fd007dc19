"""The Texture panel, used as a person would: combos picked with the keyboard, the file dialog
answered, files dropped on the scene tree and the viewport; every edit one undo step, a refused
image reported in one line with nothing changed."""

import numpy as np
import pytest
from inspector_helpers import node_named as _node
from inspector_helpers import row_pos as _row_pos
from inspector_helpers import show as _show
from PySide6.QtCore import QMimeData, QPoint, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QDropEvent
from PySide6.QtWidgets import QApplication, QFileDialog

from renderer.imaging import BUILTIN_IMAGES
from renderer.scene import Texture

SPHERE = "Primitive(SPHERE, 1.0"


@pytest.fixture()
def png(tmp_path):
    """A 16x8 RGB PNG whose top-left texel is red and bottom-left blue (as a file stores it)."""
    from PIL import Image

    a = np.zeros((8, 16, 3), np.uint8)
    a[:] = (0, 160, 0)
    a[0, 0] = (255, 0, 0)  # the file's first row is the top of the picture
    a[-1, 0] = (0, 0, 255)
    path = tmp_path / "leaf.png"
    Image.fromarray(a).save(path)
    return str(path)


@pytest.fixture()
def corrupt(tmp_path):
    path = tmp_path / "broken.png"
    path.write_bytes(b"\x89PNG\r\n\x1a\n this is not the rest of a PNG")
    return str(path)


def _texture(qtbot, win, **fields):
    tex = Texture("Tex", **fields)
    win.doc.add_node(win.doc.scene.root, tex)
    return tex, _show(qtbot, win, tex)


def _key(qtbot, win, widget, key, mods=Qt.NoModifier):
    win.activateWindow()
    widget.setFocus(Qt.OtherFocusReason)
    qtbot.waitUntil(widget.hasFocus, timeout=2000)
    qtbot.keyClick(widget, key, mods)


def _undo(qtbot, win, widget):
    _key(qtbot, win, widget, Qt.Key_Z, Qt.ControlModifier)


def _redo(qtbot, win, widget):
    _key(qtbot, win, widget, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)


def test_wrap_mode_from_the_combo_is_one_undo_step(qtbot, win):
    tex, panel = _texture(qtbot, win)
    stack = win.doc.undo_stack
    n = stack.count()
    combo = panel.ctls["wrap_s"].combo
    assert not panel.forms["border_color"].isRowVisible(panel.ctls["border_color"])
    _key(qtbot, win, combo, Qt.Key_Down)  # repeat -> GL_CLAMP, which mixes in the border colour
    assert tex.wrap_s == "clamp" and tex.wrap_t == "repeat"
    assert stack.count() == n + 1 and "wrap s" in stack.text(n)
    assert panel.forms["border_color"].isRowVisible(panel.ctls["border_color"])
    _key(qtbot, win, combo, Qt.Key_Down)  # clamp to edge: no border colour
    assert tex.wrap_s == "clamp_to_edge"
    assert not panel.forms["border_color"].isRowVisible(panel.ctls["border_color"])
    _key(qtbot, win, combo, Qt.Key_Down)  # clamp to border: the border colour again
    assert tex.wrap_s == "clamp_to_border"
    assert panel.forms["border_color"].isRowVisible(panel.ctls["border_color"])
    for _ in range(3):
        _undo(qtbot, win, combo)
    assert tex.wrap_s == "repeat"
    panel = win.inspector.panel
    assert panel.ctls["wrap_s"].combo.currentText() == "repeat"
    _redo(qtbot, win, panel.ctls["wrap_s"].combo)
    assert tex.wrap_s == "clamp"
    assert win.inspector.panel.ctls["wrap_s"].combo.currentText() == "clamp"


def test_combine_mode_shows_the_combine_controls(qtbot, win):
    tex, panel = _texture(qtbot, win)
    assert not panel.combine.isVisibleTo(panel)
    assert not panel.forms["env_color"].isRowVisible(panel.ctls["env_color"])
    _key(qtbot, win, panel.ctls["env_mode"].combo, Qt.Key_End)  # the last mode: combine
    assert tex.env_mode == "combine"
    assert panel.combine.isVisibleTo(panel)
    assert panel.forms["env_color"].isRowVisible(panel.ctls["env_color"])
    n = win.doc.undo_stack.count()
    third = panel.ctls["rgb_sources"].combos[2]  # arg 2: constant -> primary colour
    _key(qtbot, win, third, Qt.Key_Down)
    assert tex.rgb_sources == ("texture", "previous", "primary_color")
    _key(qtbot, win, panel.ctls["rgb_scale"].combo, Qt.Key_Down)
    assert tex.rgb_scale == 2.0 and panel.ctls["rgb_scale"].combo.currentText() == "2x"
    assert win.doc.undo_stack.count() == n + 2
    _key(qtbot, win, panel.ctls["env_mode"].combo, Qt.Key_Up)  # add: hidden again
    assert tex.env_mode == "add" and not panel.combine.isVisibleTo(panel)


def test_anisotropy_arrow_steps_merge_into_one_undo_step(qtbot, win):
    tex, panel = _texture(qtbot, win)
    n = win.doc.undo_stack.count()
    spin = panel.ctls["anisotropy"].spin
    for _ in range(3):
        _key(qtbot, win, spin, Qt.Key_Up)
    assert tex.anisotropy > 1.0
    assert win.doc.undo_stack.count() == n + 1
    _undo(qtbot, win, spin)
    assert tex.anisotropy == 1.0


def test_a_file_then_a_built_in_image(qtbot, win, png, monkeypatch):
    tex, panel = _texture(qtbot, win)
    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(lambda *a, **k: (png, "")))
    qtbot.mouseClick(panel.choose, Qt.LeftButton)
    assert tex.image == png and tex.error is None
    n = win.doc.undo_stack.count()
    assert "16 x 8 texels, 3 channels (RGB)" in panel.view.info.text()
    assert "PNG" in panel.view.info.text()
    thumb = panel.view.picture.pixmap().toImage()
    top_left, bottom_left = thumb.pixelColor(0, 0), thumb.pixelColor(0, thumb.height() - 1)
    assert (top_left.red(), top_left.blue()) == (255, 0), "the picture is shown upside down"
    assert (bottom_left.red(), bottom_left.blue()) == (0, 255)
    assert panel.source.currentText() == "file: leaf.png" and panel.path.text() == png
    assert panel.mips.labels() == ["16x8", "8x4", "4x2", "2x1", "1x1"]
    assert panel.embed.isEnabled()
    # a built-in from the combo (keyboard: Up from "file" is the last built-in image)
    _key(qtbot, win, panel.source, Qt.Key_Up)
    assert tex.image == "builtin:" + list(BUILTIN_IMAGES)[-1]
    for _ in range(len(BUILTIN_IMAGES) - 1):  # up to the first: the checkerboard
        _key(qtbot, win, panel.source, Qt.Key_Up)
    assert tex.image == "builtin:checkerboard"
    assert win.doc.undo_stack.count() == n + len(BUILTIN_IMAGES)  # one step per image shown
    assert panel.view.info.text().startswith("64 x 64 texels")
    assert not panel.path.isVisibleTo(panel) and not panel.embed.isEnabled()
    assert panel.mips.labels()[0] == "64x64" and panel.mips.labels()[-1] == "1x1"
    for _ in range(win.doc.undo_stack.count() - n):
        _undo(qtbot, win, win.inspector.panel.source)
    assert tex.image == png and tex.resolve().width == 16
    assert "16 x 8" in win.inspector.panel.view.info.text()


def test_a_corrupt_file_is_refused_and_nothing_changes(qtbot, win, corrupt, monkeypatch):
    tex, panel = _texture(qtbot, win, wrap_s="mirrored_repeat")
    n = win.doc.undo_stack.count()
    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(lambda *a, **k: (corrupt, "")))
    qtbot.mouseClick(panel.choose, Qt.LeftButton)
    assert tex.image == "builtin:checkerboard" and tex.error is None
    assert win.doc.undo_stack.count() == n
    msg = win.statusBar().currentMessage()
    assert "broken.png" in msg and "\n" not in msg
    assert panel.refusal.isVisibleTo(panel) and "broken.png" in panel.refusal.text()
    assert panel.source.currentText() == "built-in: checkerboard"
    assert tex.wrap_s == "mirrored_repeat"


def test_a_broken_image_in_the_scene_shows_the_placeholder_and_why(qtbot, win, corrupt):
    tex = Texture("Tex")
    tex.image = corrupt  # as a scene file names it: no check until it is used
    win.doc.add_node(win.doc.scene.root, tex)
    panel = _show(qtbot, win, tex)
    assert panel.view.error.isVisibleTo(panel)
    assert "broken.png" in panel.view.error.text()
    assert panel.view.error.styleSheet().count("#c00000")


def test_texgen_preset_and_planes(qtbot, win):
    tex, panel = _texture(qtbot, win)
    assert panel.presets.currentText() == "(custom)"
    assert not panel.forms["object_plane_s"].isRowVisible(panel.ctls["object_plane_s"])
    n = win.doc.undo_stack.count()
    combo = panel.presets
    _key(qtbot, win, combo, Qt.Key_Down)  # the first preset: the course's Example 7
    assert (tex.texgen_s, tex.texgen_t) == ("object_linear", "object_linear")
    assert tex.object_plane_s == (0.25, 0, 0, 0) and tex.object_plane_t == (0, 0.5, 0, 0)
    assert win.doc.undo_stack.count() == n + 1
    assert panel.presets.currentText() == "Example 7"
    assert panel.forms["object_plane_s"].isRowVisible(panel.ctls["object_plane_s"])
    assert not panel.forms["eye_plane_s"].isRowVisible(panel.ctls["eye_plane_s"])
    _undo(qtbot, win, combo)
    assert tex.texgen_s == "off"
    assert win.inspector.panel.presets.currentText() == "(custom)"


def test_raw_texture_matrix_starts_from_the_components(qtbot, win):
    tex, panel = _texture(qtbot, win, offset=(0.5, 0.25), rotation=30.0, scale=(2.0, 1.0))
    before = tex.texture_matrix.copy()
    _key(qtbot, win, panel.ctls["matrix_mode"].combo, Qt.Key_Down)
    assert tex.matrix_mode == "matrix"
    assert np.allclose(tex.texture_matrix, before)
    assert panel.forms["matrix"].isRowVisible(panel.ctls["matrix"])
    assert not panel.forms["offset"].isRowVisible(panel.ctls["offset"])
    cell = panel.ctls["matrix"].cells[0][3]
    win.activateWindow()
    cell.setFocus()
    cell.selectAll()
    qtbot.keyClicks(cell, "3")
    qtbot.keyClick(cell, Qt.Key_Return)
    assert tex.texture_matrix[0, 3] == 3.0
    assert tex.matrix[3] == 3.0


def test_add_texture_from_the_menu(qtbot, win):
    act = next(a for a in win.add_menu.actions() if a.text() == "Texture")
    act.trigger()
    node = win.selection.current_node(win.doc.scene)
    assert isinstance(node, Texture)
    assert type(win.inspector.panel).__name__ == "TexturePanel"


# Qt 6 marks the QPoint constructors of the drag events deprecated in PySide, but they are the
# ones QDragEnterEvent and QDragMoveEvent have
_DRAG_WARNINGS = pytest.mark.filterwarnings("ignore::DeprecationWarning")


def _drop(target, pos, path):
    """Drag ``path`` (a file) over ``target`` at ``pos`` and drop it; whether it was taken."""
    md = QMimeData()
    md.setUrls([QUrl.fromLocalFile(path)])
    p = QPointF(pos)
    enter = QDragEnterEvent(pos, Qt.CopyAction, md, Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(target, enter)
    if not enter.isAccepted():
        return False
    move = QDragMoveEvent(pos, Qt.CopyAction, md, Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(target, move)
    if not move.isAccepted():
        return False
    drop = QDropEvent(p, Qt.CopyAction, md, Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(target, drop)
    return drop.isAccepted()


@_DRAG_WARNINGS
def test_drop_an_image_on_a_geometry_in_the_tree(qtbot, win, png, tmp_path):
    sphere = _node(win, SPHERE)
    assert sphere.texture is None
    stack = win.doc.undo_stack
    n = stack.count()
    assert _drop(win.tree.view.viewport(), _row_pos(win, sphere), png)
    assert sphere.texture is not None and sphere.texture.image == png
    assert stack.count() == n + 1
    panel = win.inspector.panel  # the geometry is selected; its own texture shows
    assert panel.node is sphere and panel.own_texture.isChecked()
    assert panel._tex_panel is not None and "16 x 8" in panel._tex_panel.view.info.text()
    stack.undo()
    assert sphere.texture is None
    assert not win.inspector.panel.own_texture.isChecked()
    stack.redo()
    assert sphere.texture.image == png and sphere.texture.resolve().width == 16
    # not an image: one line, nothing changed
    notes = tmp_path / "notes.txt"
    notes.write_text("hello")
    assert not _drop(win.tree.view.viewport(), _row_pos(win, sphere), str(notes))  # ignored
    assert stack.count() == n + 1 and sphere.texture.image == png
    msg = win.statusBar().currentMessage()
    assert "notes.txt is not an image" in msg and "\n" not in msg


@_DRAG_WARNINGS
def test_drop_an_image_on_a_texture_node_in_the_tree(qtbot, win, png):
    tex = Texture("Tex")
    win.doc.add_node(win.doc.scene.root, tex)
    qtbot.wait(20)
    assert _drop(win.tree.view.viewport(), _row_pos(win, tex), png)
    assert tex.image == png
    win.doc.undo_stack.undo()
    assert tex.image == "builtin:checkerboard"


@_DRAG_WARNINGS
def test_drop_an_image_on_a_shape_in_the_viewport(qtbot, win, png):
    vp = win.viewport
    hit_at = None
    for y in range(vp.height() // 8, vp.height(), vp.height() // 8):
        for x in range(vp.width() // 8, vp.width(), vp.width() // 8):
            if vp.pick_at(x, y) is not None:
                hit_at = QPoint(x, y)
                break
        if hit_at is not None:
            break
    assert hit_at is not None, "nothing drawn to drop on"
    geo = vp.pick_at(hit_at.x(), hit_at.y()).path[-1]
    had = geo.texture
    n = win.doc.undo_stack.count()
    assert _drop(vp, hit_at, png)
    assert geo.texture is not None and geo.texture.image == png
    assert win.doc.undo_stack.count() == n + 1
    win.doc.undo_stack.undo()
    assert geo.texture is had


def test_own_texture_check_box_of_a_geometry(qtbot, win, png, monkeypatch):
    sphere = _node(win, SPHERE)
    panel = _show(qtbot, win, sphere)
    stack = win.doc.undo_stack
    n = stack.count()
    box = panel.own_texture
    win.inspector.ensureWidgetVisible(box)
    qtbot.mouseClick(box, Qt.LeftButton, pos=QPoint(8, box.height() // 2))  # on the box itself
    assert sphere.texture is not None and stack.count() == n + 1
    sub = panel._tex_panel
    assert sub is not None and sub.node is sphere.texture
    _key(qtbot, win, sub.ctls["wrap_t"].combo, Qt.Key_Down)  # an edit of the own texture ...
    assert sphere.texture.wrap_t == "clamp"
    assert stack.count() == n + 2 and sphere.name in stack.text(n + 1)  # ... names the geometry
    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(lambda *a, **k: (png, "")))
    win.inspector.ensureWidgetVisible(sub.choose)  # scrolled to, as a person would
    qtbot.wait(20)
    qtbot.mouseClick(sub.choose, Qt.LeftButton)
    assert sphere.texture.image == png and stack.count() == n + 3
    stack.undo()
    assert sphere.texture.image == "builtin:checkerboard"
    stack.undo()
    assert sphere.texture.wrap_t == "repeat"
    stack.undo()
    assert sphere.texture is None and not win.inspector.panel.own_texture.isChecked()


def test_the_levels_of_a_large_image_follow_once_the_panel_shows(qtbot, win, tmp_path,
                                                                  monkeypatch):
    from PIL import Image

    path = tmp_path / "big.png"
    Image.fromarray(np.full((1024, 1024, 3), 90, np.uint8)).save(path)
    tex, panel = _texture(qtbot, win)
    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(lambda *a, **k: (str(path), "")))
    qtbot.mouseClick(panel.choose, Qt.LeftButton)
    assert tex.image == str(path)
    qtbot.waitUntil(lambda: panel.mips.labels()[:1] == ["1024x1024"], timeout=10000)
    assert len(panel.mips.labels()) == 11 and panel.mips.labels()[-1] == "1x1"
    assert panel.mip_note.text().startswith("11 levels")
    # shown again (selected again): the levels are not made again
    from renderer import imaging

    monkeypatch.setattr(imaging, "mipmap_chain", lambda *a, **k: pytest.fail("made again"))
    again = _show(qtbot, win, tex)
    assert again.mips.labels()[0] == "1024x1024"
