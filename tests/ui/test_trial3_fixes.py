"""Fixes from the texturing new-user trial: scientific notation in number fields, a geometry's
own texture starting from the one in scope, filtered thumbnails, readable texgen planes, the
read-only "makes" matrix, copy (never move) drops, the busy cursor, the File... dialog's
folder, wording, and the texture-debug legend."""

import math
import os

import pytest
from inspector_helpers import fields as _fields
from inspector_helpers import show as _show
from PySide6.QtCore import Qt

from renderer.scene import Material, Texture

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _type(qtbot, spin, text):
    """Click into ``spin``, select all, type ``text``, press Enter; the text shown before Enter."""
    spin.window().activateWindow()
    spin.setFocus()
    qtbot.mouseClick(spin.lineEdit(), Qt.LeftButton)
    qtbot.keyClick(spin, Qt.Key_A, Qt.ControlModifier)
    qtbot.keyClicks(spin, text)
    shown = spin.lineEdit().text()
    qtbot.keyClick(spin, Qt.Key_Return)
    return shown


def _raw_matrix(qtbot, win):
    tex = Texture("Tex", matrix_mode="matrix")
    win.doc.add_node(win.doc.scene.root, tex)
    return tex, _show(qtbot, win, tex)


# 1. scientific notation ----------------------------------------------------------------------
def test_scientific_notation_in_a_raw_matrix_cell(qtbot, win):
    tex, panel = _raw_matrix(qtbot, win)
    cell = panel.ctls["matrix"].cells[0][0]
    count = win.doc.undo_stack.count()
    assert _type(qtbot, cell, "2.5e-1") == "2.5e-1"  # the "e" is not eaten
    assert tex.matrix[0] == pytest.approx(0.25)
    assert cell.value() == pytest.approx(0.25)
    assert win.doc.undo_stack.count() == count + 1


def test_a_non_finite_number_is_refused_in_one_line_and_nothing_changes(qtbot, win):
    tex, panel = _raw_matrix(qtbot, win)
    cell = panel.ctls["matrix"].cells[0][0]
    before = tuple(tex.matrix)
    count = win.doc.undo_stack.count()
    assert _type(qtbot, cell, "1e400") == "1e400"
    assert tuple(tex.matrix) == before  # never 1400, never 0
    assert cell.value() == 1.0 and cell.lineEdit().text() == "1"
    assert win.doc.undo_stack.count() == count
    msg = win.statusBar().currentMessage()
    assert "1e400" in msg and "\n" not in msg


def test_scientific_notation_in_a_material_field_and_an_integer_field(qtbot, win):
    from widgets.inputs import IntSpin

    mat = Material("Mat")
    win.doc.add_node(win.doc.scene.root, mat)
    spin = _fields(_show(qtbot, win, mat)).controls["shininess"].spin
    _type(qtbot, spin, "1.5e1")
    assert mat.shininess == 15.0
    ispin = IntSpin(0, 5000)
    qtbot.addWidget(ispin)
    ispin.show()
    _type(qtbot, ispin, "1e3")
    assert ispin.value() == 1000
    assert not math.isnan(ispin.value())
