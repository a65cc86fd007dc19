"""Defects of the second new-user trial: each test types or clicks as a person does, and each
fails on the code before its fix."""

import os

import pytest
from inspector_helpers import fields as _fields
from inspector_helpers import show as _show
from inspector_helpers import type_into as _type
from PySide6.QtCore import Qt

from renderer.scene import Light, Material

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")




def _spot(qtbot, win):
    light = Light("Spot", position=(0, 3, 3, 1), spot_cutoff=30, spot_exponent=8)
    win.doc.add_node(win.doc.scene.root, light)
    return light, _fields(_show(qtbot, win, light)).controls


def test_typing_180_in_spot_cutoff_gives_180(qtbot, win):
    light, ctl = _spot(qtbot, win)
    spin = ctl["spot_cutoff"].spin
    count = win.doc.undo_stack.count()
    assert _type(qtbot, spin, "180") == "180"  # the last digit is not eaten
    assert light.spot_cutoff == 180.0
    assert spin.value() == 180.0
    assert win.doc.undo_stack.count() == count + 1


def test_a_cutoff_the_engine_refuses_keeps_the_old_value_and_says_why(qtbot, win):
    light, ctl = _spot(qtbot, win)
    spin = ctl["spot_cutoff"].spin
    count = win.doc.undo_stack.count()
    assert _type(qtbot, spin, "120") == "120"
    assert light.spot_cutoff == 30.0
    assert spin.value() == 30.0 and spin.lineEdit().text() == "30"
    assert win.doc.undo_stack.count() == count
    msg = win.statusBar().currentMessage()
    assert "spot cutoff" in msg and "120" in msg and "180" in msg


def test_typing_past_the_maximum_clamps_to_it(qtbot, win):
    mat = Material("Mat")
    win.doc.add_node(win.doc.scene.root, mat)
    spin = _fields(_show(qtbot, win, mat)).controls["shininess"].spin
    count = win.doc.undo_stack.count()
    assert _type(qtbot, spin, "200") == "200"
    assert mat.shininess == 128.0  # clamped to the range, as in Blender; never 20
    assert spin.value() == 128.0 and spin.lineEdit().text() == "128"
    assert win.doc.undo_stack.count() == count + 1


def test_typing_past_an_integer_maximum_clamps_to_it(qtbot):
    from widgets.inputs import IntSpin

    spin = IntSpin(0, 90)
    qtbot.addWidget(spin)
    spin.show()
    assert _type(qtbot, spin, "120") == "120"
    assert spin.value() == 90


def _help_rows(win, monkeypatch):
    from widgets.help_dialog import ShortcutsDialog

    monkeypatch.setattr(ShortcutsDialog, "exec", lambda self: self.show())
    win.actions["shortcuts"].trigger()
    dlg = win.shortcuts_dialog
    t = dlg.table
    rows = {}
    for r in range(t.rowCount()):
        k, v = t.item(r, 0), t.item(r, 1)
        if k is not None and v is not None:
            rows[v.text()] = k.text()
    return dlg, rows


def test_help_lists_only_keys_a_user_can_press(qtbot, win, monkeypatch):
    dlg, rows = _help_rows(win, monkeypatch)
    redo = [k.strip() for k in rows["Redo"].split(",")]
    undo = [k.strip() for k in rows["Undo"].split(",")]
    assert "Redo" not in redo and "Undo" not in undo
    assert "Ctrl+Shift+Z" in redo and "Ctrl+Y" in redo and "Ctrl+Z" in undo
    bare_words = {"Redo", "Undo", "Copy", "Cut", "Paste", "Find", "Open", "Save", "Close", "Help",
                  "Back", "Forward", "Refresh", "Zoom In", "Zoom Out"}
    for does, keys in rows.items():
        for key in (k.strip() for k in keys.split(",")):
            assert key not in bare_words, (does, keys)
    # single keys stay
    listed = {k.strip() for keys in rows.values() for k in keys.split(",")}
    assert {"F", "Home", "Ctrl+F1"} <= listed, sorted(listed)
    dlg.close()


def _context_menu(qtbot, win, monkeypatch, index):
    """Right-click the row of ``index`` in the scene tree; the menu's actions as
    ``{text: (enabled, tooltip)}``."""
    from PySide6.QtGui import QContextMenuEvent
    from PySide6.QtWidgets import QApplication

    from widgets.scene_tree import SceneTree

    seen = {}

    def exec_(tree, menu, *a):
        for act in menu.actions():
            if act.text():
                seen[act.text().replace("&", "")] = (act.isEnabled(), act.toolTip())

    monkeypatch.setattr(SceneTree, "_exec_menu", exec_)
    view = win.tree.view
    vp = view.viewport()
    pos = view.visualRect(index).center()
    qtbot.mouseClick(vp, Qt.RightButton, pos=pos)  # selects the row, as a right press does
    ev = QContextMenuEvent(QContextMenuEvent.Mouse, pos, vp.mapToGlobal(pos))
    QApplication.sendEvent(vp, ev)  # what the window system sends with the right press
    return seen


def _action(seen, prefix):
    return next(v for k, v in seen.items() if k.startswith(prefix))


def test_the_roots_context_menu_disables_what_the_root_cannot_do(qtbot, win, monkeypatch):
    tree = win.tree
    root = tree.proxy.index(0, 0)
    seen = _context_menu(qtbot, win, monkeypatch, root)
    assert win.tree.selection.paths == [(win.doc.scene.root.id,)]
    for prefix, why in (("Delete", "the root cannot be deleted"), ("Duplicate", "root"),
                        ("Make unique", "root"), ("Instance", "root")):
        enabled, tip = _action(seen, prefix)
        assert not enabled, prefix
        assert why in tip, (prefix, tip)
    assert _action(seen, "Rename")[0]  # the root can be renamed
    # the window's own actions are untouched, and a child's menu offers them
    assert win.actions["delete"].isEnabled()
    child = tree.proxy.index(0, 0, root)
    seen = _context_menu(qtbot, win, monkeypatch, child)
    assert len(win.tree.selection.paths[0]) == 2
    assert all(_action(seen, p)[0] for p in ("Delete", "Duplicate", "Make unique"))


def test_the_material_preset_combo_shows_the_materials_preset(qtbot, win):
    mat = Material("Mat")
    win.doc.add_node(win.doc.scene.root, mat)
    panel = _show(qtbot, win, mat)
    combo = panel.presets
    assert combo.currentText() == "(custom)"
    combo.setFocus()
    qtbot.mouseClick(combo, Qt.LeftButton)  # opens the list
    view = combo.view()
    qtbot.waitUntil(view.isVisible)
    row = combo.findText("brass")
    view.setCurrentIndex(view.model().index(row, 0))  # the arrow keys to "brass"
    qtbot.keyClick(view, Qt.Key_Return)
    qtbot.waitUntil(lambda: not view.isVisible())
    assert mat.diffuse[0] == pytest.approx(0.780392)
    panel = win.inspector.panel
    assert panel.presets.currentText() == "brass"
    win.doc.undo_stack.undo()
    qtbot.wait(20)
    assert win.inspector.panel.presets.currentText() == "(custom)"
    win.doc.undo_stack.redo()
    qtbot.wait(20)
    assert win.inspector.panel.presets.currentText() == "brass"
