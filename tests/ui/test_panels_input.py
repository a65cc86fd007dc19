"""Inspector inputs behave as in Blender / the three.js editor (issue 8, items 14 and 15):
ranges and steps fit the value, undo keys reach the application while a field has focus, the
wheel edits only a focused field, and an unchanged value never becomes an undo step."""

import pytest
from inspector_helpers import fields as _fields
from inspector_helpers import node_named as _node
from inspector_helpers import show as _show
from inspector_helpers import wheel as _wheel
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QAbstractSpinBox, QStyle, QStyleOptionSlider

from renderer.scene import Camera, Light


def test_radius_steps_and_slides_in_proportion_to_the_value(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    radius = _show(qtbot, win, sphere).params["radius"]
    radius.spin.setValue(1.25)
    assert sphere.params["radius"] == pytest.approx(1.25)
    assert radius.spin.stepType() == QAbstractSpinBox.AdaptiveDecimalStepType
    radius.spin.stepBy(1)  # one click on the up arrow
    assert sphere.params["radius"] == pytest.approx(1.35)
    # a 75-pixel drag of the slider handle changes the radius by a sensible factor
    slider = radius.slider
    opt = QStyleOptionSlider()
    slider.initStyleOption(opt)
    handle = slider.style().subControlRect(QStyle.CC_Slider, opt, QStyle.SC_SliderHandle, slider)
    start = handle.center()
    before = sphere.params["radius"]
    qtbot.mousePress(slider, Qt.LeftButton, pos=start)
    for dx in range(5, 80, 5):
        qtbot.mouseMove(slider, start + QPoint(dx, 0))
    qtbot.mouseRelease(slider, Qt.LeftButton, pos=start + QPoint(75, 0))
    after = sphere.params["radius"]
    assert before < after < 20 * before, (before, after)
    # the typed value is a step of its own, the arrow click another, the drag one more
    assert win.doc.undo_stack.count() == 3


def test_number_fields_have_the_ranges_of_what_they_edit(qtbot, win):
    light = Light("Spot", position=(0, 3, 3, 1), spot_cutoff=30, spot_exponent=8)
    win.doc.add_node(win.doc.scene.root, light)
    ctl = _fields(_show(qtbot, win, light)).controls
    assert (ctl["spot_exponent"].spin.minimum(), ctl["spot_exponent"].spin.maximum()) == (0, 128)
    assert (ctl["spot_cutoff"].spin.minimum(), ctl["spot_cutoff"].spin.maximum()) == (0, 180)
    for name in ("constant_attenuation", "linear_attenuation", "quadratic_attenuation"):
        spin = ctl[name].spin
        assert spin.minimum() == 0 and spin.maximum() <= 1e3
        assert spin.stepType() == QAbstractSpinBox.AdaptiveDecimalStepType
    green = _node(win, "Primitive(SPHERE, 1.0")
    mat = _show(qtbot, win, green)._mat_panel.parts[0].controls
    assert (mat["shininess"].spin.minimum(), mat["shininess"].spin.maximum()) == (0, 128)
    cam = _fields(_show(qtbot, win, _node(win, "Camera"))).controls
    assert (cam["fovy"].spin.minimum(), cam["fovy"].spin.maximum()) == (1, 179)
    assert cam["near"].spin.stepType() == QAbstractSpinBox.AdaptiveDecimalStepType
    state = _show(qtbot, win, None).rows
    assert state["fog_density"][1].rng.log and state["fog_density"][1].spin.minimum() == 0


def _focus(qtbot, win, widget):
    win.activateWindow()
    widget.setFocus(Qt.OtherFocusReason)
    qtbot.waitUntil(widget.hasFocus, timeout=2000)


@pytest.mark.parametrize("redo_key", ["Ctrl+Shift+Z", "Ctrl+Y"])
def test_undo_and_redo_keys_work_while_a_spin_box_has_focus(qtbot, win, redo_key):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    radius = _show(qtbot, win, sphere).params["radius"]
    r0 = sphere.params["radius"]
    radius.spin.setValue(2.0)
    assert win.doc.undo_stack.index() == 1
    spin = win.inspector.panel.params["radius"].spin
    _focus(qtbot, win, spin)
    qtbot.keyClick(spin, Qt.Key_Z, Qt.ControlModifier)
    assert win.doc.undo_stack.index() == 0 and sphere.params["radius"] == pytest.approx(r0)
    spin = win.inspector.panel.params["radius"].spin
    _focus(qtbot, win, spin)
    seq = QKeySequence(redo_key)[0]
    qtbot.keyClick(spin, seq.key(), seq.keyboardModifiers())
    assert win.doc.undo_stack.index() == 1 and sphere.params["radius"] == pytest.approx(2.0)


def test_ctrl_y_is_a_redo_shortcut(win):
    assert QKeySequence("Ctrl+Y") in win.actions["redo"].shortcuts()


def test_the_wheel_edits_only_a_focused_field(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    panel = _show(qtbot, win, sphere)
    spin = panel.params["radius"].spin
    r0 = sphere.params["radius"]
    win.activateWindow()
    win.tree.view.setFocus()
    assert not spin.hasFocus()
    ev = _wheel(spin)
    assert sphere.params["radius"] == r0 and win.doc.undo_stack.count() == 0
    assert not ev.isAccepted()  # passed on: Qt gives it to the scroll area
    assert spin.focusPolicy() == Qt.StrongFocus  # the wheel alone never focuses it
    ev = _wheel(panel.params["radius"].slider)
    assert not ev.isAccepted() and win.doc.undo_stack.count() == 0
    _focus(qtbot, win, spin)
    _wheel(spin)
    assert r0 < sphere.params["radius"] < 1.5 * r0 and win.doc.undo_stack.count() == 1


def test_return_on_an_unchanged_field_adds_no_history(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    panel = _show(qtbot, win, sphere)
    name = _fields(panel).controls["name"].line
    _focus(qtbot, win, name)
    qtbot.keyClick(name, Qt.Key_Return)
    spin = panel.params["radius"].spin
    qtbot.mouseClick(spin.lineEdit(), Qt.LeftButton)  # focus moves on
    _focus(qtbot, win, spin)
    qtbot.keyClick(spin, Qt.Key_Return)
    qtbot.mouseClick(name, Qt.LeftButton)
    assert win.doc.undo_stack.count() == 0
    _focus(qtbot, win, name)
    name.selectAll()
    qtbot.keyClicks(name, "Ball")
    qtbot.keyClick(name, Qt.Key_Return)
    qtbot.mouseClick(win.inspector.panel.params["radius"].spin.lineEdit(), Qt.LeftButton)
    assert sphere.name == "Ball" and win.doc.undo_stack.count() == 1


def test_setting_the_value_shown_emits_no_edit(qtbot, win):
    cam = Camera("C", eye=(0, 0, 5))
    win.doc.add_node(win.doc.scene.root, cam)
    count = win.doc.undo_stack.count()
    ctl = _fields(_show(qtbot, win, cam)).controls
    seen = []
    for c in ctl.values():
        c.edited.connect(lambda v, k: seen.append(v))
    ctl["eye"].spins[2].setValue(5.0)
    ctl["near"].spin.setValue(cam.near)
    ctl["name"].line.editingFinished.emit()
    assert seen == [] and win.doc.undo_stack.count() == count


def test_typing_a_number_then_return_then_a_click_is_one_step(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    panel = _show(qtbot, win, sphere)
    spin = panel.params["radius"].spin
    r0 = sphere.params["radius"]
    _focus(qtbot, win, spin)
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), "2")
    qtbot.keyClick(spin, Qt.Key_Return)
    qtbot.mouseClick(win.inspector.panel.params["step"].spin.lineEdit(), Qt.LeftButton)
    qtbot.wait(20)
    assert sphere.params["radius"] == pytest.approx(2.0)
    assert win.doc.undo_stack.count() == 1
    win.doc.undo_stack.undo()
    assert sphere.params["radius"] == r0
