"""``Transform`` and ``Camera``: the nodes that carry a local matrix.

A Transform is either a raw 4x4 matrix (``mode == "matrix"``) or components composed in an
explicit ``order``: a string of the letters T (translate), R (rotate, Euler angles in
``rotation_order``), H (shear) and S (scale), multiplied left to right, so the right-most is
applied first.  The default ``"TRHS"`` scales, then shears, then rotates, then translates,
which is also what ``math.decompose`` factors a matrix into.

Cameras are placed by ``look_at`` (eye, center, up) or by a pose matrix; their local matrix is
the camera-to-parent pose, so a node under a camera (a head-light) moves with it.  A camera's
projection is the GL call sequence ``projection_calls`` gives: its own (``glLoadIdentity();
gluPerspective`` / ``glOrtho`` / ``glFrustum``) followed by ``extra_projection``, further calls
on the projection stack in GL order (the course's Example 1d: ``glOrtho(...); glTranslatef(0.5,
0.5, 0)``, so P = Ortho T), replayed as OpenGL would (``renderer.math.glcalls``).
"""

from __future__ import annotations

import numpy as np

from .. import math as fm
from ..math import glcalls
from .fields import Field, Label, choice, number, optional, vec
from .node import Node
from .pool import POOL

__all__ = ["Transform", "Camera"]

_COMPONENTS = ("translation", "rotation", "rotation_order", "scale", "shear", "order")


def _order(value, label):
    if not isinstance(value, str) or not value or any(c not in "TRHS" for c in value) \
            or len(set(value)) != len(value):
        raise ValueError(f"{label}: {value!r} must use each of the letters T, R, H, S at most once")
    return value


class _Posed(Node):
    """A node that owns a slot of the matrix pool."""

    def __init__(self, *args, **kw):
        self._slot = POOL.allocate(self)
        super().__init__(*args, **kw)

    def __del__(self):
        # a plain list append (no GL, no locks): cheaper than a weakref.finalize per node
        try:
            POOL.release(self.__dict__["_slot"])
        except Exception:  # noqa: S110 - half-built node, or the interpreter is shutting down
            pass

    @classmethod
    def from_values(cls, node_id: str, values: dict, skip=()):
        node = cls.__new__(cls)
        node._slot = POOL.allocate(node, write=False)
        node._init_bare(node_id)
        node._assign(values, skip)
        node._place_from_fields()
        return node

    def _place_from_fields(self) -> None:  # pragma: no cover - overridden
        pass

    @property
    def local_matrix(self) -> np.ndarray:
        """This node's matrix relative to its parent (read-only copy)."""
        return POOL.read(self._slot)

    def _write(self, m) -> None:
        POOL.write(self._slot, m)


class Transform(_Posed):
    """Multiplies its children by a local matrix (glPushMatrix; glMultMatrix; ...; glPopMatrix)."""

    kind = "transform"
    mode = Field("components", choice("components", "matrix"), "raw matrix or components")
    translation = Field((0.0, 0.0, 0.0), vec(3))
    rotation = Field((0.0, 0.0, 0.0), vec(3), "Euler angles in degrees (x, y, z)")
    rotation_order = Field("XYZ", choice(*fm.ORDERS), "the order the Euler rotations apply in")
    scale = Field((1.0, 1.0, 1.0), vec(3))
    shear = Field((0.0, 0.0, 0.0), vec(3), "(xy, xz, yz) shear factors")
    order = Field("TRHS", _order, "composition order, left to right; the right-most applies first")

    def __init__(self, matrix=None, name: str | None = None, **kw):
        super().__init__(name, **kw)
        if matrix is not None:
            self.matrix = matrix
        elif any(k not in ("id", "children") for k in kw):  # the pool slot starts as the identity
            self._recompose()

    @property
    def matrix(self) -> np.ndarray:
        return self.local_matrix

    @matrix.setter
    def matrix(self, m) -> None:
        a = fm.as_matrix(m, f"Transform '{self.name}' matrix")
        _refuse_singular(a, f"Transform '{self.name}' matrix")
        self._f_mode = "matrix"
        self._write(a)
        self._changed("matrix")

    def _check_consistency(self) -> None:
        # translations and rotations are always invertible: only a scale or a shear can flatten
        d = self.__dict__  # (read directly: this runs for every edit and every loaded node)
        if d.get("_f_mode", "components") == "components" and \
                (d.get("_f_scale", _ONE) != _ONE or d.get("_f_shear", _ZERO) != _ZERO):
            _refuse_singular(self.compose(), f"Transform '{self.name}' (scale {self.scale})")

    def compose(self) -> np.ndarray:
        """The matrix the components give (whatever the mode); identity parts are skipped."""
        m = None
        for letter in self.order:
            if letter == "T":
                t = self.translation
                if t == (0.0, 0.0, 0.0):
                    continue
                part = _EYE.copy()
                part[:3, 3] = t  # already validated: three finite floats
            elif letter == "R":
                if self.rotation == (0.0, 0.0, 0.0):
                    continue
                part = fm.euler_matrix(self.rotation, self.rotation_order)
            elif letter == "H":
                h = self.shear
                if h == (0.0, 0.0, 0.0):
                    continue
                part = fm.shear(xy=h[0], xz=h[1], yz=h[2])
            else:
                if self.scale == (1.0, 1.0, 1.0):
                    continue
                part = fm.scale(self.scale)
            m = part if m is None else m @ part
        return _EYE.copy() if m is None else m

    def _recompose(self) -> None:
        if self.mode == "components":
            self._write(self.compose())

    def _place_from_fields(self) -> None:
        d = self.__dict__
        if d.get("_f_mode", "components") != "components":
            return  # the caller writes the raw matrix next
        if d.get("_f_rotation", _ZERO) == _ZERO and d.get("_f_shear", _ZERO) == _ZERO and \
                d.get("_f_scale", _ONE) == _ONE:
            # a plain translation, the common case of a loaded file
            POOL.write_translation(self._slot, d.get("_f_translation", _ZERO))
            return
        self._recompose()

    def _changed(self, what: str) -> None:
        if what == "mode" and self.mode == "components":
            self._adopt(self.local_matrix)
        elif what in _COMPONENTS and self.mode == "matrix":
            # editing one component of a raw matrix: take the others from the matrix
            new = getattr(self, "_f_" + what)
            self._adopt(self.local_matrix)
            setattr(self, "_f_" + what, new)
            self._f_mode = "components"
        if what in _COMPONENTS or what == "mode":
            self._recompose()
        super()._changed(what)

    def _adopt(self, m) -> None:
        """Set the components (order TRHS) from matrix ``m`` without notifying."""
        d = fm.decompose(m)
        self._f_translation = tuple(d.translation.tolist())
        self._f_rotation = tuple(d.euler(self.rotation_order).tolist())
        self._f_scale = tuple(d.scale.tolist())
        self._f_shear = tuple(d.shear.tolist())
        self._f_order = "TRHS"

    def set_components(self, **values) -> None:
        """Set several components at once; all are validated before any is applied."""
        fields = type(self).__dict__
        staged = {}
        for k, v in values.items():
            if k not in _COMPONENTS:
                raise ValueError(f"Transform: {k!r} is not a component ({', '.join(_COMPONENTS)})")
            staged[k] = fields[k].check(v, Label(self, k))
        old = {k: getattr(self, "_f_" + k, None) for k in staged}
        old_mode = self.mode
        for k, v in staged.items():
            setattr(self, "_f_" + k, v)
        self._f_mode = "components"
        try:
            self._check_consistency()
        except ValueError:
            for k, v in old.items():
                if v is None:
                    delattr(self, "_f_" + k)
                else:
                    setattr(self, "_f_" + k, v)
            self._f_mode = old_mode
            raise
        self._recompose()
        super()._changed("components")


_EYE = np.eye(4)
_ZERO = (0.0, 0.0, 0.0)
_ONE = (1.0, 1.0, 1.0)


def _refuse_singular(m, label) -> None:
    if not fm.is_invertible(m):
        raise ValueError(f"{label} is singular (determinant {np.linalg.det(m):.3g}): "
                         "it would flatten everything below it")


def _positive(value, label):
    return number(0.0, np.inf, lo_open=True)(value, label)


class Camera(_Posed):
    """A viewpoint with a projection; ``placement`` is ``look_at`` or ``matrix`` (a pose)."""

    kind = "camera"
    projection = Field("perspective", choice("perspective", "orthographic", "frustum"))
    fovy = Field(60.0, number(1e-3, 179.999), "vertical field of view in degrees")
    aspect = Field(None, optional(_positive), "width / height; None follows the viewport")
    near = Field(1.0, number(), "near clipping distance")
    far = Field(20.0, number(), "far clipping distance")
    left = Field(-1.0, number())
    right = Field(1.0, number())
    bottom = Field(-1.0, number())
    top = Field(1.0, number())
    placement = Field("look_at", choice("look_at", "matrix"))
    eye = Field((0.0, 0.0, 3.0), vec(3))
    center = Field((0.0, 0.0, 0.0), vec(3))
    up = Field((0.0, 1.0, 0.0), vec(3))
    extra_projection = Field("", glcalls.canonical_calls,
                             "GL calls on the projection after the camera's own, in GL order "
                             "(each post-multiplies), separated by ';': glTranslatef, glRotatef, "
                             "glScalef, glMultMatrixf (16 numbers, column-major), glLoadMatrixf, ...")

    def __init__(self, name: str | None = None, pose=None, **kw):
        super().__init__(name, **kw)
        if pose is not None:
            self.pose = pose
        else:
            self._place()

    def _check_consistency(self) -> None:
        self.projection_matrix(1.0)
        if self.placement == "look_at":
            fm.look_at(self.eye, self.center, self.up)

    def _place_from_fields(self) -> None:
        self._place()

    def _place(self) -> None:
        if self.placement == "look_at":
            self._write(fm.invert(fm.look_at(self.eye, self.center, self.up)))

    def _changed(self, what: str) -> None:
        if what in ("eye", "center", "up", "placement"):
            self._place()
        super()._changed(what)

    @property
    def pose(self) -> np.ndarray:
        """Camera-to-parent matrix (the inverse of the view matrix for an unparented camera)."""
        return self.local_matrix

    @pose.setter
    def pose(self, m) -> None:
        a = fm.as_matrix(m, f"Camera '{self.name}' pose")
        fm.invert(a)  # refuse a singular pose
        self._f_placement = "matrix"
        self._write(a)
        self._changed("pose")

    def projection_calls(self, aspect: float | None = None) -> list:
        """The GL calls that build this camera's ``GL_PROJECTION_MATRIX`` for a viewport of
        ``aspect`` (used when ``self.aspect`` is None): ``glMatrixMode(GL_PROJECTION);
        glLoadIdentity();`` its own projection, then the ``extra_projection`` calls."""
        a = self.aspect or aspect or 1.0
        base = glcalls.base_projection_calls(
            self.projection, self.fovy, a, (self.left, self.right, self.bottom, self.top),
            self.near, self.far)
        return base + list(glcalls.parse_calls(self.extra_projection, Label(self, "extra_projection")))

    def projection_matrix(self, aspect: float | None = None) -> np.ndarray:
        """The projection for a viewport of ``aspect`` (used when ``self.aspect`` is None)."""
        a = self.aspect or aspect or 1.0
        if self.projection == "perspective":
            p = fm.perspective(self.fovy, a, self.near, self.far)
        elif self.projection == "orthographic":
            p = fm.ortho(self.left, self.right, self.bottom, self.top, self.near, self.far)
        else:
            p = fm.frustum(self.left, self.right, self.bottom, self.top, self.near, self.far)
        extra = self.__dict__.get("_f_extra_projection")
        if extra:
            p = glcalls.replay(glcalls.parse_calls(extra, Label(self, "extra_projection")), p)
            if not fm.is_invertible(p):
                raise ValueError(f"{Label(self, 'extra_projection')}: {extra[:60]!r} makes the "
                                 "projection singular (nothing could be drawn)")
        return p
