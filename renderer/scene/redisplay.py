"""``Redisplay``: the course's animated ``glRotatef(theta, ...)``, counted in redisplays.

The course's programs animate by redrawing as fast as they can: ``drawGLScene(theta)`` then
``theta += 1.0f`` in the message loop (section 1.3.2).  A ``Redisplay`` node is that loop as a
transform on the scene's animation clock (``Scene.time``: ``Scene.update(dt)`` advances it,
``Scene.seek(t)`` and ``frustum render --time T`` jump): time ``t`` is ``redisplays + floor(t *
rate)`` redisplays, and the matrix is a function of that count only, so the same time always
gives the same matrix (``animation.seek`` poses it with the Spin and Keyframes nodes).

With ``reset`` on (the course's listings: ``glLoadIdentity()`` at the top of every redisplay)
the matrix after ``k`` redisplays is ``R(theta0 + k * step, axis)``.  With ``reset`` off the
modelview is never reset, so what a redisplay leaves on the matrix stack carries into the next
one: Example 1e's calls ``glRotatef(theta); glTranslatef(1, 0, 0); glTranslatef(-2, 0, 0)`` leave
``R(theta) T(-1, 0, 0)`` (``carry`` is that translation), and the picture of redisplay ``k`` is
drawn at ``C_k R(theta_k)`` with ``C_0 = I`` and ``C_(j+1) = C_j R(theta_j) T(carry)``: the
spheres drift away one carried translation per redisplay.  (With push/pop, Example 1f, nothing
is left on the stack, and resetting or not makes no difference.)
"""

from __future__ import annotations

import math

import numpy as np

from .. import math as fm
from .animation import axis_check
from .fields import Field, boolean, integer, number, vec
from .transform import _Posed

__all__ = ["Redisplay", "MAX_REDISPLAYS"]

MAX_REDISPLAYS = 100_000  # about 28 minutes at 60 redisplays a second
_OWN = ("rate", "redisplays", "theta0", "step", "axis", "reset", "carry")


class Redisplay(_Posed):
    """A transform whose matrix is the course's ``glRotatef(theta, axis)`` after ``redisplays``
    redraws (and, with ``reset`` off, everything earlier redraws left on the modelview)."""

    kind = "redisplay"
    rate = Field(60.0, number(0.0, 1000.0, lo_open=True), "redisplays per second of the play clock")
    redisplays = Field(0, integer(0, MAX_REDISPLAYS), "redisplays drawn before time 0 (theta's frame count)")
    theta0 = Field(30.0, number(-1e6, 1e6), "theta at the first redisplay, degrees")
    step = Field(1.0, number(-360.0, 360.0), "theta += step at every redisplay (the course: 1.0f)")
    axis = Field((1.0, 1.0, 0.0), axis_check, "glRotatef(theta, x, y, z): the axis")
    reset = Field(True, boolean, "glLoadIdentity() at every redisplay; off: the modelview carries over")
    carry = Field((-1.0, 0.0, 0.0), vec(3),
                  "the translation one redisplay leaves on the stack (1e: +1 then -2)")

    def __init__(self, name: str | None = None, **kw):
        self._cached = None  # (key, C_k): the carried matrix of the last count asked for
        super().__init__(name, **kw)
        self._place_from_fields()

    # the clock ------------------------------------------------------------------------------
    def count(self, t: float | None = None) -> int:
        """The redisplays drawn by time ``t`` (default: the scene's time; 0 outside a scene):
        ``redisplays`` before time 0, then ``rate`` a second."""
        if t is None:
            t = self._scene.time if self._scene is not None else 0.0
        more = math.floor(max(float(t), 0.0) * self.rate + 1e-9)
        return int(min(MAX_REDISPLAYS, self.redisplays + more))

    def place_at(self, t: float) -> None:
        """Pose at time ``t`` (``animation.seek`` calls it for every Redisplay)."""
        self._write(self.matrix_at(self.count(t)))

    def theta(self, k: int | None = None) -> float:
        """theta (degrees) at redisplay ``k`` (default: the current one)."""
        return self.theta0 + (self.count() if k is None else k) * self.step

    def gl_calls(self) -> list[tuple[str, np.ndarray]]:
        """The OpenGL calls this node is now, as ``(text, matrix)`` (for the CTM dialog): what
        earlier redisplays left on the modelview (with ``reset`` off), then ``glRotatef``."""
        k = self.count()
        x, y, z = self.axis
        rot = (f"glRotatef({self.theta(k):g}, {x:g}, {y:g}, {z:g})  (theta after {k} redisplays)",
               fm.rotate(self.theta(k), *self.axis))
        if self.reset or k == 0:
            return [rot]
        return [(f"glMultMatrixf(C)  (left on the stack by {k} redisplays)", self._carried(k)), rot]

    # the matrix -----------------------------------------------------------------------------
    def matrix_at(self, k: int) -> np.ndarray:
        """The matrix after ``k`` redisplays."""
        rot = fm.rotate(self.theta(k), *self.axis)
        if self.reset:
            return rot
        return self._carried(k) @ rot

    def _carried(self, k: int) -> np.ndarray:
        """``C_k``, what ``k`` redisplays left on the stack, in closed form: every rotation is
        about the one axis, so they commute and ``C_k = T(sum_m R(S_m) carry) R(S_k)`` with
        ``S_m = theta_0 + ... + theta_(m-1)`` (each ``R(S) T(c)`` is ``T(R(S) c) R(S)``): one
        vectorised sum of k cosines and sines, whatever the seek's direction."""
        key = (self.theta0, self.step, self.axis, self.carry, k)
        cached = self.__dict__.get("_cached")  # (loads set fields before __init__ runs)
        if cached is not None and cached[0] == key:
            return cached[1]
        m = np.arange(1, k + 1, dtype=np.float64)
        s = np.mod(m * self.theta0 + self.step * m * (m - 1) / 2.0, 360.0)  # S_m, degrees
        a = np.radians(s)
        cs, sn = float(np.cos(a).sum()), float(np.sin(a).sum())
        u = np.asarray(self.axis, dtype=np.float64)
        u = u / np.max(np.abs(u))
        u = u / np.linalg.norm(u)
        c = np.asarray(self.carry, dtype=np.float64)
        out = fm.rotate(float(s[-1]) if k else 0.0, *u)
        out[:3, 3] = c * cs + np.cross(u, c) * sn + u * float(u @ c) * (k - cs)  # sum R(S_m) c
        self._cached = (key, out)
        return out

    def _place_from_fields(self) -> None:
        self._write(self.matrix_at(self.count()))

    def _changed(self, what: str) -> None:
        if what in _OWN:
            self._place_from_fields()
        super()._changed(what)
