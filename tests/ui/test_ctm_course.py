"""Issue 11 items 3 and 4 in the app: F1 as the course's Example 3c message box (the node's own
matrix and its decomposition, both print orders, the 3b note), and the camera's extra projection
calls (Example 1d's glTranslatef on the projection stack) edited on the camera panel."""

import os
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import Qt

from renderer import math as fm
from renderer.math import glcalls

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")

SHOTS = Path(os.environ.get("FRUSTUM_SHOTS", "/tmp/gui-f1"))


def _open(win, key):
    acts = {a.text().split(":")[0]: a for a in win.example_menu.actions()}
    acts[key].trigger()
    assert win.windowTitle().startswith(f"Example {key}")


def _node(win, prefix):
    return next(n for n in win.doc.scene.nodes if n.name.startswith(prefix))


def _select(qtbot, win, node):
    idx = win.tree.index_of_path(tuple(n.id for n in win.doc.scene.paths(node)[0]))
    assert idx.isValid()
    view = win.tree.view
    view.scrollTo(idx)
    qtbot.mouseClick(view.viewport(), Qt.LeftButton, pos=view.visualRect(idx).center())


def _f1(qtbot, win):
    win.activateWindow()
    qtbot.waitUntil(win.isActiveWindow)
    qtbot.keyClick(win.viewport, Qt.Key_F1)
    qtbot.waitUntil(win.ctm.isVisible)
    return win.ctm


def test_f1_on_example_3b_reads_45_degrees_about_y_and_the_course_note(qtbot, win):
    _open(win, "3b")
    c = _node(win, "C = T(P)")
    _select(qtbot, win, c)
    dlg = _f1(qtbot, win)
    qtbot.waitUntil(lambda: dlg.report is not None and dlg.report.node_name == c.name)
    text = dlg.view.toPlainText()
    # the node's own matrix decomposes as the course's 45 degrees about y ...
    assert "decomposition of M (the node's local matrix)" in text
    assert "rotation: 45.000 deg about [0.0, 1.0, 0.0]" in text.replace("\xa0", " ")
    assert "translation: [-2.0355, 0.0, 2.0858]" in text
    # ... while the modelview (with the tilted view) is about 50 degrees about a tilted axis
    assert dlg.report.decomposition["rotation"].startswith("49.99")
    # both print orders: the translation is the last column in math order, the last row of 16
    assert "glGetFloatv float[16], a column a line" in text and "math order (rows)" in text
    assert "-2.0355   0.0000   2.0858   1.0000" in text
    # the course's printed C, the correct one and why
    assert "Course note (Example 3b)" in text
    assert "-2.74  0.00 -7.21  1.00" in text and "Why they differ" in text
    # the projection as the GL calls that build it
    assert "glMatrixMode(GL_PROJECTION);\nglLoadIdentity();\ngluPerspective(45," in text
    SHOTS.mkdir(parents=True, exist_ok=True)
    dlg.grab().save(str(SHOTS / "f1_3b.png"))
    dlg.view.verticalScrollBar().setValue(dlg.view.verticalScrollBar().maximum() // 2)
    dlg.grab().save(str(SHOTS / "f1_3b_mid.png"))
    assert dlg.view.horizontalScrollBar().maximum() == 0


def test_extra_projection_typed_on_the_camera_panel_is_one_undo_step(qtbot, win):
    _open(win, "1d-ortho")
    cam = win.doc.scene.active_camera
    _select(qtbot, win, cam)
    panel = win.inspector.panel
    line = panel.fields.controls["extra_projection"].line
    before = win.doc.undo_stack.count()
    p0 = cam.projection_matrix(1.0)
    # bad input: one line, nothing changed
    reported = []
    panel.fields.report = reported.append
    line.setFocus()
    qtbot.keyClicks(line, "glTranslatef(0.5, 0.5)")
    qtbot.keyClick(line, Qt.Key_Return)
    assert len(reported) == 1 and "\n" not in reported[0] and "takes 3 numbers" in reported[0]
    assert cam.extra_projection == "" and win.doc.undo_stack.count() == before
    # good input: Example 1d's projection P = Ortho T, shown by the panel and by F1
    line.selectAll()
    qtbot.keyClicks(line, "glTranslatef(0.5f, 0.5f, 0.0f)")
    qtbot.keyClick(line, Qt.Key_Return)
    assert cam.extra_projection == "glTranslatef(0.5, 0.5, 0)"
    assert win.doc.undo_stack.count() == before + 1
    expect = fm.ortho(-1, 2, -1.5, 1.5, -1, 1) @ fm.translate(0.5, 0.5, 0)
    assert np.allclose(cam.projection_matrix(1.0), expect)
    assert "glOrtho(-1, 2, -1.5, 1.5, -1, 1);\nglTranslatef(0.5, 0.5, 0);" in panel.note.text()
    SHOTS.mkdir(parents=True, exist_ok=True)
    qtbot.wait(100)  # (the panel's layout follows the longer note)
    note = panel.note
    assert note.height() >= note.heightForWidth(note.width()) - 1  # the note is not cut off
    win.grab().save(str(SHOTS / "camera_panel.png"))
    sphere = _node(win, "Sphere")
    _select(qtbot, win, sphere)
    dlg = _f1(qtbot, win)
    qtbot.waitUntil(lambda: dlg.report is not None and dlg.report.node_name == sphere.name)
    assert np.allclose(dlg.report.projection, expect)
    assert dlg.report.projection_agreement < 1e-12
    text = dlg.view.toPlainText()
    assert "glTranslatef(0.5, 0.5, 0);" in text and "pre-multiplying the modelview" in text
    dlg.hide()
    win.doc.undo_stack.undo()
    assert cam.extra_projection == "" and np.allclose(cam.projection_matrix(1.0), p0)


def test_example_1d_translate_shows_ortho_times_translate_in_glgetfloatv_order(qtbot, win):
    _open(win, "1d-translate")
    cam = win.doc.scene.active_camera
    assert cam.extra_projection == "glTranslatef(0.5, 0.5, 0)"
    dlg = _f1(qtbot, win)
    qtbot.waitUntil(lambda: dlg.report is not None)
    p = fm.ortho(-1, 2, -1.5, 1.5, -1, 1) @ fm.translate(0.5, 0.5, 0)
    assert np.allclose(dlg.report.projection, p)
    assert glcalls.column_major(dlg.report.projection)[12:] == pytest.approx([0, 1 / 3, 0, 1])
    dlg.grab().save(str(SHOTS / "f1_1d.png"))
