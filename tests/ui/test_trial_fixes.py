"""Defects a new-user trial found (real X input): each fails on the code before its fix."""

import os

import pytest

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


@pytest.mark.parametrize("arg, title", [("example:1j", "Example 1j"), ("1c", "Example 1c")])
def test_an_example_named_on_the_command_line_is_the_title(qtbot, arg, title, monkeypatch):
    from app import main

    monkeypatch.setattr(main, "offer_recovery", lambda win: None)
    win = main.open_window(arg)
    qtbot.addWidget(win)
    assert win.windowTitle().replace("[*]", "") == f"{title} \u2014 Frustum"
    win.doc.undo_stack.setClean()
    win.close()
