"""Shared set-up: the project on sys.path and PyOpenGL on its EGL platform (renderer selects it
on Linux; importing it here, first, makes that hold for every test module)."""

import os
import sys
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import renderer.offscreen  # noqa: E402,F401  (sets PyOpenGL's platform before OpenGL loads)

sys.path.insert(0, str(Path(__file__).resolve().parent / "gl"))  # the fixed-function reference
sys.path.insert(0, str(Path(__file__).resolve().parent / "support"))  # fuzz inputs (scene_mutations)
