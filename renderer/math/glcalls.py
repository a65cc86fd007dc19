"""OpenGL matrix calls as text: parse them, replay them, print matrices as ``glGetFloatv`` does.

A camera's projection is built the way the course builds it, by calls on the projection stack::

    glMatrixMode(GL_PROJECTION); glLoadIdentity(); glOrtho(-1, 2, -1.5, 1.5, -1, 1);
    glTranslatef(0.5, 0.5, 0)

``parse_calls`` reads such a sequence (calls separated by ``;`` or new lines, the ``f``/``d``
suffixes and C's ``0.5f`` literals accepted) into ``Call`` objects, each its canonical text and
the matrix it multiplies in (or loads); ``replay`` runs them on a ``MatrixStack`` exactly as
OpenGL would (each call post-multiplies, ``glLoadIdentity``/``glLoadMatrixf`` replace).
``glMultMatrixf`` and ``glLoadMatrixf`` take their 16 numbers in OpenGL's column-major order, as
``glGetFloatv`` returns them; ``column_major`` and ``format_column_major`` give that order.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from . import matrix as mx
from .stack import PROJECTION, MatrixStack

__all__ = ["Call", "parse_calls", "replay", "calls_text", "canonical_calls", "mult_matrix_call",
           "column_major", "format_column_major", "format_math", "num", "base_projection_calls"]

_CALL = re.compile(r"^\s*(gl[A-Za-z0-9]+)\s*\((.*)\)\s*$", re.S)
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?[fF]?$")

# name (without its f/d suffix) -> (number of arguments, what it does)
_VERBS = {
    "glTranslate": 3, "glRotate": 4, "glScale": 3, "glMultMatrix": 16, "glLoadMatrix": 16,
    "glLoadIdentity": 0, "glOrtho": 6, "glFrustum": 6, "gluPerspective": 4, "gluOrtho2D": 4,
}
_SUFFIXED = ("glTranslate", "glRotate", "glScale", "glMultMatrix", "glLoadMatrix")


@dataclass(frozen=True, eq=False)  # (arrays: compared by identity, never hashed by value)
class Call:
    """One call: its canonical ``text``, ``op`` (``"mult"``, ``"load"`` or ``"mode"``) and the
    ``matrix`` it multiplies in or loads (read-only; the identity for a mode switch)."""

    text: str
    op: str
    matrix: np.ndarray


def num(v: float) -> str:
    """A number as the shortest text that reads back as the same double (``0.5``, ``-1``)."""
    r = repr(float(v))
    return r[:-2] if r.endswith(".0") else r


def _ro(m) -> np.ndarray:
    a = np.array(m, dtype=np.float64)
    a.flags.writeable = False
    return a


def column_major(m) -> list[float]:
    """The 16 numbers of ``m`` in OpenGL's order (``glGetFloatv``: column by column)."""
    return [float(x) for x in np.asarray(m, dtype=np.float64).T.reshape(-1)]


def format_column_major(m, decimals: int = 4, per_line: int = 4, indent: str = "  ") -> str:
    """``m`` as ``glGetFloatv`` fills ``float[16]``: four lines, each one column of ``m`` (so
    the translation is the last line), with the array indices: ``[12..15]  tx ty tz 1``."""
    v = column_major(m)
    lines = []
    for i in range(0, 16, per_line):
        cells = " ".join(f"{x:{decimals + 6}.{decimals}f}" for x in v[i:i + per_line])
        lines.append(f"{indent}[{i:2d}..{i + per_line - 1:2d}] {cells}")
    return "\n".join(lines)


def format_math(m, decimals: int = 4, indent: str = "  ") -> str:
    """``m`` in math order (row by row, translation in the last column)."""
    return "\n".join(indent + " ".join(f"{x:{decimals + 6}.{decimals}f}" for x in row)
                     for row in np.asarray(m, dtype=np.float64))


def mult_matrix_call(m) -> str:
    """``glMultMatrixf(...)`` text for matrix ``m`` (its 16 numbers column-major, exact)."""
    a = mx.as_matrix(m, "glMultMatrixf")
    return "glMultMatrixf(" + ", ".join(num(x) for x in column_major(a)) + ")"


def _number(tok: str, where: str) -> float:
    t = tok.strip()
    if not _NUMBER.match(t):
        raise ValueError(f"{where}: {t!r} is not a number")
    v = float(t.rstrip("fF"))
    if not np.isfinite(v):
        raise ValueError(f"{where}: {t!r} is not a finite number")
    return v


def _one(src: str, label) -> Call:
    m = _CALL.match(src)
    if not m:
        raise ValueError(f"{label}: {src.strip()[:60]!r} is not a GL call like glTranslatef(0.5, 0.5, 0)")
    name, body = m.group(1), m.group(2)
    base = name
    if name[:-1] in _SUFFIXED and name[-1] in "fd":
        base = name[:-1]
    if base not in _VERBS:
        known = "glTranslatef, glRotatef, glScalef, glMultMatrixf, glLoadMatrixf, glLoadIdentity, " \
                "glOrtho, glFrustum, gluPerspective, gluOrtho2D"
        raise ValueError(f"{label}: {name} is not a projection call (use {known})")
    where = f"{label}: {name}"
    args = [] if not body.strip() else [_number(t, where) for t in body.split(",")]
    if len(args) != _VERBS[base]:
        raise ValueError(f"{where} takes {_VERBS[base]} numbers, got {len(args)}")
    try:
        if base == "glTranslate":
            mat, op = mx.translate(*args), "mult"
        elif base == "glRotate":
            mat, op = mx.rotate(args[0], *args[1:]), "mult"
        elif base == "glScale":
            mat, op = mx.scale(*args), "mult"
        elif base in ("glMultMatrix", "glLoadMatrix"):
            mat = np.asarray(args, dtype=np.float64).reshape(4, 4).T  # column-major, as GL takes it
            op = "mult" if base == "glMultMatrix" else "load"
        elif base == "glLoadIdentity":
            mat, op = np.eye(4), "load"
        elif base == "glOrtho":
            mat, op = mx.ortho(*args), "mult"
        elif base == "glFrustum":
            mat, op = mx.frustum(*args), "mult"
        elif base == "gluPerspective":
            mat, op = mx.perspective(*args), "mult"
        else:
            mat, op = mx.ortho2d(*args), "mult"
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
    suffix = name[-1] if base in _SUFFIXED else ""
    return Call(f"{base}{suffix}({', '.join(num(a) for a in args)})", op, _ro(mat))


@lru_cache(maxsize=256)
def _parse(text: str) -> tuple[Call, ...]:
    return tuple(_one(part, "{label}") for part in re.split(r"[;\n]", text) if part.strip())


def parse_calls(text: str, label="projection calls") -> tuple[Call, ...]:
    """The calls of ``text`` (``;`` or new-line separated); a ``ValueError`` names ``label``
    and the call at fault.  Parsed sequences are cached (a camera reads its own every frame)."""
    if not isinstance(text, str):
        raise ValueError(f"{label}: expected GL calls as text, got {type(text).__name__}")
    try:
        return _parse(text)
    except ValueError as exc:
        raise ValueError(str(exc).replace("{label}", str(label), 1)) from None


def calls_text(calls) -> str:
    """The canonical text of ``calls``: one ``; `` between calls."""
    return "; ".join(c.text for c in calls)


def canonical_calls(value, label) -> str:
    """Validator of a field holding extra GL calls: text (made canonical), a 4x4 matrix (made
    ``glMultMatrixf(...)``) or ``None``/``""`` (no calls)."""
    if value is None:
        return ""
    if not isinstance(value, str):
        try:
            a = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            a = None
        if a is None or a.shape not in ((4, 4), (16,)):
            raise ValueError(f"{label}: expected GL calls as text or a 4x4 matrix, got "
                             f"{type(value).__name__}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{label}: the matrix contains NaN or infinity")
        return mult_matrix_call(a.reshape(4, 4))
    return calls_text(parse_calls(value, label))


canonical_calls.kind, canonical_calls.info = "gl_calls", {}


def replay(calls, start=None) -> np.ndarray:
    """The projection matrix after ``calls``, starting from ``start`` (identity by default),
    computed on a ``MatrixStack`` in ``GL_PROJECTION`` mode as OpenGL would."""
    st = MatrixStack()
    st.matrix_mode(PROJECTION)
    if start is not None:
        st.load(start)
    for c in calls:
        if c.op == "load":
            st.load(c.matrix)
        elif c.op == "mult":
            st.mult(c.matrix, c.text)
    return np.array(st.top())


def base_projection_calls(kind: str, fovy: float, aspect: float, box, near: float, far: float,
                          aspect_text: str | None = None) -> list[Call]:
    """The calls that set up a camera's own projection: ``glMatrixMode(GL_PROJECTION);
    glLoadIdentity();`` then ``gluPerspective``, ``glOrtho`` or ``glFrustum`` (``box`` is left,
    right, bottom, top).  ``aspect_text`` is how the aspect is written (e.g. ``"w/h = 1.333"``)."""
    calls = [Call("glMatrixMode(GL_PROJECTION)", "mode", _ro(np.eye(4))),
             Call("glLoadIdentity()", "load", _ro(np.eye(4)))]
    if kind == "perspective":
        a = aspect_text or num(round(aspect, 6))
        calls.append(Call(f"gluPerspective({num(fovy)}, {a}, {_g(near)}, {_g(far)})", "mult",
                          _ro(mx.perspective(fovy, aspect, near, far))))
    else:
        l, r, b, t = box
        fn, make = ("glOrtho", mx.ortho) if kind == "orthographic" else ("glFrustum", mx.frustum)
        calls.append(Call(f"{fn}({', '.join(_g(x) for x in (l, r, b, t, near, far))})", "mult",
                          _ro(make(l, r, b, t, near, far))))
    return calls


def _g(x: float) -> str:
    """A fitted value (near, far, a box side) short enough to read: 6 significant digits."""
    return f"{float(x):.6g}"
