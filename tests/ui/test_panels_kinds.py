"""Panels show what applies to the node as it is now (issue 8, items 20 and 12): light and
camera fields by kind, plots that leave the wheel to the inspector, the geometry colour's
note, the View-menu override next to the scene's shading, an imported mesh's file."""

import numpy as np
import pytest
from inspector_helpers import fields as _fields
from inspector_helpers import node_named as _node
from inspector_helpers import show as _show
from inspector_helpers import wheel as _wheel
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLineEdit

from renderer.geometry import MeshData
from renderer.scene import Geometry, Light


def _row_shown(panel, name):
    f = _fields(panel)
    return f.form.isRowVisible(f.controls[name])


ATT = ("constant_attenuation", "linear_attenuation", "quadratic_attenuation")
SPOT = ("spot_direction", "spot_exponent", "spot_cutoff")


@pytest.mark.parametrize(
    "position, cutoff, att, spot",
    [((1, 1, 1, 0), 180, False, False), ((0, 3, 3, 1), 180, True, False), ((0, 3, 3, 1), 30, True, True)],
    ids=["directional", "point", "spot"],
)
def test_light_fields_follow_the_kind(qtbot, win, position, cutoff, att, spot):
    light = Light("L", position=position, spot_cutoff=cutoff)
    win.doc.add_node(win.doc.scene.root, light)
    panel = _show(qtbot, win, light)
    assert all(_row_shown(panel, n) == att for n in ATT)
    assert all(_row_shown(panel, n) == spot for n in SPOT)
    assert panel.att.isVisibleTo(panel) == att and panel.spot.isVisibleTo(panel) == spot
    if not spot:  # the kind menu makes it a spot: the spot rows appear
        panel.kind.combo.setCurrentIndex(panel.kind.options.index("spot"))
        assert light.light_kind == "spot"
        assert all(_row_shown(win.inspector.panel, n) for n in SPOT + ATT)


def test_light_plots_leave_the_wheel_to_the_inspector(qtbot, win):
    light = Light("Spot", position=(0, 3, 3, 1), spot_cutoff=30, spot_exponent=8)
    win.doc.add_node(win.doc.scene.root, light)
    plot = _show(qtbot, win, light).att
    win.activateWindow()
    win.tree.view.setFocus()
    before = plot.viewRange()
    ev = _wheel(plot.viewport())
    assert plot.viewRange() == before  # not zoomed
    assert not ev.isAccepted()  # passed on to the scroll area


def test_camera_shows_the_parameters_of_its_projection(qtbot, win):
    cam = _node(win, "Camera")
    assert cam.projection == "perspective" and cam.aspect is None
    panel = _show(qtbot, win, cam)
    assert _row_shown(panel, "fovy") and _row_shown(panel, "aspect")
    assert not any(_row_shown(panel, n) for n in ("left", "right", "bottom", "top"))
    aspect = _fields(panel).controls["aspect"]
    assert "auto" in aspect.spin.text()  # None: follows the viewport, not a blank field
    aspect.spin.setValue(1.5)
    assert cam.aspect == pytest.approx(1.5)
    aspect.spin.setValue(aspect.spin.minimum())
    assert cam.aspect is None
    _fields(win.inspector.panel).controls["projection"].combo.setCurrentText("orthographic")
    panel = win.inspector.panel
    assert cam.projection == "orthographic"
    assert all(_row_shown(panel, n) for n in ("left", "right", "bottom", "top"))
    assert not _row_shown(panel, "fovy") and not _row_shown(panel, "aspect")


def test_geometry_colour_says_when_its_material_wins(qtbot, win):
    blue = _node(win, "Primitive(SPHERE, 2.5, 20)")
    assert blue.material is not None and win.doc.scene.settings.lighting
    panel = _show(qtbot, win, blue)
    note = panel.color_note.text()
    assert "not drawn" in note and "its own material" in note
    win.doc.set_settings({"lighting": False})
    assert win.inspector.panel.color_note.text().startswith("drawn")
    win.doc.set_settings({"lighting": True, "color_material": True})
    assert "colour material" in win.inspector.panel.color_note.text()


def test_scene_shading_shows_the_view_menu_override(qtbot, win):
    panel = _show(qtbot, win, None)
    form, note = panel.view_notes["shading"]
    assert not form.isRowVisible(note)
    win.set_override("shading", "flat")
    qtbot.waitUntil(lambda: form.isRowVisible(note), timeout=3000)
    assert "flat" in note.text() and "View > Shading" in note.text()
    assert panel.rows["shading"][1].combo.currentText() == "gouraud"  # the scene's own value
    win.set_override("shading", None)
    qtbot.waitUntil(lambda: not form.isRowVisible(note), timeout=3000)


def test_imported_mesh_shows_its_file(qtbot, win, tmp_path):
    path = str(tmp_path / "models" / "bunny.obj")
    mesh = MeshData(np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0)], float), [(0, 1, 2)], name="bunny")
    geo = Geometry(mesh=mesh, source=path, name="bunny")
    win.doc.add_node(win.doc.scene.root, geo)
    panel = _show(qtbot, win, geo)
    fields = [w for w in panel.findChildren(QLineEdit) if w.text() == path]
    assert len(fields) == 1
    src = fields[0]
    assert src.isReadOnly() and path in src.toolTip() and src.isVisibleTo(panel)
    src.selectAll()
    assert src.selectedText() == path
    assert win.inspector.horizontalScrollBar().maximum() == 0


def test_colour_swatch_opens_a_popup_that_edits_the_colour(qtbot, win):
    red = _node(win, "Primitive(SPHERE, 2.5, 10)")
    panel = _show(qtbot, win, red)
    diffuse = panel._mat_panel.parts[0].controls["diffuse"]
    assert not diffuse.popup.isVisible()
    qtbot.mouseClick(diffuse.button, Qt.LeftButton)
    qtbot.waitUntil(diffuse.popup.isVisible, timeout=2000)
    assert diffuse.screen().availableGeometry().contains(diffuse.popup.frameGeometry())
    diffuse.vec.spins[1].setValue(0.5)
    assert red.material.diffuse[1] == pytest.approx(0.5)
    assert "0.5" in win.inspector.panel._mat_panel.parts[0].controls["diffuse"].button.text()
    assert win.doc.undo_stack.count() == 1


def test_undo_works_from_the_colour_popup(qtbot, win):
    red = _node(win, "Primitive(SPHERE, 2.5, 10)")
    before = red.material.diffuse
    diffuse = _show(qtbot, win, red)._mat_panel.parts[0].controls["diffuse"]
    qtbot.mouseClick(diffuse.button, Qt.LeftButton)
    qtbot.waitUntil(diffuse.popup.isVisible, timeout=2000)
    spin = diffuse.vec.spins[0]
    spin.setValue(0.2)
    assert red.material.diffuse[0] == pytest.approx(0.2)
    qtbot.waitUntil(spin.hasFocus, timeout=2000)
    qtbot.keyClick(spin, Qt.Key_Z, Qt.ControlModifier)
    assert red.material.diffuse == before and win.doc.undo_stack.index() == 0
