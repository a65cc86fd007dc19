"""The OpenGL 3.3 core backend.  (PyOpenGL's per-call error checking is turned off in
``renderer/__init__``; the renderer checks ``glGetError`` once per frame instead.)"""

from ..errors import ContextError  # noqa: E402
from .program import ShaderError  # noqa: E402
from .renderer import FrameStats, Renderer, check_context  # noqa: E402
from .renderlist import MAX_LIGHTS, DrawGroup, ProgramKey, RenderList, build_render_list  # noqa: E402

__all__ = ["ContextError", "ShaderError", "FrameStats", "Renderer", "check_context", "MAX_LIGHTS",
           "DrawGroup", "ProgramKey", "RenderList", "build_render_list"]
