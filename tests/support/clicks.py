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
