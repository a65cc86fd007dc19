"""Help > Keyboard and mouse lists every shortcut of each action, each line shown whole."""

import os

import pytest
from PySide6.QtGui import QKeySequence

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _open_help(win, monkeypatch):
    from widgets.help_dialog import ShortcutsDialog

    monkeypatch.setattr(ShortcutsDialog, "exec", lambda self: self.show())
    win.actions["shortcuts"].trigger()
    return win.shortcuts_dialog


def _rows(table):
    out = {}
    for r in range(table.rowCount()):
        k, v = table.item(r, 0), table.item(r, 1)
        if k is not None and v is not None:
            out[v.text()] = k.text()
    return out


def test_every_shortcut_of_each_action_is_listed_and_shown_whole(qtbot, win, monkeypatch):
    win.resize(1280, 800)
    dlg = _open_help(win, monkeypatch)
    qtbot.waitExposed(dlg)
    rows = _rows(dlg.table)
    redo = win.actions["redo"]
    assert len(redo.shortcuts()) >= 2  # Ctrl+Shift+Z and Ctrl+Y
    from app.actions import pressable

    for key in redo.shortcuts():
        if pressable(key):  # not X11's dedicated Redo key (test_trial2_fixes)
            assert key.toString() in rows["Redo"]
    assert QKeySequence("Ctrl+Y").toString() in rows["Redo"]
    for name, act in win.actions.items():
        for key in act.shortcuts():
            text = act.text().replace("&", "")
            if text in rows and pressable(key):
                assert key.toString() in rows[text], name
    t = dlg.table
    fm = t.fontMetrics()
    for r in range(t.rowCount()):
        for c in range(2):
            item = t.item(r, c)
            if item is None or t.columnSpan(r, c) > 1:
                continue
            assert fm.horizontalAdvance(item.text()) + 8 <= t.columnWidth(c), item.text()
    assert t.horizontalScrollBar().maximum() == 0
    os.makedirs("/tmp/gui2", exist_ok=True)
    dlg.grab().save("/tmp/gui2/help.png")
    dlg.close()
