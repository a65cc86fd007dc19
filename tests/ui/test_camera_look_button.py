"""Issue 8 item 19: the Camera panel's "Look through this camera" button follows the view."""

import os

import numpy as np
import pytest
from clicks import drag, select_in_tree
from PySide6.QtCore import QPoint, Qt

from renderer import math as fm

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")






def _through(vp, cam):
    view, proj = vp.view_projection()
    return np.allclose(view, fm.invert(vp.scene.world_matrix(cam))) and np.allclose(
        proj, cam.projection_matrix(cam.aspect or vp.width() / vp.height()))


def _button(win):
    from widgets.panels.camera import CameraPanel

    return win.inspector.findChild(CameraPanel).look


def test_one_click_looks_through_and_the_button_follows_the_view(qtbot, win):
    vp, cam = win.viewport, win.doc.scene.active_camera
    c = vp.rect().center()
    drag(qtbot, vp, c, c + QPoint(60, 0))  # the free camera; the scene camera is still active
    select_in_tree(qtbot, win, cam)
    look = _button(win)
    assert not look.isChecked() and look.text() == "Look through this camera"
    qtbot.mouseClick(look, Qt.LeftButton)  # one click
    assert vp.look_through is cam and _through(vp, cam)
    assert look.isChecked() and look.text() == "Stop looking through this camera"
    assert win.doc.scene.active_camera is cam
    drag(qtbot, vp, c, c + QPoint(0, 50))  # orbit away
    assert not _through(vp, cam)
    assert not look.isChecked() and look.text() == "Look through this camera"
    qtbot.mouseClick(look, Qt.LeftButton)  # one click looks through again
    assert _through(vp, cam) and look.isChecked()
    qtbot.mouseClick(look, Qt.LeftButton)  # and one click stops: the free camera, same camera active
    assert vp.look_through is None and not look.isChecked()
    assert win.doc.scene.active_camera is cam


def test_one_click_on_an_inactive_camera_makes_it_active_and_looks_through(qtbot, win):
    from renderer.scene import Camera

    win.add_node(Camera(name="Second camera"))
    cam = next(n for n in win.doc.scene.nodes if n.name == "Second camera")
    select_in_tree(qtbot, win, cam)
    look = _button(win)
    assert not look.isChecked()
    qtbot.mouseClick(look, Qt.LeftButton)
    assert win.doc.scene.active_camera is cam and _through(win.viewport, cam)
    assert look.isChecked() and look.text().startswith("Stop")


def test_an_old_camera_panel_does_not_follow_the_view_after_it_is_replaced(qtbot, win):
    vp, cam = win.viewport, win.doc.scene.active_camera
    select_in_tree(qtbot, win, cam)
    assert _button(win).isChecked()
    select_in_tree(qtbot, win, win.doc.scene.find(win.doc.scene.root.children[-1].id))  # another panel
    c = vp.rect().center()
    drag(qtbot, vp, c, c + QPoint(40, 10))  # view_changed: the deleted panel is not called
    vp.reset_view()
    assert vp.look_through is cam


def test_f_leaves_the_camera_and_one_click_looks_through_again(qtbot, win):
    """The trial's steps: look through the camera, select it, press F over the viewport: the
    button unchecks with the View menu, and one click looks through it again (no "Free camera"
    step in the history)."""
    vp, cam = win.viewport, win.doc.scene.active_camera
    select_in_tree(qtbot, win, cam)
    look = _button(win)
    if not look.isChecked():
        qtbot.mouseClick(look, Qt.LeftButton)
    assert look.isChecked() and _through(vp, cam)
    vp.setFocus()
    qtbot.keyClick(vp, Qt.Key_F)
    assert not look.isChecked() and not win.actions["look"].isChecked()
    steps = win.doc.undo_stack.count()
    qtbot.mouseClick(look, Qt.LeftButton)
    assert _through(vp, cam) and look.isChecked() and win.doc.scene.active_camera is cam
    assert win.doc.undo_stack.count() == steps
