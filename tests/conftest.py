"""Shared fixtures.  GL tests get a headless EGL context; renderer.offscreen must be imported
before anything imports PyOpenGL, so it is imported here first."""

import os
import sys
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import renderer.offscreen  # noqa: E402,F401  (sets PyOpenGL's platform before OpenGL loads)

sys.path.insert(0, str(Path(__file__).resolve().parent / "gl"))  # the fixed-function reference
