"""Shapes in the app: Add > Shape, the Shape panel's draw mode and polygon modes, the vertex table
(type in a cell, add, remove, move rows; every edit one undo step; a bad cell refused in one
line), the panel fitting the dock, and the shapes tutor example."""

from __future__ import annotations

import os

import pytest
from clicks import double_click
from PySide6.QtCore import Qt

from renderer.scene import Shape

SHOTS = os.environ.get("FRUSTUM_PANEL_SHOTS")


def _menu_action(menu, text):
    for a in menu.actions():
        if a.text().replace("&", "") == text:
            return a
    raise AssertionError(f"no {text!r} in {[a.text() for a in menu.actions()]}")


def _add_quads(win):
    _menu_action(win.shape_menu, "GL_QUADS").trigger()
    node = win.selection.current_node(win.doc.scene)
    assert isinstance(node, Shape) and node.draw_mode == "quads"
    assert type(win.inspector.panel).__name__ == "ShapePanel"
    return node, win.inspector.panel


def _type_into(qtbot, table, row, col, text):
    from PySide6.QtWidgets import QLineEdit, QScrollArea
    from shiboken6 import isValid

    area = table.parent()
    while area is not None and not isinstance(area, QScrollArea):
        area = area.parent()
    if area is not None:
        area.ensureWidgetVisible(table)
    idx = table.model().index(row, col)
    table.scrollTo(idx)
    table.setCurrentCell(row, col)
    rect = table.visualRect(idx)
    double_click(qtbot, table.viewport(), rect.center())

    def editor():
        eds = [w for w in table.viewport().findChildren(QLineEdit) if w.isVisible()]
        return eds[0] if eds else None

    qtbot.waitUntil(lambda: editor() is not None, timeout=2000)
    editor = editor()
    editor.selectAll()
    qtbot.keyClicks(editor, text)
    qtbot.keyClick(editor, Qt.Key_Return)
    qtbot.waitUntil(lambda: not isValid(editor) or not editor.isVisible(), timeout=2000)
    qtbot.wait(20)


def test_vertex_table_edits_are_undo_steps(qtbot, win):
    node, panel = _add_quads(win)
    stack = win.doc.undo_stack
    vt = panel.table
    before = node.vertices
    n = len(before)
    assert vt.table.rowCount() == n and vt.table.columnCount() == 3  # x y z shown first
    # a cell typed in
    _type_into(qtbot, vt.table, 1, 2, "0.75")
    assert node.vertices[1][2] == 0.75 and node.vertices[0] == before[0]
    assert "vertex 1 z" in stack.undoText()
    stack.undo()
    assert node.vertices == before
    stack.redo()
    assert node.vertices[1][2] == 0.75
    # the colour columns
    vt.group.setCurrentText("colour")
    assert [vt.table.horizontalHeaderItem(c).text() for c in range(4)] == ["r", "g", "b", "a"]
    _type_into(qtbot, vt.table, 0, 3, "0.5")
    assert node.vertices[0][6] == 0.5
    # a bad cell: one line, nothing changed
    reports = []
    vt.report = reports.append
    count = stack.count()
    _type_into(qtbot, vt.table, 0, 0, "red")
    assert len(reports) == 1 and "not a number" in reports[0] and "\n" not in reports[0]
    assert stack.count() == count and vt.table.item(0, 0).text() == "1"
    # add (a copy after the current row), move up, remove
    vt.table.setCurrentCell(2, 0)
    qtbot.mouseClick(vt.add_button, Qt.LeftButton)
    assert len(node.vertices) == n + 1 and node.vertices[3] == node.vertices[2]
    assert vt.table.currentRow() == 3
    second = node.vertices[1]
    vt.table.setCurrentCell(1, 0)
    qtbot.mouseClick(vt.up_button, Qt.LeftButton)
    assert node.vertices[0] == second and vt.table.currentRow() == 0
    assert not vt.up_button.isEnabled()
    qtbot.mouseClick(vt.down_button, Qt.LeftButton)
    assert node.vertices[1] == second
    qtbot.mouseClick(vt.remove_button, Qt.LeftButton)
    assert len(node.vertices) == n and second not in node.vertices[:2]
    for _ in range(4):  # remove, down, up, add: one step each
        stack.undo()
    assert len(node.vertices) == n and node.vertices[1] == second


def test_draw_mode_and_polygon_modes_from_the_panel(qtbot, win, grab):
    node, panel = _add_quads(win)
    assert "4 quads" not in panel.mode_note.text() and "GL_QUADS" in panel.mode_note.text()
    combo = panel.fields.controls["draw_mode"].combo
    combo.setCurrentIndex(combo.findText("polygon"))
    assert node.draw_mode == "polygon"
    assert "GL_POLYGON" in panel.mode_note.text() and "vertex 0" in panel.mode_note.text()
    assert "draw mode" in win.doc.undo_stack.undoText()
    back = panel.fields.controls["polygon_back"]
    back.combo.setCurrentIndex(back.combo.findText("line"))
    assert node.polygon_back == "line"
    # the point size: set here (one step), then inherited again
    over, ctl = panel.sizes["point_size"]
    assert not ctl.isEnabled()
    qtbot.mouseClick(over.check, Qt.LeftButton)
    assert node.point_size == 1.0 and ctl.isEnabled()
    ctl.set_value(5.0)
    ctl.edited.emit(5.0, None)
    assert node.point_size == 5.0
    win.doc.undo_stack.undo()
    win.doc.undo_stack.undo()
    assert node.point_size is None and not panel.sizes["point_size"][1].isEnabled()
    win.viewport.update()
    qtbot.wait(50)
    grab(win)  # draws without GL errors
    assert win.viewport.last_stats is not None
    win.doc.undo_stack.undo()
    win.doc.undo_stack.undo()
    assert node.draw_mode == "quads" and node.polygon_back is None


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700)])
def test_shape_panel_fits_the_dock(qtbot, win, size):
    win.resize(*size)
    win.reset_layout()
    win.resize(*size)
    qtbot.wait(50)
    node, panel = _add_quads(win)
    insp = win.inspector
    qtbot.wait(50)
    if SHOTS:
        os.makedirs(SHOTS, exist_ok=True)
        insp.widget().grab().save(os.path.join(SHOTS, f"{size[0]}-shape.png"))
        win.grab().save(os.path.join(SHOTS, f"{size[0]}-window-shape.png"))
    assert insp.horizontalScrollBar().maximum() == 0
    vt = panel.table.table
    assert vt.horizontalScrollBar().maximum() == 0
    vw = insp.viewport().width()
    for w in (panel.table.add_button, panel.table.down_button, panel.table.group, vt):
        right = w.mapTo(insp.viewport(), w.rect().topRight()).x()
        assert right < vw, f"{type(w).__name__} ends at {right} of {vw}"


def test_shapes_tutor_opens(qtbot, win):
    win.open_example("shapes")
    shapes = [n for n in win.doc.scene.nodes if isinstance(n, Shape)]
    assert len(shapes) == 16
    win.viewport.update()
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None and
                    win.viewport.last_stats.draw_calls >= 16, timeout=5000)
    win.inspector.show_node(shapes[0])
    assert type(win.inspector.panel).__name__ == "ShapePanel"


def test_the_viewport_draws_wide_lines(qtbot, win, grab):
    """The viewport's context is not forward-compatible (it asks for deprecated functions), so
    glLineWidth above 1 is drawn, as the fixed function draws it: a width-5 loop covers about
    five times the pixels of a width-1 one."""
    from renderer.examples_shapes import SHAPES

    assert win.viewport.renderer._state.max_line_width >= 5.0
    win.doc.scene.settings.lighting = False
    counts = []
    node = Shape("line_loop", SHAPES["GL_LINE_LOOP"][1], "loop", line_width=1.0)
    win.doc.add_node(win.doc.scene.root, node)
    for width in (1.0, 5.0):
        win.doc.set_fields(node, {"line_width": width})
        win.viewport.update()
        qtbot.wait(50)
        before = grab(win).astype(int)
        win.doc.set_fields(node, {"visible": False})
        qtbot.wait(50)
        without = grab(win).astype(int)
        win.doc.set_fields(node, {"visible": True})
        counts.append(int((abs(before - without).max(axis=2) > 0).sum()))
    assert counts[0] > 20 and counts[1] > 3.5 * counts[0]
