"""Frames and the change of frame (course 1.4.2), and the camera's UVN frame (1.5.8).

A frame is ``(P0, v1, v2, v3)``: an origin and three independent axes, all given in world
coordinates.  Stored as the 4x4 matrix ``F = [v1 v2 v3 P0]`` (axes and origin as columns, last
row ``0 0 0 1``), which is exactly a node's world matrix: its columns are the node's x, y and z
axes and its origin in the world.

The course's change of frame (equations 1.36 to 1.40): the second frame ``(Q0, u1, u2, u3)``
written in terms of the first, ``u_i = g_i1 v1 + g_i2 v2 + g_i3 v3`` and
``Q0 = g_41 v1 + g_42 v2 + g_43 v3 + P0``, gives the matrix ``M`` whose rows are those
``g``; then a point or vector with representation ``b`` in the second frame (``b4 = 1`` for a
point, ``0`` for a vector) has representation ``a = M^T b`` in the first.  ``change_of_frame``
computes the ``g`` by solving in the first frame (``M^T = F1^-1 F2``), so frames whose axes are
not orthonormal work too; a frame whose axes are not independent is refused.

The UVN frame: a camera at ``C`` looking at a centre with an up vector has ``n`` from the
centre back to the eye (OpenGL's camera looks down ``-n``; the course's figure 1.29 draws ``n``
along the viewing direction, so its ``n`` is this one negated), ``u = up x n`` normalised
(right) and ``v = n x u`` (up).  ``T_view = R T`` (1.67, 1.68): ``T`` moves ``C`` to the
origin, ``R``'s rows are ``u``, ``v``, ``n``.  ``uvn_frame`` checks it against ``look_at``
(``gluLookAt``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .calc import format_value
from .matrix import as_matrix, invert, is_invertible, look_at, normalize, vec3

__all__ = ["frame_matrix", "frame_of", "FrameChange", "change_of_frame", "UVNFrame", "uvn_frame",
           "uvn_of_view"]


def frame_matrix(origin, x, y, z, name: str = "frame") -> np.ndarray:
    """``F = [x y z origin]`` as a 4x4 matrix; refused when the axes are not independent."""
    f = np.eye(4)
    for i, (v, what) in enumerate(((x, "axis 1"), (y, "axis 2"), (z, "axis 3"), (origin, "origin"))):
        f[:3, i] = vec3(v, f"{name} {what}")
    if not is_invertible(f):
        raise ValueError(f"{name}: its axes are not independent (determinant "
                         f"{np.linalg.det(f[:3, :3]):.3g}), so they span no 3-D frame")
    return f


def frame_of(world) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(origin, x, y, z)`` of the frame whose matrix is ``world`` (a node's world matrix)."""
    m = as_matrix(world, "world matrix")
    return m[:3, 3].copy(), m[:3, 0].copy(), m[:3, 1].copy(), m[:3, 2].copy()


@dataclass(frozen=True)
class FrameChange:
    """A change of frame and its result.

    Attributes
    ----------
    M : numpy.ndarray
        The course's matrix (1.40): rows ``g_1 .. g_4``, the second frame in terms of the first.
    given : numpy.ndarray
        The representation given, homogeneous (4,): ``b`` (second frame) when ``forward``, else
        ``a`` (first frame).
    result : numpy.ndarray
        The representation computed, homogeneous (4,): ``a`` when ``forward``, else ``b``.
    forward : bool
        True for ``a = M^T b`` (second frame to first), False for ``b = (M^T)^-1 a``.
    """

    M: np.ndarray
    given: np.ndarray
    result: np.ndarray
    forward: bool

    def text(self, digits: int = 6) -> str:
        """The change of frame as plain text: the result and what it was computed from, the
        representations written as transposed rows (``[x y z w]^T``, as the course writes
        column vectors in text), then ``M``."""
        kind = "point" if self.given[3] == 1.0 else "vector"
        if self.forward:
            head = [f"a = M^T b = {_transposed(self.result, digits)}  (in the first frame)",
                    f"b = {_transposed(self.given, digits)}  (a {kind} in the second frame)"]
        else:
            head = [f"b = (M^T)^-1 a = {_transposed(self.result, digits)}  (in the second frame)",
                    f"a = {_transposed(self.given, digits)}  (a {kind} in the first frame)"]
        return "\n".join([
            *head,
            "M: the second frame in terms of the first (1.40); rows g1 (u1), g2 (u2), g3 (u3), g4 (Q0)",
            format_value(self.M, digits=digits),
        ])


def _transposed(v, digits: int) -> str:
    return "[" + " ".join(format_value(x, "", digits) for x in v) + "]^T"


def change_of_frame(first, second, coords, point: bool = True, forward: bool = True) -> FrameChange:
    """Represent a point or vector of one frame in the other (course 1.36 to 1.40).

    Parameters
    ----------
    first, second : array_like (4, 4)
        The frames ``(P0, v1, v2, v3)`` and ``(Q0, u1, u2, u3)`` as ``frame_matrix`` builds them.
    coords : array_like (3,)
        The representation given: in the second frame when ``forward``, else in the first.
    point : bool
        A point (fourth coordinate 1) or a vector (0).
    forward : bool
        ``a = M^T b`` (second frame to first) when True, ``b = (M^T)^-1 a`` otherwise.
    """
    f1 = as_matrix(first, "first frame")
    f2 = as_matrix(second, "second frame")
    for f, name in ((f1, "first frame"), (f2, "second frame")):
        if not is_invertible(f):
            raise ValueError(f"{name}: its axes are not independent, so it is no frame")
    mt = invert(f1) @ f2  # columns: u1, u2, u3, Q0 written in the first frame
    mt[3] = (0.0, 0.0, 0.0, 1.0)
    given = np.append(vec3(coords, "coordinates"), 1.0 if point else 0.0)
    other = mt @ given if forward else invert(mt) @ given
    other[3] = given[3]
    return FrameChange(mt.T.copy(), given, other, forward)


@dataclass(frozen=True)
class UVNFrame:
    """A camera's UVN frame and ``T_view = R T`` (1.67, 1.68), checked against ``gluLookAt``.

    Attributes
    ----------
    eye, center, up : numpy.ndarray
        The ``gluLookAt`` arguments (world coordinates).
    u, v, n : numpy.ndarray
        Right, up and back (centre to eye) unit vectors.
    R, T, T_view : numpy.ndarray
        Rotation (rows u, v, n), translation by ``-C``, and their product ``R T``.
    look_at : numpy.ndarray
        ``gluLookAt(eye, center, up)`` computed independently (``renderer.math.look_at``).
    """

    eye: np.ndarray
    center: np.ndarray
    up: np.ndarray
    u: np.ndarray
    v: np.ndarray
    n: np.ndarray
    R: np.ndarray
    T: np.ndarray
    T_view: np.ndarray
    look_at: np.ndarray

    @property
    def difference(self) -> float:
        """``max |R T - gluLookAt|``."""
        return float(np.max(np.abs(self.T_view - self.look_at)))

    def text(self, view=None, digits: int = 6) -> str:
        """The frame as plain text (``digits`` significant digits); with ``view`` also how far
        the drawn view matrix is from ``R T``."""
        out = [
            "gluLookAt(eye, center, up): eye " + _row(self.eye) + ", center " + _row(self.center)
            + ", up " + _row(self.up),
            "n = (C - centre) / |C - centre|  (back)",
            "u = up x n / |up x n|  (right)",
            "v = n x u  (up)",
            _columns(digits, ("u", self.u), ("v", self.v), ("n", self.n)),
            "T (translate by -C)", format_value(self.T, digits=digits),
            "R (rows u, v, n)", format_value(self.R, digits=digits),
            "T_view = R T  (1.67, 1.68)", format_value(self.T_view, digits=digits),
            f"R T vs gluLookAt: {'equal' if self.difference < 1e-9 else 'DIFFER'} "
            f"(max difference {self.difference:.3g})",
        ]
        if view is not None:
            d = float(np.max(np.abs(self.T_view - np.asarray(view))))
            out.append(f"R T vs the view drawn: {'equal' if d < 1e-9 else 'DIFFER'} (max difference {d:.3g})")
        return "\n".join(out)


def _columns(digits, *named) -> str:
    """Column vectors side by side under their names (``u``, ``v``, ``n``)."""
    cells = [[format_value(x, "", digits) for x in v] for _name, v in named]
    w = max(len(c) for col in cells for c in col)
    head = "  " + " ".join(f"{name:^{w + 4}}" for name, _v in named)
    rows = ["  " + " ".join(f"[ {col[i]:>{w}} ]" for col in cells) for i in range(3)]
    return "\n".join([head.rstrip(), *rows])


def _row(v) -> str:
    return "(" + ", ".join(f"{float(x):.4g}" for x in v) + ")"


def uvn_frame(eye, center, up) -> UVNFrame:
    """The UVN frame of a camera at ``eye`` looking at ``center`` (``gluLookAt``'s arguments)."""
    c = vec3(eye, "camera eye")
    back = c - vec3(center, "camera center")
    if float(np.linalg.norm(back)) < 1e-12:
        raise ValueError(f"camera: eye and center are the same point {c.tolist()}")
    n = back / np.linalg.norm(back)
    side = np.cross(normalize(up, "camera up"), n)
    if float(np.linalg.norm(side)) < 1e-9:
        raise ValueError(f"camera: up {vec3(up).tolist()} is parallel to the view direction")
    u = side / np.linalg.norm(side)
    v = np.cross(n, u)
    r, t = np.eye(4), np.eye(4)
    r[0, :3], r[1, :3], r[2, :3] = u, v, n
    t[:3, 3] = -c
    return UVNFrame(c, vec3(center), vec3(up), u, v, n, r, t, r @ t, look_at(c, center, up))


def uvn_of_view(view) -> UVNFrame:
    """The UVN frame of a camera given by its view matrix (a rigid world-to-eye transform):
    the eye is where the view puts the origin, the centre one unit down ``-n``, up is ``v``."""
    pose = invert(as_matrix(view, "view matrix"))
    eye = pose[:3, 3]
    n = normalize(pose[:3, 2], "view matrix z axis")
    return uvn_frame(eye, eye - n, pose[:3, 1])
