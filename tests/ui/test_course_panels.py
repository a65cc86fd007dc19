"""Issue 11 item 5 in the app: the Course programs dock (Examples 2, 3, 3a, 4 and the open
scene's traversal) and Example 1g's event table over the viewport, whose keys do what the
listing's do."""

import os

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from renderer.scene import Group
from renderer.traversal_print import traversal_lines

SCRATCH = os.environ.get("FRUSTUM_SHOTS")  # a folder for screenshots to look at, if set


def _trigger(win, name):
    win.actions[name].trigger()


def _pick(qtbot, combo, data):
    """Choose ``data`` in ``combo`` by keyboard, as a user would."""
    combo.setFocus()
    target = combo.findData(data)
    assert target >= 0
    while combo.currentIndex() != target:
        qtbot.keyClick(combo, Qt.Key_Down if combo.currentIndex() < target else Qt.Key_Up)


def test_help_course_programs_shows_3a_and_the_scenes_traversal(qtbot, win):
    panel = win.course_panel
    _trigger(win, "course_programs")
    qtbot.waitUntil(lambda: win.course_dock.isVisible())
    _pick(qtbot, panel.program, "3a")
    assert panel.output.toPlainText().splitlines()[-1] == "Point P' = MP: (4,6,8,1)"
    assert "as the course says" in panel.notes.text()
    assert not panel.order.isEnabled()
    _pick(qtbot, panel.program, "2")
    assert "Normalise d gives=12.6886" in panel.output.toPlainText()
    win.open_example("4")
    _pick(qtbot, panel.program, "traversal")
    _pick(qtbot, panel.order, "bfs")
    assert panel.order.isEnabled()
    assert panel.output.toPlainText().splitlines() == traversal_lines(win.doc.scene, "bfs")
    assert panel.output.toPlainText().splitlines()[1].strip() == "2. Dummy A  (group, depth 1)"
    _pick(qtbot, panel.style_, "course")
    _pick(qtbot, panel.order, "dfs-post")
    assert panel.output.toPlainText().splitlines()[0] == "Updating Dummy AA scene object"
    # an edit (undoable) shows up in the printout; undo takes it away again
    win.doc.add_node(win.doc.scene.root, Group("Dummy C"))
    qtbot.waitUntil(lambda: "Updating Dummy C scene object" in panel.output.toPlainText())
    win.doc.undo_stack.undo()
    qtbot.waitUntil(lambda: "Dummy C" not in panel.output.toPlainText())


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700)])
def test_course_dock_fits_without_sideways_scrolling(qtbot, win, size):
    win.resize(*size)
    win.show_course_programs("3")
    qtbot.waitUntil(lambda: win.course_dock.isVisible())
    qtbot.wait(50)
    out = win.course_panel.output
    assert not out.horizontalScrollBar().isVisible()
    assert win.course_panel.program.width() <= win.course_dock.width()
    if SCRATCH:
        win.grab().save(f"{SCRATCH}/course-dock-{size[0]}x{size[1]}.png")


def test_1g_shows_its_events_and_its_keys_change_the_field_of_view(qtbot, win):
    vp = win.viewport
    assert not vp.course_events.isVisible()
    win.open_example("1g")
    qtbot.waitUntil(lambda: vp.course_events.isVisible())
    text = vp.course_events.text()
    assert "VK_LEFT" in text and "increaseFOV" in text and "setFOV(60)" in text
    vp.setFocus()
    qtbot.keyClick(vp, Qt.Key_Right)  # increaseFOV
    assert vp.look_through is None and vp.camera.fovy == pytest.approx(61.0)
    qtbot.keyClick(vp, Qt.Key_Left)
    qtbot.keyClick(vp, Qt.Key_Left)  # decreaseFOV twice
    assert vp.camera.fovy == pytest.approx(59.0)
    qtbot.keyClick(vp, Qt.Key_S)
    assert vp.camera.fovy == pytest.approx(60.0)
    # a left drag moves the view (the listing's offsets), it does not orbit
    yaw, target = vp.camera.yaw, np.array(vp.camera.target, dtype=float)
    qtbot.mousePress(vp, Qt.LeftButton, pos=QPoint(100, 100))
    for x in range(104, 160, 8):
        qtbot.mouseMove(vp, QPoint(x, 100))
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=QPoint(160, 100))
    assert vp.camera.yaw == yaw and not np.allclose(vp.camera.target, target)
    # the right button: setFOV(60) and the offsets back to 0, the scene's camera again
    qtbot.mouseClick(vp, Qt.RightButton, pos=QPoint(120, 120))
    assert vp.look_through is win.doc.scene.active_camera and vp.look_through.fovy == 60
    if SCRATCH:
        win.grab().save(f"{SCRATCH}/1g.png")
    win.open_example("1f")  # any other scene: the table goes, the arrows nudge again
    qtbot.waitUntil(lambda: not vp.course_events.isVisible())
    assert vp.course_events.key_for(Qt.Key_Left) == Qt.Key_Left
