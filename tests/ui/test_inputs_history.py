"""Inspector inputs and the undo history, driven as a person drives them (keys typed into the
focused field, clicks on the spin box arrows): Ctrl+Z first reverts uncommitted typing, each
typed commit is one undo step, steps from 0 are the field's base step, the attenuation plot
keeps a fixed intensity axis, and the visible check box is worded as the tree's."""

import pytest
from inspector_helpers import fields as _fields
from inspector_helpers import node_named as _node
from inspector_helpers import show as _show
from PySide6.QtCore import QPoint, Qt
from PySide6.QtWidgets import QAbstractSpinBox, QStyle, QStyleOptionSlider, QStyleOptionSpinBox

from renderer.scene import Light


def _focus(qtbot, win, widget):
    win.activateWindow()
    widget.setFocus(Qt.OtherFocusReason)
    qtbot.waitUntil(widget.hasFocus, timeout=2000)


def _type(qtbot, spin, text):
    """Click into ``spin``'s text, select it all and type ``text`` (no Return)."""
    line = spin.lineEdit()
    qtbot.mouseClick(line, Qt.LeftButton)
    qtbot.keyClick(line, Qt.Key_A, Qt.ControlModifier)
    qtbot.keyClicks(line, text)


def _torus_copy(qtbot, win):
    """File > New, add a torus, Ctrl+D: the copy's Geometry panel."""
    win.actions["new"].trigger()
    qtbot.wait(20)
    win.add_primitive("torus")
    qtbot.wait(20)
    win.actions["duplicate"].trigger()  # Ctrl+D
    qtbot.wait(50)
    assert win.doc.undo_stack.count() == 2
    return win.inspector.panel


def test_ctrl_z_while_typing_reverts_the_text_and_not_the_document(qtbot, win):
    panel = _torus_copy(qtbot, win)
    spin = panel.params["sides"].spin
    _focus(qtbot, win, spin)
    _type(qtbot, spin, "24")
    assert spin.lineEdit().text() == "24"
    qtbot.keyClick(spin, Qt.Key_Z, Qt.ControlModifier)
    qtbot.wait(20)
    assert spin.lineEdit().text() == "16"
    assert win.doc.undo_stack.count() == 2 and win.doc.undo_stack.index() == 2
    assert panel.node.params["sides"] == 16
    # focus moving on commits nothing: the text is the committed value again
    qtbot.mouseClick(panel.params["rings"].spin.lineEdit(), Qt.LeftButton)
    qtbot.wait(20)
    assert win.doc.undo_stack.count() == 2 and panel.node.params["sides"] == 16
    spin = win.inspector.panel.params["sides"].spin
    _focus(qtbot, win, spin)
    # the text is committed again: the next Ctrl+Z undoes the document (the duplicate)
    qtbot.keyClick(spin, Qt.Key_Z, Qt.ControlModifier)
    qtbot.wait(20)
    assert win.doc.undo_stack.index() == 1


@pytest.mark.parametrize("redo_key", [(Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier),
                                      (Qt.Key_Y, Qt.ControlModifier)])
def test_redo_while_typing_keeps_the_text_and_the_document(qtbot, win, redo_key):
    panel = _torus_copy(qtbot, win)
    win.doc.undo_stack.undo()  # something to redo
    qtbot.wait(20)
    panel = win.inspector.panel
    torus = _node(win, "Torus")
    panel = _show(qtbot, win, torus)
    spin = panel.params["sides"].spin
    _focus(qtbot, win, spin)
    _type(qtbot, spin, "24")
    qtbot.keyClick(spin, *redo_key)
    qtbot.wait(20)
    assert spin.lineEdit().text() == "24"
    assert win.doc.undo_stack.index() == 1 and win.doc.undo_stack.count() == 2


def test_ctrl_z_while_typing_a_name_reverts_the_name(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    win.doc.set_params(sphere, {"radius": 2.0})  # an earlier, unrelated step
    line = _fields(_show(qtbot, win, sphere)).controls["name"].line
    _focus(qtbot, win, line)
    line.selectAll()
    qtbot.keyClicks(line, "Ball")
    qtbot.keyClick(line, Qt.Key_Z, Qt.ControlModifier)
    assert line.text() == sphere.name and win.doc.undo_stack.index() == 1
    assert sphere.params["radius"] == 2.0
    line.selectAll()
    qtbot.keyClicks(line, "Ball")
    qtbot.keyClick(line, Qt.Key_Return)
    assert sphere.name == "Ball" and win.doc.undo_stack.index() == 2
    line = _fields(win.inspector.panel).controls["name"].line
    _focus(qtbot, win, line)
    qtbot.keyClick(line, Qt.Key_Z, Qt.ControlModifier)
    assert win.doc.undo_stack.index() == 1 and sphere.name != "Ball"


def test_two_typed_commits_are_two_undo_steps(qtbot, win):
    t = _node(win, "makeTranslate(-2")
    x0 = t.translation[0]
    spin = _show(qtbot, win, t).ctl["translation"].spins[0]
    _focus(qtbot, win, spin)
    _type(qtbot, spin, "5")
    qtbot.keyClick(spin, Qt.Key_Return)
    spin = win.inspector.panel.ctl["translation"].spins[0]
    _type(qtbot, spin, "7")
    qtbot.keyClick(spin, Qt.Key_Return)
    qtbot.wait(20)
    assert t.translation[0] == pytest.approx(7.0)
    assert win.doc.undo_stack.count() == 2
    win.actions["undo"].trigger()
    assert t.translation[0] == pytest.approx(5.0)
    win.actions["undo"].trigger()
    assert t.translation[0] == pytest.approx(x0)


def _arrow_rect(spin, up=True):
    opt = QStyleOptionSpinBox()
    spin.initStyleOption(opt)
    sub = QStyle.SC_SpinBoxUp if up else QStyle.SC_SpinBoxDown
    return spin.style().subControlRect(QStyle.CC_SpinBox, opt, sub, spin)


def test_held_arrow_and_slider_drag_are_one_step_each(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    panel = _show(qtbot, win, sphere)
    spin = panel.params["radius"].spin
    r0 = sphere.params["radius"]
    # hold the up arrow: auto-repeat steps several times, one undo step
    up = _arrow_rect(spin).center()
    qtbot.mousePress(spin, Qt.LeftButton, pos=up)
    qtbot.wait(1200)
    qtbot.mouseRelease(spin, Qt.LeftButton, pos=up)
    assert sphere.params["radius"] > r0 + 0.025  # more than two steps of 0.01
    assert win.doc.undo_stack.count() == 1
    # quick clicks on the arrow are the same gesture
    qtbot.mouseClick(spin, Qt.LeftButton, pos=up)
    assert win.doc.undo_stack.count() == 1
    # a slider drag is one more step
    slider = win.inspector.panel.params["radius"].slider
    opt = QStyleOptionSlider()
    slider.initStyleOption(opt)
    handle = slider.style().subControlRect(QStyle.CC_Slider, opt, QStyle.SC_SliderHandle, slider)
    start = handle.center()
    qtbot.mousePress(slider, Qt.LeftButton, pos=start)
    for dx in range(5, 60, 5):
        qtbot.mouseMove(slider, start + QPoint(-dx, 0))
    qtbot.mouseRelease(slider, Qt.LeftButton, pos=start + QPoint(-55, 0))
    assert win.doc.undo_stack.count() == 2
    win.actions["undo"].trigger()
    win.actions["undo"].trigger()
    assert sphere.params["radius"] == pytest.approx(r0)


def test_steps_from_zero_are_the_fields_base_step(qtbot, win):
    t = _node(win, "makeTranslate(-2")
    win.doc.set_components(t, {"translation": (0.0, 0.0, 0.0)})
    spin = _show(qtbot, win, t).ctl["translation"].spins[0]
    _focus(qtbot, win, spin)
    qtbot.keyClick(spin, Qt.Key_Up)
    assert t.translation[0] == pytest.approx(0.1)
    qtbot.keyClick(spin, Qt.Key_Down)
    qtbot.keyClick(spin, Qt.Key_Down)
    assert t.translation[0] == pytest.approx(-0.1)
    # above 10 x the base step the step is proportional: from 120, Up gives 130
    spin = win.inspector.panel.ctl["translation"].spins[0]
    _type(qtbot, spin, "120")
    qtbot.keyClick(spin, Qt.Key_Return)
    spin = win.inspector.panel.ctl["translation"].spins[0]
    qtbot.keyClick(spin, Qt.Key_Up)
    assert t.translation[0] == pytest.approx(130.0)


def test_attenuation_steps_from_zero_by_its_base_step(qtbot, win):
    light = Light("Bulb", position=(0, 3, 3, 1))
    win.doc.add_node(win.doc.scene.root, light)
    win.doc.set_fields(light, {"linear_attenuation": 0.0, "quadratic_attenuation": 0.0})
    ctl = _fields(_show(qtbot, win, light)).controls
    spin = ctl["linear_attenuation"].spin
    assert spin.stepType() == QAbstractSpinBox.AdaptiveDecimalStepType
    qtbot.mouseClick(spin, Qt.LeftButton, pos=_arrow_rect(spin).center())
    assert light.linear_attenuation == pytest.approx(0.01)
    spin = _fields(win.inspector.panel).controls["quadratic_attenuation"].spin
    qtbot.mouseClick(spin, Qt.LeftButton, pos=_arrow_rect(spin).center())
    assert light.quadratic_attenuation == pytest.approx(0.001)


def test_attenuation_plot_keeps_its_intensity_axis_from_zero(qtbot, win):
    light = Light("Bulb", position=(0, 3, 3, 1))
    win.doc.add_node(win.doc.scene.root, light)
    panel = _show(qtbot, win, light)
    spin = _fields(panel).controls["linear_attenuation"].spin
    _focus(qtbot, win, spin)
    _type(qtbot, spin, "0.0001")
    qtbot.keyClick(spin, Qt.Key_Return)
    qtbot.wait(50)
    assert light.linear_attenuation == pytest.approx(0.0001)
    lo, hi = win.inspector.panel.att.getViewBox().viewRange()[1]
    assert lo == pytest.approx(0.0, abs=1e-9) and 1.0 < hi <= 1.2


def test_the_visible_check_box_records_hide_and_show(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    check = _fields(_show(qtbot, win, sphere)).controls["visible"].check
    qtbot.mouseClick(check, Qt.LeftButton, pos=QPoint(6, check.height() // 2))
    assert not sphere.visible
    assert win.doc.undo_stack.text(win.doc.undo_stack.index() - 1) == f"Hide {sphere.name}"
    check = _fields(win.inspector.panel).controls["visible"].check
    qtbot.mouseClick(check, Qt.LeftButton, pos=QPoint(6, check.height() // 2))
    assert sphere.visible
    assert win.doc.undo_stack.text(win.doc.undo_stack.index() - 1) == f"Show {sphere.name}"


def test_ctrl_z_after_clearing_a_field_puts_the_value_back(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    win.doc.set_params(sphere, {"step": 20.0})  # an earlier, unrelated step
    spin = _show(qtbot, win, sphere).params["step"].spin
    _focus(qtbot, win, spin)
    _type(qtbot, spin, "")
    qtbot.keyClick(spin.lineEdit(), Qt.Key_Backspace)
    assert spin.lineEdit().text() == ""
    qtbot.keyClick(spin, Qt.Key_Z, Qt.ControlModifier)
    assert spin.lineEdit().text() == "20" and win.doc.undo_stack.index() == 1
    qtbot.mouseClick(win.inspector.panel.params["radius"].spin.lineEdit(), Qt.LeftButton)
    qtbot.wait(20)
    assert sphere.params["step"] == 20 and win.doc.undo_stack.count() == 1
