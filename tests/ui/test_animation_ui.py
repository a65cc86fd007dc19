"""The animation clock in the window: Space plays and pauses, step advances, the panel's key
edits are undo steps, and the viewport shows the scene at the clock's time."""

import numpy as np
from clicks import double_click
from PySide6.QtCore import Qt

from app.clock import STEP
from renderer import math as fm
from renderer.scene import Keyframes
from renderer.scene.keys import Key


def _spin(win):
    return next(n for n in win.doc.scene.nodes if n.kind == "spin")


def _grab(win):
    img = win.viewport.grabFramebuffer()
    ptr = img.constBits()
    return np.frombuffer(ptr, np.uint8).reshape(img.height(), img.bytesPerLine() // 4, 4)[:, :, :3].copy()


def test_space_plays_and_pauses_and_the_triangle_turns(win, qtbot):
    win.open_example("1a")
    clock = win.animation.clock
    assert clock.scene is win.doc.scene and clock.time == 0.0 and not clock.playing
    assert win.animation.time_label.text() == "t = 0.00 s  (1 animated)"
    win.activateWindow()
    qtbot.waitUntil(win.isActiveWindow)
    win.viewport.setFocus()
    before = _grab(win)
    qtbot.keyClick(win.viewport, Qt.Key_Space)
    assert clock.playing and win.animation.actions["play"].text() == "Pause"
    qtbot.waitUntil(lambda: clock.time > 0.3, timeout=5000)
    qtbot.keyClick(win.viewport, Qt.Key_Space)
    assert not clock.playing and win.animation.actions["play"].text() == "Play"
    t = clock.time
    qtbot.wait(100)
    assert clock.time == t  # paused: the clock stands still
    assert win.animation.time_label.text().startswith(f"t = {t:.2f} s")
    qtbot.waitUntil(lambda: not np.array_equal(_grab(win), before), timeout=5000)
    assert np.isclose(_spin(win).angle_at(t), (30 + 60 * t) % 360)


def test_step_advances_one_frame_and_back_and_rewind(win, qtbot):
    win.open_example("colorcube")
    clock = win.animation.clock
    win.activateWindow()
    qtbot.waitUntil(win.isActiveWindow)
    win.viewport.setFocus()
    qtbot.keyClick(win.viewport, Qt.Key_Period)
    qtbot.keyClick(win.viewport, Qt.Key_Period)
    assert np.isclose(clock.time, 2 * STEP) and not clock.playing
    qtbot.keyClick(win.viewport, Qt.Key_Comma)
    assert np.isclose(clock.time, STEP)
    geo = next(n for n in win.doc.scene.nodes if n.kind == "geometry")
    stepped = win.doc.scene.world_matrix(geo).copy()
    win.animation.speed.setCurrentIndex(win.animation.speed.findText("2x"))
    win.animation.actions["step"].trigger()
    assert np.isclose(clock.time, 3 * STEP)  # a step at 2x moves two frames of time
    win.animation.actions["rewind"].trigger()
    assert clock.time == 0.0
    assert not np.allclose(win.doc.scene.world_matrix(geo), stepped)
    assert not win.doc.modified  # the clock is not an edit of the document


def test_keyframes_panel_adds_edits_and_removes_keys_as_undo_steps(win, qtbot):
    from widgets.panels.animation import KeyframesPanel

    scene = win.doc.scene
    k = Keyframes("Mover", keys=[Key(0.0), Key(2.0, (2, 0, 0), interpolation="smooth")])
    win.doc.add_node(scene.root, k)
    win.selection.set([(scene.root.id, k.id)])
    panel = win.inspector.panel
    assert isinstance(panel, KeyframesPanel) and panel.table.rowCount() == 2
    win.animation.clock.seek(1.0)
    assert panel.add_button.text() == "Add key at 1.00 s"
    depth = win.doc.undo_stack.index()
    qtbot.mouseClick(panel.add_button, Qt.LeftButton)
    assert [x.time for x in k.keys] == [0.0, 1.0, 2.0] and panel.table.rowCount() == 3
    assert np.allclose(k.keys[1].translation, (1, 0, 0))  # the pose there: halfway (linear)
    assert panel.selected() == 1 and win.doc.undo_stack.index() == depth + 1
    qtbot.mouseClick(panel.add_button, Qt.LeftButton)  # a second key at the same time: refused
    assert "has a key at 1 s already" in win.statusBar().currentMessage()
    assert len(k.keys) == 3 and win.doc.undo_stack.index() == depth + 1
    # the selected key's interpolation, then its translation, through the key editor
    panel.interpolation.combo.setCurrentIndex(panel.interpolation.options.index("step"))
    assert k.keys[1].interpolation == "step"
    spin = panel.translation.spins[1]
    spin.setValue(3.0)
    spin.editingFinished.emit()
    assert k.keys[1].translation == (1.0, 3.0, 0.0)
    # remove the key at 0 s
    panel.table.selectRow(0)
    qtbot.mouseClick(panel.remove_button, Qt.LeftButton)
    assert [x.time for x in k.keys] == [1.0, 2.0]
    for _ in range(3):
        win.doc.undo_stack.undo()
    assert [x.time for x in k.keys] == [0.0, 1.0, 2.0] and k.keys[1].interpolation == "linear"
    win.doc.undo_stack.undo()
    assert [x.time for x in k.keys] == [0.0, 2.0]
    assert win.inspector.panel.table.rowCount() == 2


def test_go_to_key_moves_the_clock_and_spin_edits_are_undoable(win, qtbot):
    win.open_example("1j")
    sp = _spin(win)
    path = next(p for p in win.doc.scene.paths(sp))
    win.selection.set([tuple(n.id for n in path)])
    panel = win.inspector.panel
    rate = panel.parts[0].controls["rate"]
    rate.spin.setValue(120.0)
    rate.spin.editingFinished.emit()
    assert sp.rate == 120.0
    win.animation.clock.seek(0.5)
    assert np.isclose(sp.angle_at(0.5), 90.0)
    assert "= 90.0\u00b0" in panel.now.text()  # (the inspector refreshed on the seek)
    win.animation.clock.seek(2.2483)  # the sum shown adds up (it read 30 + 60 x 2.25 = 164.9)
    text = panel.now.text()
    t, angle = float(text.split("\u00d7 ")[2].split(" =")[0]), float(text.split("= ")[-1].split("\u00b0")[0])
    assert angle == round((sp.phase + sp.rate * t) % 360, 1), text
    win.animation.clock.seek(0.5)
    win.doc.undo_stack.undo()
    assert sp.rate == 60.0
    # the world matrix follows the undo at the clock's time
    from renderer import math as fm

    assert np.allclose(sp.matrix, fm.rotate(30 + 60 * 0.5, 1, 1, 0))


def test_spin_the_selected_node_is_one_undo_step(win, qtbot):
    win.open_example("1k")
    scene = win.doc.scene
    ico = next(n for n in scene.nodes if n.kind == "geometry")
    path = tuple(n.id for n in scene.paths(ico)[0])
    win.selection.set([path])
    before = scene.world_matrix(ico).copy()
    depth = win.doc.undo_stack.index()
    win.animation.actions["wrap_spin"].trigger()
    spin = ico.parents[0]
    assert spin.kind == "spin" and win.doc.undo_stack.index() == depth + 1
    assert win.selection.current == path[:-1] + (spin.id,)
    assert np.allclose(scene.world_matrix(ico), before)  # at time 0 it has not turned yet
    win.animation.clock.step(3)
    assert not np.allclose(scene.world_matrix(ico), before)
    win.doc.undo_stack.undo()
    assert spin not in scene and ico.parents[0].kind == "transform"


def test_go_to_time_and_double_clicking_a_key_seek_the_clock(win, qtbot):
    scene = win.doc.scene
    k = Keyframes("Mover", keys=[Key(0.0), Key(2.5, (1, 0, 0))])
    win.doc.add_node(scene.root, k)
    win.animation.go_to_time(1.25)
    assert scene.time == 1.25 and win.animation.time_label.text().startswith("t = 1.25 s")
    assert np.allclose(k.matrix[:3, 3], (0.5, 0, 0))
    win.selection.set([(scene.root.id, k.id)])
    panel = win.inspector.panel
    qtbot.waitUntil(lambda: panel.table.isVisible() and panel.table.viewport().height() > 40)
    rect = panel.table.visualItemRect(panel.table.item(1, 0))
    assert rect.isValid(), rect
    double_click(qtbot, panel.table.viewport(), rect.center())
    assert scene.time == 2.5 and np.allclose(k.matrix[:3, 3], (1, 0, 0))
    qtbot.waitUntil(lambda: win.animation.time_label.text().startswith("t = 2.50 s"), timeout=3000)


def test_spinning_a_rotate_node_turns_about_its_axis(win, qtbot):
    """Spin the selected node on the course's glRotatef(theta, 1, 1, 0) spins about (1, 1, 0),
    so theta carries on from its frozen angle (it spun about y; found in the new-user trial)."""
    win.open_example("1c-open")
    scene = win.doc.scene
    rot = next(n for n in scene.nodes if n.kind == "transform" and "glRotatef" in n.name)
    win.selection.set([tuple(n.id for n in scene.paths(rot)[0])])
    win.animation.actions["wrap_spin"].trigger()
    spin = rot.parents[0]
    assert spin.kind == "spin" and spin.axis == (1.0, 1.0, 0.0)
    win.animation.clock.seek(0.5)  # 30 degrees more, about the same axis
    angle, axis = fm.Quat.from_matrix(scene.world_matrix(rot)).to_axis_angle()
    assert np.isclose(angle, 60.0, atol=1e-6) and np.allclose(axis, np.array([1, 1, 0]) / np.sqrt(2))


def test_the_toolbar_keeps_its_layout_while_playing_and_the_menu_shows_the_speed(win, qtbot):
    """(Found in the new-user trial: Play turning into Pause moved the speed box and the time;
    the Speed menu had no check mark.)"""
    ui = win.animation
    play = ui.toolbar.widgetForAction(ui.actions["play"])
    x = ui.speed.geometry().x()
    ui.actions["play"].trigger()
    qtbot.wait(50)
    assert ui.actions["play"].text() == "Pause" and ui.speed.geometry().x() == x and play.width() > 0
    ui.actions["play"].trigger()
    assert ui.speed_actions[1.0].isChecked()
    ui.speed_actions[2.0].trigger()
    assert ui.speed.currentData() == 2.0
    ui.speed.setCurrentIndex(ui.speed.findData(0.5))
    assert ui.speed_actions[0.5].isChecked() and not ui.speed_actions[2.0].isChecked()
