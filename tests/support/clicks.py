"""Mouse input as a person gives it, for the pytest-qt tests."""

from PySide6.QtCore import Qt


def double_click(qtbot, widget, pos, button=Qt.LeftButton) -> None:
    """Press, release, press, release at ``pos`` of ``widget``: a user's double click.

    QTest's ``mouseDClick`` ends with the button still down in Qt's state, so without the
    last release Qt treats every later pointer move of the session as a drag held by
    ``widget`` (other widgets get no enter or leave events: later tests fail)."""
    qtbot.mouseClick(widget, button, pos=pos)
    qtbot.mouseDClick(widget, button, pos=pos)
    qtbot.mouseRelease(widget, button, pos=pos)


def drag(qtbot, widget, start, end, steps=6, button=Qt.LeftButton) -> None:
    """Press at ``start``, move to ``end`` in ``steps`` moves, release there (QPoints)."""
    qtbot.mousePress(widget, button, Qt.NoModifier, start)
    for i in range(1, steps + 1):
        qtbot.mouseMove(widget, start + (end - start) * (i / steps))
    qtbot.mouseRelease(widget, button, Qt.NoModifier, end)


def select_in_tree(qtbot, win, node) -> None:
    """Click ``node``'s first path in the main window's scene tree, as a user selects it (and
    check it is then the selection)."""
    idx = win.tree.index_of_path(tuple(n.id for n in win.doc.scene.paths(node)[0]))
    view = win.tree.view
    view.scrollTo(idx)
    qtbot.mouseClick(view.viewport(), Qt.LeftButton, pos=view.visualRect(idx).center())
    assert win.selection.current_node(win.doc.scene) is node
