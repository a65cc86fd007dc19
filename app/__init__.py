"""The Frustum application: main window, document, undo, files and the command line."""

from renderer import __version__

__all__ = ["__version__"]
