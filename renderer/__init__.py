"""Frustum's engine: math, scene graph, geometry, spatial structures and the GL backend.

Nothing in this package imports Qt, ``widgets`` or ``app``; the viewport and the
offscreen tests both drive the same code.
"""

__version__ = "0.1.0"

import os as _os  # noqa: E402
import sys as _sys  # noqa: E402

if _sys.platform.startswith("linux"):
    # On Linux Frustum talks to OpenGL through EGL everywhere: the offscreen context, and Qt's
    # xcb platform with its EGL integration (app.main asks for it).  PyOpenGL fixes its
    # platform when OpenGL.GL is first imported, so say it before anything can import that.
    _os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import OpenGL as _OpenGL  # noqa: E402  (the package only; no GL library is loaded here)

# PyOpenGL checks glGetError after every call unless told not to; that doubles the cost of a
# frame.  The renderer checks once per frame instead (FrameStats.gl_errors).  This must be set
# before anything imports OpenGL.GL, so it lives in the package everything imports first.
_OpenGL.ERROR_CHECKING = False
