"""Normals and two-sided materials in the app: Edit > Normals and the Geometry panel's Normals box
edit through the undo stack, Ctrl+Shift+N flips, View > Normals draws the lines in the viewport,
the Material panel's face choice sets a back material, and it is all saved and loaded."""

import os

import numpy as np
import pytest
from PySide6.QtCore import Qt

from renderer.normals_overlay import COLORS
from renderer.scene import Geometry, Material, Transform

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _ball(win):
    """A torus in front of Example 6's camera, selected (its panel in the inspector)."""
    t = Transform(translation=(0.0, 0.0, 1.5))
    win.add_node(t)
    g = Geometry("torus", "Ring", params={"inner": 0.3, "outer": 0.8})
    win.doc.add_node(t, g)
    win.selection.set([tuple(n.id for n in win.doc.scene.paths(g)[0])])
    return g


def _cyan(img):
    tip = np.array(COLORS["vertex"][:3]) * 255
    return (np.abs(img.astype(int) - tip).max(axis=2) < 40).sum()


def test_edit_menu_recomputes_normals_as_one_undo_step(qtbot, win):
    g = _ball(win)
    stack = win.doc.undo_stack
    n = stack.count()
    before = g.mesh
    win.actions["normals_face"].trigger()
    assert g.normals == "face" and g.mesh is not before
    corners = g.mesh.normals[g.mesh.indices]  # flat: every triangle's corners share its normal
    assert np.allclose(corners, corners[:, :1], atol=1e-6)
    assert stack.count() == n + 1 and "face normals" in stack.text(stack.count() - 1).lower()
    stack.undo()
    assert g.normals == "auto" and g.mesh is before


def test_ctrl_shift_n_flips_the_selected_geometry_and_the_picture_changes(qtbot, win, grab):
    g = _ball(win)
    qtbot.wait(20)
    lit = grab(win)
    win.activateWindow()
    win.tree.setFocus(Qt.OtherFocusReason)
    qtbot.waitUntil(win.tree.hasFocus, timeout=2000)
    qtbot.keyClick(win.tree, Qt.Key_N, Qt.ControlModifier | Qt.ShiftModifier)
    assert g.flip_normals is True
    flipped = grab(win)
    assert (np.abs(flipped.astype(int) - lit.astype(int)).max(axis=2) > 30).mean() > 0.01
    win.doc.undo_stack.undo()
    assert g.flip_normals is False


def test_view_normals_draws_lines_and_off_removes_them(qtbot, win, grab):
    _ball(win)
    qtbot.wait(20)
    assert _cyan(grab(win)) < 20
    win.actions["show_normals_vertex"].trigger()
    on = grab(win)
    assert _cyan(on) > 200
    assert win.normals_view.overlay.count > 0
    win.actions["normals_length_20"].trigger()
    assert _cyan(grab(win)) > _cyan(on)  # longer lines
    win.actions["normals_selected_only"].trigger()
    grab(win)
    assert win.normals_view.overlay.count == win.doc.scene.find(win.selection.current[-1]).mesh.vertex_count
    win.actions["show_normals_off"].trigger()
    assert _cyan(grab(win)) < 20


def test_the_geometry_panel_edits_normals_with_undo(qtbot, win):
    g = _ball(win)
    qtbot.wait(20)
    panel = win.inspector.panel
    assert panel.node is g
    combo = panel.normals.controls["normals"].combo
    combo.setFocus()
    qtbot.keyClick(combo, Qt.Key_Down)  # auto -> as built
    qtbot.keyClick(combo, Qt.Key_Down)  # -> average
    assert g.normals == "average"
    assert "1.80" in panel.normals_note.text()
    flip = panel.normals.controls["flip_normals"].check
    flip.click()
    assert g.flip_normals
    assert "flipped" in panel.normals_note.text()
    stack = win.doc.undo_stack
    stack.undo()
    stack.undo()
    assert g.flip_normals is False and g.normals == "as built"


def test_material_panel_face_choice_makes_a_back_material(qtbot, win, grab):
    win.doc.set_settings({"two_sided": True, "cull": "front"})  # the inside of the ring shows
    g = _ball(win)
    win.doc.edit(g, lambda n: setattr(n, "material", Material("m", diffuse=(0.9, 0.2, 0.1, 1))), "mat")
    qtbot.wait(20)
    panel = win.inspector.panel
    mp = panel._mat_panel
    assert mp is not None and mp.node is g.material
    both = grab(win)
    combo = mp.fields.controls["face"].combo
    combo.setFocus()
    qtbot.keyClick(combo, Qt.Key_Down)  # front and back -> front
    assert g.material.face == "front"
    assert "front faces only" in panel._mat_panel.face_note.text()
    front_only = grab(win)  # the back faces now have OpenGL's default (grey) material
    assert (np.abs(front_only.astype(int) - both.astype(int)).max(axis=2) > 30).mean() > 0.005
    win.doc.undo_stack.undo()
    assert g.material.face == "front_and_back"


def test_normals_and_faces_are_saved_and_loaded(qtbot, win, tmp_path):
    g = _ball(win)
    win.actions["normals_angle"].trigger()
    win.actions["normals_crease_45"].trigger()
    win.doc.edit(g, lambda n: setattr(n, "material", Material("m", face="back")), "mat")
    path = tmp_path / "normals.frustum"
    win.doc.save(path)
    from renderer.scene.serialize import load_scene

    back = load_scene(path).find(g.id)
    assert (back.normals, back.crease_angle) == ("angle", 45.0)
    assert back.material.face == "back"
    assert np.allclose(back.mesh.normals, g.mesh.normals)


def test_a_shape_has_no_normals_box_and_edit_normals_leaves_it_alone(qtbot, win):
    """A Shape's vertices carry their own normals (glNormal3f): the recompute and flip fields do
    not apply, so its panel has no Normals box and Edit > Normals says there is nothing to do."""
    from renderer.scene import Shape

    t = Transform(translation=(0.0, 0.0, 1.5))
    win.add_node(t)
    s = Shape("triangles", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], "tri")
    win.doc.add_node(t, s)
    win.selection.set([tuple(n.id for n in win.doc.scene.paths(s)[0])])
    qtbot.wait(20)
    assert win.inspector.panel.node is s and win.inspector.panel.normals is None
    n = win.doc.undo_stack.count()
    win.actions["normals_face"].trigger()
    assert win.doc.undo_stack.count() == n and s.normals == "auto"


def test_edit_normals_menu_checks_the_selected_geometrys_settings(qtbot, win):
    g = _ball(win)
    a = win.actions
    menu = a["normals_face"].parent()  # Edit > Normals
    assert menu.title() == "&Normals"
    menu.aboutToShow.emit()
    assert a["normals_auto"].isChecked() and not a["normals_face"].isChecked()
    assert a["normals_crease_180"].isChecked() and not a["flip_normals"].isChecked()
    a["normals_angle"].trigger()
    a["normals_crease_45"].trigger()
    assert g.normals == "angle" and g.crease_angle == 45.0
    menu.aboutToShow.emit()
    checked = [k for k in ("normals_average", "normals_area", "normals_angle", "normals_face",
                           "normals_as_built", "normals_auto") if a[k].isChecked()]
    assert checked == ["normals_angle"]
    assert a["normals_crease_45"].isChecked() and not a["normals_crease_180"].isChecked()
    a["flip_normals"].trigger()
    assert g.flip_normals is True
    menu.aboutToShow.emit()
    assert a["flip_normals"].isChecked()
    win.selection.set([])
    menu.aboutToShow.emit()
    assert not any(a[k].isChecked() for k in checked + ["flip_normals", "normals_crease_45"])
