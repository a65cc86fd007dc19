"""Frustum's engine: math, scene graph, geometry, spatial structures and the GL backend.

Nothing in this package imports Qt, ``widgets`` or ``app``; the viewport and the
offscreen tests both drive the same code.
"""

__version__ = "0.1.0"
