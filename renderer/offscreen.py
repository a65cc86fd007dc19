"""A headless OpenGL context (EGL on Mesa's surfaceless platform) and an offscreen framebuffer.

No X server or window is needed: ``OffscreenContext`` asks EGL for the ``surfaceless`` platform
display, creates a context without any surface, and renders into a framebuffer object of its
own.  The renderer draws into whatever framebuffer is bound, so the same code serves the app's
viewport (Qt binds its FBO) and the tests/CLI (this module binds its FBO).

``profile="core"`` gives an OpenGL 3.3+ core context (what Frustum's renderer needs);
``profile="compat"`` gives Mesa's compatibility profile with the fixed-function pipeline, which
the tests use as the reference the course's programs ran on.

PyOpenGL picks its platform when ``OpenGL.GL`` is first imported; ``renderer`` asks for EGL on
Linux before that can happen, and a context refuses to start (with a ContextError saying so)
if PyOpenGL was loaded for a platform without EGL (PyOpenGL 3's GLX platform; PyOpenGL 4's
Linux platform serves GLX and EGL both, choosing by the current context).
"""

from __future__ import annotations

import ctypes
import os
import sys

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import numpy as np  # noqa: E402

from .errors import CONTEXT_HELP, ContextError  # noqa: E402


def _load_egl():
    """Import PyOpenGL's EGL bindings now, before anything imports OpenGL.GL: loaded later, the
    surfaceless display can come back null.  PyOpenGL's EGL wrappers also expect an error
    checker that exists only when ERROR_CHECKING was on at import (renderer turns it off)."""
    try:
        from OpenGL.raw.EGL import _errors

        if not hasattr(_errors, "_error_checker"):
            _errors._error_checker = None
        from OpenGL import EGL
        from OpenGL.EGL.EXT import platform_base

        return EGL, platform_base, None
    except Exception as exc:  # pragma: no cover - depends on the machine
        return None, None, exc


_EGL, _PLATFORM_BASE, _EGL_ERROR = _load_egl()

__all__ = ["OffscreenContext", "ContextError", "save_png"]

_EGL_PLATFORM_SURFACELESS_MESA = 0x31DD


_HELP = CONTEXT_HELP


class OffscreenContext:
    """An EGL surfaceless OpenGL context with an RGBA8 + depth24/stencil8 framebuffer.

    Parameters
    ----------
    width, height : int
        Size of the framebuffer (``resize`` changes it).
    profile : {"core", "compat"}
        ``core`` asks for OpenGL 3.3 core; ``compat`` for the legacy fixed-function profile.
    samples : int
        Multisampling of the framebuffer (0 = none); ``read`` resolves it.
    """

    def __init__(self, width: int = 640, height: int = 480, profile: str = "core", samples: int = 0):
        plat = getattr(sys.modules.get("OpenGL.platform"), "PLATFORM", None)
        if plat is not None and getattr(type(plat), "EGL", None) is None:
            raise ContextError(
                f"PyOpenGL was loaded for {type(plat).__name__} before the offscreen context was "
                "asked for; set PYOPENGL_PLATFORM=egl (or import renderer before OpenGL.GL)"
            )
        if profile not in ("core", "compat"):
            raise ValueError(f"OffscreenContext: profile must be 'core' or 'compat', not {profile!r}")
        self.profile = profile
        self.samples = int(samples)
        self._fbo = self._color = self._depth = 0
        self._rfbo = self._rcolor = 0
        self.width = self.height = 0
        self._make_context()
        self.resize(width, height)

    # context --------------------------------------------------------------------------------
    def _make_context(self) -> None:
        if _EGL is None:
            raise ContextError(f"cannot load EGL through PyOpenGL ({_EGL_ERROR}). {_HELP}")
        EGL = _EGL
        self._egl = EGL
        get_display = EGL.eglGetDisplay
        why = "it returned no display"
        try:
            dpy = _PLATFORM_BASE.eglGetPlatformDisplayEXT(_EGL_PLATFORM_SURFACELESS_MESA,
                                                          EGL.EGL_DEFAULT_DISPLAY, None)
        except Exception as exc:
            why = f"{type(exc).__name__}: {exc}"
            dpy = get_display(EGL.EGL_DEFAULT_DISPLAY)
        if not dpy:
            raise ContextError(f"EGL found no surfaceless display ({why}). {_HELP}")
        major, minor = EGL.EGLint(), EGL.EGLint()
        try:
            ok = EGL.eglInitialize(dpy, ctypes.pointer(major), ctypes.pointer(minor))
        except Exception as exc:
            raise ContextError(f"eglInitialize failed ({exc}). {_HELP}") from exc
        if not ok:
            raise ContextError(f"eglInitialize failed. {_HELP}")
        self._dpy = dpy
        attrs = (EGL.EGLint * 7)(
            EGL.EGL_RENDERABLE_TYPE, EGL.EGL_OPENGL_BIT, EGL.EGL_SURFACE_TYPE, EGL.EGL_PBUFFER_BIT,
            EGL.EGL_NONE, 0, 0,
        )
        config = EGL.EGLConfig()
        n = EGL.EGLint()
        if not EGL.eglChooseConfig(dpy, attrs, ctypes.pointer(config), 1, ctypes.pointer(n)) or n.value < 1:
            raise ContextError(f"EGL has no config that renders desktop OpenGL. {_HELP}")
        if not EGL.eglBindAPI(EGL.EGL_OPENGL_API):
            raise ContextError(f"EGL cannot bind the desktop OpenGL API. {_HELP}")
        if self.profile == "core":
            ctx_attrs = (EGL.EGLint * 7)(
                EGL.EGL_CONTEXT_MAJOR_VERSION, 3, EGL.EGL_CONTEXT_MINOR_VERSION, 3,
                EGL.EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL.EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                EGL.EGL_NONE,
            )
        else:
            ctx_attrs = (EGL.EGLint * 3)(
                EGL.EGL_CONTEXT_OPENGL_PROFILE_MASK,
                EGL.EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                EGL.EGL_NONE,
            )
        ctx = EGL.eglCreateContext(dpy, config, EGL.EGL_NO_CONTEXT, ctx_attrs)
        if not ctx:
            raise ContextError(
                f"EGL could not create an OpenGL {'3.3 core' if self.profile == 'core' else 'compatibility'}"
                f" context (error 0x{EGL.eglGetError():x}). {_HELP}"
            )
        self._ctx = ctx
        self.make_current()
        from OpenGL import GL

        self.version = GL.glGetString(GL.GL_VERSION).decode()
        self.renderer = GL.glGetString(GL.GL_RENDERER).decode()
        if self.profile == "core":
            v = GL.glGetIntegerv(GL.GL_MAJOR_VERSION), GL.glGetIntegerv(GL.GL_MINOR_VERSION)
            if tuple(int(x) for x in v) < (3, 3):
                raise ContextError(f"found OpenGL {self.version} ({self.renderer}). {_HELP}")

    def make_current(self) -> None:
        EGL = self._egl
        if not EGL.eglMakeCurrent(self._dpy, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, self._ctx):
            raise ContextError(f"eglMakeCurrent failed (surfaceless contexts unsupported?). {_HELP}")

    # framebuffer ----------------------------------------------------------------------------
    def resize(self, width: int, height: int) -> None:
        """(Re)create the framebuffer at ``width`` x ``height`` and bind it."""
        from OpenGL import GL

        width, height = int(width), int(height)
        if width < 1 or height < 1:
            raise ValueError(f"offscreen size must be at least 1x1, got {width}x{height}")
        mx = int(GL.glGetIntegerv(GL.GL_MAX_RENDERBUFFER_SIZE))
        if width > mx or height > mx:
            raise ValueError(f"offscreen size {width}x{height} exceeds the maximum {mx}x{mx}")
        self.make_current()
        self._free_fbo()
        self.width, self.height = width, height
        self._fbo, self._color, self._depth = self._make_fbo(self.samples)
        if self.samples:
            self._rfbo, self._rcolor, _ = self._make_fbo(0, depth=False)
        self.bind()

    def _make_fbo(self, samples: int, depth: bool = True):
        from OpenGL import GL

        fbo = GL.glGenFramebuffers(1)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
        color = GL.glGenRenderbuffers(1)
        GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, color)
        GL.glRenderbufferStorageMultisample(GL.GL_RENDERBUFFER, samples, GL.GL_RGBA8, self.width, self.height)
        GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0, GL.GL_RENDERBUFFER, color)
        dep = 0
        if depth:
            dep = GL.glGenRenderbuffers(1)
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, dep)
            GL.glRenderbufferStorageMultisample(
                GL.GL_RENDERBUFFER, samples, GL.GL_DEPTH24_STENCIL8, self.width, self.height
            )
            GL.glFramebufferRenderbuffer(
                GL.GL_FRAMEBUFFER, GL.GL_DEPTH_STENCIL_ATTACHMENT, GL.GL_RENDERBUFFER, dep
            )
        status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
        if status != GL.GL_FRAMEBUFFER_COMPLETE:
            raise ContextError(f"offscreen framebuffer incomplete (status 0x{int(status):x})")
        return fbo, color, dep

    @property
    def fbo(self) -> int:
        return int(self._fbo)

    def bind(self) -> None:
        from OpenGL import GL

        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._fbo)
        GL.glViewport(0, 0, self.width, self.height)

    def read(self) -> np.ndarray:
        """The framebuffer as an ``(height, width, 4)`` uint8 RGBA array, top row first."""
        from OpenGL import GL

        self.make_current()
        GL.glFinish()
        src = self._fbo
        if self.samples:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._fbo)
            GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._rfbo)
            GL.glBlitFramebuffer(
                0, 0, self.width, self.height, 0, 0, self.width, self.height,
                GL.GL_COLOR_BUFFER_BIT, GL.GL_NEAREST,
            )
            src = self._rfbo
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, src)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        data = GL.glReadPixels(0, 0, self.width, self.height, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE)
        img = np.frombuffer(data, dtype=np.uint8).reshape(self.height, self.width, 4)
        self.bind()
        return np.ascontiguousarray(img[::-1])

    def _free_fbo(self) -> None:
        from OpenGL import GL

        for fbo in (self._fbo, self._rfbo):
            if fbo:
                GL.glDeleteFramebuffers(1, [fbo])
        rbs = [r for r in (self._color, self._depth, self._rcolor) if r]
        if rbs:
            GL.glDeleteRenderbuffers(len(rbs), rbs)
        self._fbo = self._color = self._depth = self._rfbo = self._rcolor = 0

    def release(self) -> None:
        """Free the framebuffer and destroy the context."""
        if getattr(self, "_ctx", None):
            self.make_current()
            self._free_fbo()
            EGL = self._egl
            EGL.eglMakeCurrent(self._dpy, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)
            EGL.eglDestroyContext(self._dpy, self._ctx)
            self._ctx = None

    def __enter__(self) -> OffscreenContext:
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def save_png(image: np.ndarray, path, alpha: bool = False) -> None:
    """Write an ``(h, w, 3|4)`` uint8 array to ``path`` as PNG (Pillow).

    By default the alpha channel is dropped: a window shows the colour buffer opaque whatever
    its alpha (the course clears with alpha 0.5), and the PNG should look the same."""
    from PIL import Image

    a = np.asarray(image, dtype=np.uint8)
    if a.ndim == 3 and a.shape[2] == 4 and not alpha:
        a = a[:, :, :3]
    Image.fromarray(np.ascontiguousarray(a)).save(str(path), format="PNG")
