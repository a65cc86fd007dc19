"""A matrix stack with OpenGL's verbs and matrix modes (``glMatrixMode``, ``glPushMatrix``, ...).

Each verb does what the fixed-function call does: it *post-multiplies* the top of the current
mode's stack (``C = C @ M``), so the last call made is the first transform applied to a
vertex, as the course explains for ``C = T^-1 R T``.  Where OpenGL would only set
``GL_STACK_OVERFLOW``/``GL_STACK_UNDERFLOW`` and ignore the call, this raises ``ValueError``.
Depths are Mesa's: 32 for both the modelview and projection stacks, 10 for texture.
"""

from __future__ import annotations

import numpy as np

from . import matrix as mx

__all__ = ["MatrixStack", "MODELVIEW", "PROJECTION", "TEXTURE"]

MODELVIEW = "modelview"
PROJECTION = "projection"
TEXTURE = "texture"
_DEPTHS = {MODELVIEW: 32, PROJECTION: 32, TEXTURE: 10}


class MatrixStack:
    """OpenGL's three matrix stacks; the verbs act on the one chosen by ``matrix_mode``."""

    def __init__(self, depths: dict[str, int] | None = None):
        self._depths = dict(_DEPTHS, **(depths or {}))
        self._stacks = {mode: [np.eye(4)] for mode in self._depths}
        self._mode = MODELVIEW
        self.log: list[str] = []  # the call sequence, as text (for the CTM inspector)

    # modes ----------------------------------------------------------------------------------
    @property
    def mode(self) -> str:
        return self._mode

    def matrix_mode(self, mode: str) -> None:
        if mode not in self._stacks:
            raise ValueError(f"matrix_mode: unknown mode {mode!r} (use {', '.join(self._stacks)})")
        self._mode = mode
        self.log.append(f"glMatrixMode(GL_{mode.upper()})")

    def depth(self, mode: str | None = None) -> int:
        return len(self._stacks[mode or self._mode])

    def top(self, mode: str | None = None) -> np.ndarray:
        """A read-only copy of the current matrix (``glGet(GL_MODELVIEW_MATRIX)``)."""
        m = self._stacks[mode or self._mode][-1].copy()
        m.flags.writeable = False
        return m

    # stack verbs ----------------------------------------------------------------------------
    def push(self) -> None:
        s = self._stacks[self._mode]
        if len(s) >= self._depths[self._mode]:
            raise ValueError(
                f"push: {self._mode} stack overflow (depth {self._depths[self._mode]} reached)"
            )
        s.append(s[-1].copy())
        self.log.append("glPushMatrix()")

    def pop(self) -> None:
        s = self._stacks[self._mode]
        if len(s) <= 1:
            raise ValueError(f"pop: {self._mode} stack underflow (nothing was pushed)")
        s.pop()
        self.log.append("glPopMatrix()")

    def load_identity(self) -> None:
        self._stacks[self._mode][-1] = np.eye(4)
        self.log.append("glLoadIdentity()")

    def load(self, m) -> None:
        self._stacks[self._mode][-1] = mx.as_matrix(m, "load")
        self.log.append("glLoadMatrix(M)")

    def mult(self, m, label: str = "glMultMatrix(M)") -> None:
        s = self._stacks[self._mode]
        s[-1] = s[-1] @ mx.as_matrix(m, "mult")
        self.log.append(label)

    # the GL/GLU calls -----------------------------------------------------------------------
    def translate(self, x, y=None, z=None) -> None:
        self.mult(mx.translate(x, y, z), f"glTranslate({_fmt(x, y, z)})")

    def rotate(self, angle, x, y=None, z=None) -> None:
        self.mult(mx.rotate(angle, x, y, z), f"glRotate({angle:g}, {_fmt(x, y, z)})")

    def scale(self, x, y=None, z=None) -> None:
        self.mult(mx.scale(x, y, z), f"glScale({_fmt(x, y, z)})")

    def frustum(self, l, r, b, t, n, f) -> None:
        self.mult(mx.frustum(l, r, b, t, n, f), f"glFrustum({l:g}, {r:g}, {b:g}, {t:g}, {n:g}, {f:g})")

    def ortho(self, l, r, b, t, n, f) -> None:
        self.mult(mx.ortho(l, r, b, t, n, f), f"glOrtho({l:g}, {r:g}, {b:g}, {t:g}, {n:g}, {f:g})")

    def ortho2d(self, l, r, b, t) -> None:
        self.mult(mx.ortho2d(l, r, b, t), f"gluOrtho2D({l:g}, {r:g}, {b:g}, {t:g})")

    def perspective(self, fovy, aspect, near, far) -> None:
        m = mx.perspective(fovy, aspect, near, far)
        self.mult(m, f"gluPerspective({fovy:g}, {aspect:g}, {near:g}, {far:g})")

    def look_at(self, eye, center, up) -> None:
        m = mx.look_at(eye, center, up)
        self.mult(m, f"gluLookAt({_fmt(*eye)}, {_fmt(*center)}, {_fmt(*up)})")


def _fmt(x, y=None, z=None) -> str:
    if y is None:
        x, y, z = np.asarray(x, dtype=float).reshape(3)
    return f"{float(x):g}, {float(y):g}, {float(z):g}"
