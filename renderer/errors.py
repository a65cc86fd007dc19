"""Error types shared across the engine (kept free of GL and Qt imports)."""

__all__ = ["ContextError"]


class ContextError(RuntimeError):
    """No usable OpenGL context; the message says what was found and what to do."""


CONTEXT_HELP = (
    "Frustum needs OpenGL 3.3 or newer. On a machine without a GPU use Mesa's software "
    "renderer: install libegl-mesa0 and libgl1-mesa-dri (Debian/Ubuntu), and if a driver that "
    "cannot do 3.3 is picked, set LIBGL_ALWAYS_SOFTWARE=1 (and MESA_GL_VERSION_OVERRIDE=3.3 "
    "for an old Mesa)."
)
