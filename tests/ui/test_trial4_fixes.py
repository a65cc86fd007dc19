"""Fixes from the fourth new-user trial: combo boxes that took the inspector's wheel, the
mip-level legend's level count, importing while looking through a camera, cut-off status-bar
messages, a colour popup that made several undo steps, and the mesh filter's "*.stl_ascii"."""

import os

import numpy as np
import pytest
from inspector_helpers import show as _show
from inspector_helpers import wheel as _wheel
from PySide6.QtCore import Qt

from renderer import math as fm
from renderer.scene import Texture

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _texture(qtbot, win, **fields):
    tex = Texture("Tex", **fields)
    win.doc.add_node(win.doc.scene.root, tex)
    return tex, _show(qtbot, win, tex)


# 1. combo boxes and the wheel ------------------------------------------------------------------
def _pick_from_popup(qtbot, combo, steps=1):
    """What a person does: click the combo (it opens its popup and takes focus), move down
    ``steps`` rows and press Return in the popup."""
    combo.window().activateWindow()
    qtbot.mouseClick(combo, Qt.LeftButton)
    view = combo.view()
    qtbot.waitUntil(view.isVisible, timeout=2000)
    for _ in range(steps):
        qtbot.keyClick(view, Qt.Key_Down)
    qtbot.keyClick(view, Qt.Key_Return)
    qtbot.waitUntil(lambda: not view.isVisible(), timeout=2000)


def test_a_combo_just_picked_from_leaves_the_wheel_to_the_inspector(qtbot, win):
    tex, panel = _texture(qtbot, win)
    combo = panel.presets
    stack = win.doc.undo_stack
    _pick_from_popup(qtbot, combo)
    picked, n = combo.currentText(), stack.count()
    assert picked != "custom" and n >= 1
    qtbot.waitUntil(combo.hasFocus, timeout=2000)  # the click gave it focus, as in the trial
    for dy in (-120, -120, 120):
        ev = _wheel(combo, dy)
        assert not ev.isAccepted()  # passed on: the scroll area scrolls
    assert combo.currentText() == picked and stack.count() == n


def test_every_inspector_combo_ignores_the_wheel_focused_or_not(qtbot, win):
    from PySide6.QtWidgets import QComboBox

    from renderer.scene import Geometry

    tex, _panel = _texture(qtbot, win, wrap_s="clamp")
    geo = next(n for n in win.doc.scene.nodes if isinstance(n, Geometry))
    seen = 0
    for node in (tex, geo, None):
        combos = [*_show(qtbot, win, node).findChildren(QComboBox)]
        if node is None:
            combos.append(win.view_camera.kind)
        seen += len(combos)
        _check_wheel(combos)
    assert seen >= 10
    assert win.viewport.camera.projection == "perspective"


def _check_wheel(combos):
    win = combos[0].window()
    win.activateWindow()
    for c in combos:
        assert c.focusPolicy() == Qt.StrongFocus, c
        before = c.currentIndex()
        for focused in (False, True):
            if focused:
                c.setFocus(Qt.OtherFocusReason)
            ev = _wheel(c, -120)
            assert not ev.isAccepted() and c.currentIndex() == before, c


def test_the_keyboard_still_steps_a_focused_combo(qtbot, win):
    tex, panel = _texture(qtbot, win)
    combo = panel.ctls["wrap_s"].combo
    win.activateWindow()
    combo.setFocus(Qt.OtherFocusReason)
    qtbot.waitUntil(combo.hasFocus, timeout=2000)
    qtbot.keyClick(combo, Qt.Key_Down)
    assert tex.wrap_s == "clamp"


# 2. the mip-level legend shows the levels there are --------------------------------------------
def _mipmapped(win, image):
    for t in [n for n in win.doc.scene.nodes if isinstance(n, Texture)]:
        win.doc.edit(t, lambda n: n.set_fields(min_filter="linear_mipmap_linear"), "mip")
        win.doc.edit(t, lambda n, image=image: n.set_image(image), "image")


def _labels(legend):
    return [str(i) for i in range(len(legend.colors))]


def test_the_level_legend_shows_exactly_the_levels_of_the_textures_drawn(qtbot, win):
    from renderer.gl.textures import tint_colors

    win.open_example("7")
    _mipmapped(win, "builtin:checkerboard")  # 64x64: levels 0..6
    legend = win.viewport.legend
    win.actions["texture_debug_levels"].trigger()
    qtbot.waitUntil(legend.isVisible, timeout=3000)
    assert len(legend.colors) == 7 and len(legend.swatch_rects()) == 7  # (it showed 0..8)
    assert legend.levels == 7 and legend.text() == "mip level sampled"  # right when it shows
    assert legend.colors == [tuple(int(v) for v in c) for c in tint_colors(7)]
    assert win.viewport.rect().contains(legend.geometry())
    shot = legend.grab().toImage()
    last = legend.swatch_rects()[-1]
    c = shot.pixelColor(last.center().x(), last.center().y())
    assert max(abs(a - int(b)) for a, b in zip((c.red(), c.green(), c.blue()), tint_colors(7)[6],
                                                strict=True)) <= 2
    _mipmapped(win, "builtin:uv_grid")  # 256x256: levels 0..8, the legend follows
    qtbot.waitUntil(lambda: legend.levels == 9, timeout=3000)
    assert len(legend.swatch_rects()) == 9 and win.viewport.rect().contains(legend.geometry())


def test_the_level_legend_of_unmipmapped_textures_is_level_0_only(qtbot, win):
    win.open_example("7")  # GL_LINEAR minification: one level each
    legend = win.viewport.legend
    win.actions["texture_debug_levels"].trigger()
    qtbot.waitUntil(legend.isVisible, timeout=3000)
    assert len(legend.swatch_rects()) == 1 and legend.levels == 1


# 3. import while looking through a camera ----------------------------------------------------
def _corners(box):
    lo, hi = np.asarray(box)
    return [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]


def test_an_import_while_looking_through_a_camera_frames_the_mesh(qtbot, win, tmp_path):
    scene = win.doc.scene
    cam = scene.active_camera  # the default scene's camera
    assert cam is not None
    win.actions["look"].trigger()  # off: the free camera
    win.actions["look"].trigger()  # on again, as a person turns it on
    assert win.viewport.look_through is cam and win.actions["look"].isChecked()
    obj = tmp_path / "tetra.obj"
    obj.write_text("v 40 40 40\nv 41 40 40\nv 40 41 40\nv 40 40 41\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    win.import_mesh(obj)
    qtbot.waitUntil(lambda: any(n.name == "tetra" for n in scene.nodes), timeout=10000)
    node = next(n for n in scene.nodes if n.name == "tetra")
    qtbot.wait(50)
    vp = win.viewport
    view, proj = vp.view_projection()
    ndc = np.array([fm.transform_point(proj @ view, p)[:2] for p in _corners(scene.bounds(node))])
    assert np.all(np.abs(ndc) <= 1.0) and np.abs(ndc).max() > 0.3, ndc
    # the view left the camera, and the View menu and the Camera panel say so
    assert vp.look_through is None and not win.actions["look"].isChecked()
    assert scene.active_camera is cam  # the scene's camera is not changed


# 4. status-bar messages ------------------------------------------------------------------------
LONG = ("Imported a_mesh_with_a_rather_long_file_name_from_a_scanner.obj: 1,234,567 vertices, "
        "2,469,134 triangles, textured by a_texture_with_an_equally_long_name_4096x4096.png")


@pytest.mark.parametrize("size", [(1024, 700), (1280, 800)])
def test_a_long_status_message_elides_and_its_tooltip_has_all_of_it(qtbot, win, size):
    win.resize(*size)
    qtbot.wait(200)
    assert (win.width(), win.height()) == size, (win.size(), win.minimumSizeHint())
    bar = win.statusBar()
    win.status(LONG)
    qtbot.wait(20)
    assert bar.currentMessage() == LONG  # the whole text is still the message
    assert bar.toolTip() == LONG  # and it can be read whole
    shown = bar.shown_message()
    assert shown.endswith("\u2026") and LONG.startswith(shown[:-1]) and len(shown) > 40
    assert bar.fontMetrics().horizontalAdvance(shown) <= bar.message_rect().width()
    assert bar.message_rect().width() >= 0.45 * bar.width()  # permanent labels leave it room
    for lab in (win.fps_label, win.tri_label, win.draw_label):
        assert lab.isVisible() and lab.width() >= lab.fontMetrics().horizontalAdvance(lab.text())
    win.status("Saved")
    assert bar.shown_message() == "Saved" and bar.toolTip() == ""
    bar.clearMessage()
    assert bar.toolTip() == ""


# 5. one colour popup edit, one undo step ------------------------------------------------------
def _colour_controls(qtbot, win, which):
    """(the ColorEdit, a function reading the value it edits) for ``which``."""
    if which in ("border", "env"):
        tex, panel = _texture(qtbot, win, wrap_s="clamp", env_mode="blend")
        name = "border_color" if which == "border" else "env_color"
        return panel.ctls[name], lambda: getattr(tex, name)
    if which == "material":
        from inspector_helpers import node_named

        red = node_named(win, "Primitive(SPHERE, 2.5, 10)")
        panel = _show(qtbot, win, red)
        return panel._mat_panel.parts[0].controls["diffuse"], lambda: red.material.diffuse
    panel = _show(qtbot, win, None)  # the scene settings
    return panel.rows["fog_color"][1], lambda: win.doc.scene.settings.fog_color


def _type(qtbot, spin, text):
    qtbot.waitUntil(spin.hasFocus, timeout=2000)
    qtbot.keyClick(spin, Qt.Key_A, Qt.ControlModifier)
    qtbot.keyClicks(spin, text)


@pytest.mark.parametrize("which", ["border", "env", "material", "fog"])
def test_one_colour_popup_edit_is_one_undo_step(qtbot, win, which, monkeypatch):
    ctl, value = _colour_controls(qtbot, win, which)
    stack = win.doc.undo_stack
    before, n = value(), stack.count()
    qtbot.mouseClick(ctl.button, Qt.LeftButton)
    qtbot.waitUntil(ctl.popup.isVisible, timeout=2000)
    r, g, b = ctl.vec.spins[:3]
    _type(qtbot, r, "0.5")
    qtbot.keyClick(r, Qt.Key_Tab)  # on to green
    _type(qtbot, g, "0.25")
    qtbot.keyClick(g, Qt.Key_Tab)
    _type(qtbot, b, "0.125")
    qtbot.keyClick(b, Qt.Key_Return)
    qtbot.keyClick(b, Qt.Key_Up)  # and one arrow step
    ctl.popup.hide()  # closed (a click outside)
    assert tuple(value()[:3]) == pytest.approx((0.5, 0.25, 0.135)), value()
    assert stack.count() == n + 1, [stack.text(i) for i in range(n, stack.count())]
    stack.undo()
    assert tuple(value()) == pytest.approx(tuple(before))
    stack.redo()
    # a second opening of the popup is a second step
    qtbot.mouseClick(ctl.button, Qt.LeftButton)
    qtbot.waitUntil(ctl.popup.isVisible, timeout=2000)
    _type(qtbot, ctl.vec.spins[0], "0.75")
    qtbot.keyClick(ctl.vec.spins[0], Qt.Key_Return)
    ctl.popup.hide()
    assert stack.count() == n + 2 and value()[0] == pytest.approx(0.75)


def test_the_colour_dialog_from_the_popup_joins_the_popup_edit(qtbot, win, monkeypatch):
    from PySide6.QtGui import QColor
    from PySide6.QtWidgets import QColorDialog

    ctl, value = _colour_controls(qtbot, win, "border")
    stack = win.doc.undo_stack
    n = stack.count()
    qtbot.mouseClick(ctl.button, Qt.LeftButton)
    qtbot.waitUntil(ctl.popup.isVisible, timeout=2000)
    _type(qtbot, ctl.vec.spins[0], "0.5")
    qtbot.keyClick(ctl.vec.spins[0], Qt.Key_Return)
    monkeypatch.setattr(QColorDialog, "getColor", staticmethod(lambda *a, **k: QColor(255, 0, 0)))
    ctl._pick()  # the popup's Dialog... button
    assert tuple(value()) == pytest.approx((1.0, 0.0, 0.0, 1.0))
    assert stack.count() == n + 1


# 6. the mesh filter ---------------------------------------------------------------------------
def test_the_import_dialog_filter_lists_only_real_suffixes():
    import re

    from app.import_export import IMPORT_FILTER

    meshes, everything = IMPORT_FILTER.split(";;")
    assert everything == "All files (*)"
    patterns = re.fullmatch(r"Models \((.*)\)", meshes).group(1).split()
    assert "*.stl" in patterns and "*.obj" in patterns
    assert "*.stl_ascii" not in patterns
    assert all(re.fullmatch(r"\*\.[a-z0-9]+", p) for p in patterns), patterns
