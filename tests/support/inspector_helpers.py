"""Helpers the inspector's pytest-qt tests share: find a node, show its panel, reach its rows."""


def node_named(win, prefix):
    """The first node of the window's scene whose name starts with ``prefix``."""
    return next(n for n in win.doc.scene.nodes if n.name.startswith(prefix))


def show(qtbot, win, node):
    """Show ``node`` in the inspector and return its panel."""
    win.inspector.show_node(node)
    qtbot.wait(20)
    return win.inspector.panel


def fields(panel):
    """The panel's FieldsPanel (the rows made from the node's fields)."""
    from widgets.inspector import FieldsPanel

    return next(p for p in panel.parts if isinstance(p, FieldsPanel))


def type_into(qtbot, spin, text):
    """Click into ``spin``, select all, type ``text``, press Enter; the text shown before Enter."""
    from PySide6.QtCore import Qt

    spin.window().activateWindow()
    spin.setFocus()
    qtbot.mouseClick(spin.lineEdit(), Qt.LeftButton)
    qtbot.keyClick(spin, Qt.Key_A, Qt.ControlModifier)
    qtbot.keyClicks(spin, text)
    shown = spin.lineEdit().text()
    qtbot.keyClick(spin, Qt.Key_Return)
    return shown


def wheel(widget, dy=120):
    """Send one wheel tick to the middle of ``widget``; returns the event (accepted or not)."""
    from PySide6.QtCore import QPoint, QPointF, Qt
    from PySide6.QtGui import QWheelEvent
    from PySide6.QtWidgets import QApplication

    pos = QPointF(widget.width() / 2, widget.height() / 2)
    ev = QWheelEvent(pos, widget.mapToGlobal(pos), QPoint(0, 0), QPoint(0, dy), Qt.NoButton,
                     Qt.NoModifier, Qt.NoScrollPhase, False)
    ev.setAccepted(True)
    QApplication.sendEvent(widget, ev)
    return ev


def row_pos(win, node):
    """The centre of ``node``'s first row in the scene tree (scrolled into view)."""
    tree = win.tree
    path = next(p for p in win.doc.scene.paths(node))
    idx = tree.index_of_path(tuple(n.id for n in path))
    tree.view.scrollTo(idx)
    return tree.view.visualRect(idx).center()
