"""Issue 8 item 22: the Open example menu, the status bar and Help say where in the course
each example is."""

import os

import pytest

from renderer.examples import EXAMPLES

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def test_example_menu_tips_and_status_name_the_course_section(qtbot, win):
    acts = {a.text().split(":")[0]: a for a in win.example_menu.actions()}
    for key, ex in EXAMPLES.items():
        assert ex.section in acts[key].toolTip() and ex.figure in acts[key].toolTip()
        assert acts[key].statusTip() == acts[key].toolTip()
        assert "``" not in acts[key].toolTip(), key  # (docstring markup; found in the new-user trial)
    acts["3c"].trigger()
    assert EXAMPLES["3c"].section in win.statusBar().currentMessage()


def test_help_about_the_examples_lists_each_section_and_opens_one(qtbot, win):
    win.actions["about_examples"].trigger()
    dlg = win.examples_dialog
    qtbot.waitExposed(dlg)
    t = dlg.table
    rows = {t.item(r, 0).text(): t.item(r, 2).text() for r in range(t.rowCount())}
    assert rows == {k: ex.where for k, ex in EXAMPLES.items()}
    assert t.horizontalScrollBar().maximum() == 0
    dlg.grab().save("/tmp/gui2/examples.png")
    t.cellDoubleClicked.emit(list(EXAMPLES).index("1k"), 0)
    assert win.windowTitle().startswith("Example 1k")
