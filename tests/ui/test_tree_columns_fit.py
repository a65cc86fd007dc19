"""The Scene dock's columns fit its default width: Name takes what Kind leaves, Kind is sized to
its longest label, and nothing needs a horizontal scroll bar (Example 6, both window sizes)."""

import os

import pytest

from renderer.scene import RenderState

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _settle(qtbot, win, size):
    win.resize(*size)
    win.reset_layout()
    win.resize(*size)
    qtbot.wait(60)


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700)])
def test_scene_tree_needs_no_horizontal_scrolling(qtbot, win, size):
    _settle(qtbot, win, size)
    view = win.tree.view
    assert 300 <= win.docks[0].width() <= 360  # the default dock width
    qtbot.waitUntil(lambda: view.horizontalScrollBar().maximum() == 0, timeout=2000)
    win.add_node(RenderState("Render state"))  # the longest kind label
    qtbot.waitUntil(lambda: view.horizontalScrollBar().maximum() == 0, timeout=2000)
    fm = view.fontMetrics()
    header = view.header()
    assert header.sectionSize(1) >= fm.horizontalAdvance("Render state")  # Kind shows whole
    assert header.sectionSize(0) + header.sectionSize(1) <= view.viewport().width()
    for node in win.doc.scene.nodes:  # every name shows whole in the Name column
        idx = win.tree.index_of_path(tuple(n.id for n in win.doc.scene.paths(node)[0]))
        view.scrollTo(idx)
        rect = view.visualRect(idx)
        assert rect.left() + fm.horizontalAdvance(idx.data()) <= header.sectionSize(0), idx.data()
    qtbot.wait(100)
    assert not view.horizontalScrollBar().isVisible()
    os.makedirs("/tmp/gui2", exist_ok=True)
    win.grab().save(f"/tmp/gui2/tree-{size[0]}.png")


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700)])
def test_first_run_hint_fits_inside_the_viewport(qtbot, win, size):
    _settle(qtbot, win, size)
    vp = win.viewport
    hint = vp.hint
    assert hint is not None and hint.isVisible()
    qtbot.waitUntil(lambda: hint.geometry().right() < vp.width(), timeout=2000)
    assert hint.geometry().bottom() < vp.height()
    assert hint.sizeHint().height() <= hint.height()  # wrapped, every line shown


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700)])
def test_long_names_are_elided_not_scrolled(qtbot, win, size):
    from PySide6.QtCore import Qt

    win.open_example("1j")  # nested glTranslatef(-1, 0, 0) rows, wider than a narrowed dock
    _settle(qtbot, win, size)
    win.resizeDocks([win.docks[0]], [280], Qt.Horizontal)  # as a user may drag it
    qtbot.wait(60)
    view = win.tree.view
    view.expandAll()
    qtbot.wait(60)
    qtbot.waitUntil(lambda: view.horizontalScrollBar().maximum() == 0, timeout=2000)
    long = next(n for n in win.doc.scene.nodes if n.name.startswith("glTranslatef(-1"))
    idx = win.tree.index_of_path(tuple(n.id for n in win.doc.scene.paths(long)[0]))
    assert long.name in idx.data(Qt.ToolTipRole)  # the whole name is one hover away
