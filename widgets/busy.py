"""The wait cursor while the GUI thread does something slow (reading and decoding a large
image, making its mipmap levels): ``with busy(): ...`` sets the application's override cursor
and restores it however the block ends (a refused image raises), nested blocks included."""

from __future__ import annotations

from contextlib import contextmanager

from PySide6.QtCore import Qt
from PySide6.QtGui import QCursor
from PySide6.QtWidgets import QApplication

__all__ = ["busy"]


@contextmanager
def busy():
    """Show the wait cursor for the duration of the block (restored even on error)."""
    QApplication.setOverrideCursor(QCursor(Qt.WaitCursor))
    try:
        yield
    finally:
        QApplication.restoreOverrideCursor()
