"""Render targets: framebuffers with their attachments, made and released only through
``GpuCache.target`` (which re-makes one when the viewport's size changes).

``RenderTarget(width, height, color=..., depth=...)`` has zero or more colour textures (R8,
RGBA8, RGBA16F ...; one level, clamped, filtered as asked) and an optional depth attachment: a
depth24/stencil8 renderbuffer (``"depth_stencil"``, what a blit of another framebuffer's depth
and stencil needs), the same as a texture that can be sampled (``"depth_stencil_texture"``: the
depth-buffer view copies the frame's depth into one) or a depth texture (``"depth_texture"``,
what a shadow map samples).  The
outline's mask (``renderer.gl.outline``) is two of them; shadow maps, impostors and the
mip-level view of later passes are more.
"""

from __future__ import annotations

from OpenGL import GL
from OpenGL.raw.GL.VERSION.GL_1_0 import glTexImage2D as _raw_tex_image_2d

__all__ = ["RenderTarget", "FramebufferError"]

_COLOR = {  # name -> (internal format, format, type)
    "r8": (GL.GL_R8, GL.GL_RED, GL.GL_UNSIGNED_BYTE),
    "rgba8": (GL.GL_RGBA8, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE),
    "rgba16f": (GL.GL_RGBA16F, GL.GL_RGBA, GL.GL_FLOAT),
}


class FramebufferError(RuntimeError):
    pass


class RenderTarget:
    """A framebuffer of ``width`` x ``height`` with ``color`` textures and a ``depth``
    attachment (None, ``"depth_stencil"``, ``"depth_stencil_texture"`` or ``"depth_texture"``)."""

    def __init__(self, width: int, height: int, color=("rgba8",), depth: str | None = None,
                 filter=GL.GL_LINEAR, label: str = "render target"):
        self.width, self.height = int(width), int(height)
        self.colors: list[int] = []
        self.depth = 0  # renderbuffer or texture name
        self.depth_kind = depth
        self.fbo = 0
        try:
            self.fbo = int(GL.glGenFramebuffers(1))
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self.fbo)
            for i, fmt in enumerate(color):
                tex = _texture(self.width, self.height, *_COLOR[fmt], filter)
                self.colors.append(tex)
                GL.glFramebufferTexture2D(GL.GL_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0 + i,
                                          GL.GL_TEXTURE_2D, tex, 0)
            if depth == "depth_stencil":
                self.depth = int(GL.glGenRenderbuffers(1))
                GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self.depth)
                GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, GL.GL_DEPTH24_STENCIL8, self.width, self.height)
                GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, 0)
                GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, GL.GL_DEPTH_STENCIL_ATTACHMENT,
                                             GL.GL_RENDERBUFFER, self.depth)
            elif depth == "depth_stencil_texture":  # a blit target whose depth can be sampled
                self.depth = _texture(self.width, self.height, GL.GL_DEPTH24_STENCIL8,
                                      GL.GL_DEPTH_STENCIL, GL.GL_UNSIGNED_INT_24_8, GL.GL_NEAREST)
                GL.glFramebufferTexture2D(GL.GL_FRAMEBUFFER, GL.GL_DEPTH_STENCIL_ATTACHMENT,
                                          GL.GL_TEXTURE_2D, self.depth, 0)
            elif depth == "depth_texture":
                self.depth = _texture(self.width, self.height, GL.GL_DEPTH_COMPONENT24,
                                      GL.GL_DEPTH_COMPONENT, GL.GL_UNSIGNED_INT, GL.GL_NEAREST)
                GL.glFramebufferTexture2D(GL.GL_FRAMEBUFFER, GL.GL_DEPTH_ATTACHMENT,
                                          GL.GL_TEXTURE_2D, self.depth, 0)
            elif depth is not None:
                raise ValueError(f"{label}: unknown depth attachment {depth!r}")
            if not color:
                GL.glDrawBuffer(GL.GL_NONE)
                GL.glReadBuffer(GL.GL_NONE)
            status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
            if status != GL.GL_FRAMEBUFFER_COMPLETE:
                raise FramebufferError(f"{label} framebuffer incomplete (status 0x{int(status):x})")
            if color:
                GL.glClearColor(0.0, 0.0, 0.0, 0.0)
                GL.glClear(GL.GL_COLOR_BUFFER_BIT)
        except Exception:
            self.release()
            raise

    @property
    def texture(self) -> int:
        """The first colour texture."""
        return self.colors[0] if self.colors else 0

    def bind(self) -> None:
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self.fbo)
        GL.glViewport(0, 0, self.width, self.height)

    def release(self) -> None:
        if self.fbo:
            GL.glDeleteFramebuffers(1, [self.fbo])
        if self.depth:
            if self.depth_kind == "depth_stencil":
                GL.glDeleteRenderbuffers(1, [self.depth])
            else:
                GL.glDeleteTextures([self.depth])
        if self.colors:
            GL.glDeleteTextures(self.colors)
        self.fbo, self.depth, self.colors = 0, 0, []


def _texture(width, height, internal, fmt, kind, filter) -> int:
    tex = int(GL.glGenTextures(1))
    GL.glBindTexture(GL.GL_TEXTURE_2D, tex)
    # the raw entry point: PyOpenGL's wrapper has no array type for GL_UNSIGNED_INT_24_8, and
    # no pixels are passed anyway
    _raw_tex_image_2d(GL.GL_TEXTURE_2D, 0, internal, width, height, 0, fmt, kind, None)
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAX_LEVEL, 0)
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, filter)
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAG_FILTER, filter)
    for p in (GL.GL_TEXTURE_WRAP_S, GL.GL_TEXTURE_WRAP_T):
        GL.glTexParameteri(GL.GL_TEXTURE_2D, p, GL.GL_CLAMP_TO_EDGE)
    GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
    return tex
