"""The vector and matrix calculator's operations: the course's ``Vec3`` and ``Matrix`` (1.4).

Each operation takes plain sequences (three numbers for a vector, a 4x4 nested list or array
for a matrix), validates them and returns a ``Result``: what was computed (``title``), the
course's equation it applies (``equation``, with its number), the value (a float, a (3,) or
(4,) vector or a (4, 4) matrix) and ``text()``, the result printed with the course's
conventions: vectors as column vectors (one component a line, in brackets) and matrices in
math order, ``M[row][col]``, the way ``p' = M p`` is written.

Bad operands are a ``ValueError`` of one line naming the operand and the value: a vector of
zero length cannot be normalised or have an angle with anything; a singular matrix has no
inverse (the refusal gives its determinant).  The angle between two vectors is the course's
equation 1.24 evaluated as ``atan2(|a x b|, a . b)``, which equals ``arccos(a.b / |a||b|)``
but keeps its precision for nearly parallel vectors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .matrix import as_matrix, is_invertible, vec3

__all__ = [
    "Result",
    "format_value",
    "dot",
    "cross",
    "length",
    "normalise",
    "angle",
    "add",
    "subtract",
    "product",
    "inverse",
    "transpose",
    "determinant",
    "transform",
]

_EPS = 1e-12


def _num(x: float, digits: int = 6) -> str:
    """A number for the result box: ``digits`` significant digits, no ``-0``."""
    if abs(x) < 5e-13:
        x = 0.0
    return f"{x:.{digits}g}"


def _column(v, indent: str, digits: int) -> list[str]:
    cells = [_num(float(x), digits) for x in v]
    w = max(len(c) for c in cells)
    return [f"{indent}[ {c:>{w}} ]" for c in cells]


def _matrix(m, indent: str, digits: int) -> list[str]:
    cells = [[_num(float(x), digits) for x in row] for row in np.asarray(m)]
    w = max(len(c) for row in cells for c in row)
    gap = " " if w > 6 else "  "  # (a 4x4 of 5-digit numbers fits 42 characters)
    return [f"{indent}[ " + gap.join(f"{c:>{w}}" for c in row) + " ]" for row in cells]


def format_value(value, indent: str = "  ", digits: int = 6) -> str:
    """``value`` as the result box prints it: a scalar on one line, a vector as a column, a
    matrix row by row (math order); ``digits`` significant digits."""
    a = np.asarray(value, dtype=np.float64)
    if a.ndim == 0:
        return indent + _num(float(a), digits)
    if a.ndim == 1:
        return "\n".join(_column(a, indent, digits))
    return "\n".join(_matrix(a, indent, digits))


@dataclass(frozen=True)
class Result:
    """One computed value and how it was computed.

    Attributes
    ----------
    title : str
        What was computed, e.g. ``"a x b"``.
    equation : str
        The course's equation it applies, with its number, e.g. ``"(1.25)"``.
    value : float or numpy.ndarray
        A scalar, a (3,) or (4,) vector, or a (4, 4) matrix.
    note : str
        One more line (units, what a sign means), or ``""``.
    operands : str
        The vector operands it was computed from, e.g. ``"a = (1, 2, 3), b = (1, 2, 4)"``.
    """

    title: str
    equation: str
    value: object
    note: str = ""
    operands: str = ""

    def __post_init__(self):
        if not np.all(np.isfinite(np.asarray(self.value, dtype=np.float64))):
            raise ValueError(f"{self.title} overflows a double (its operands are too large)")

    def text(self, digits: int = 6) -> str:
        """The result as plain text (``digits`` significant digits): the value, then how (the
        course's equation), what it says, and the operands it was computed from."""
        out = [f"{self.title} =", format_value(self.value, digits=digits)]
        out += [line for line in (self.equation and "by " + self.equation, self.note, self.operands) if line]
        return "\n".join(out)


def _v(v, name: str) -> np.ndarray:
    return vec3(v, f"vector {name}")


def _norm(a: np.ndarray) -> float:
    """``|a|`` without overflow or underflow on the way (scaled by the largest component)."""
    big = float(np.max(np.abs(a)))
    return big * float(np.linalg.norm(a / big)) if big > 0 else 0.0


def _nonzero(v, name: str) -> tuple[np.ndarray, float]:
    a = _v(v, name)
    n = _norm(a)
    if n == 0.0:
        raise ValueError(f"vector {name} = {_short(a)} has zero length")
    return a, n


def _short(a) -> str:
    return "(" + ", ".join(_num(float(x)) for x in np.asarray(a).reshape(-1)) + ")"


def _given(**vectors) -> str:
    return ", ".join(f"{k} = {_short(v)}" for k, v in vectors.items())


def _m(m, name: str) -> np.ndarray:
    return as_matrix(m, f"matrix {name}")


# vectors --------------------------------------------------------------------------------------
def dot(a, b) -> Result:
    """The dot product ``a . b = ax bx + ay by + az bz`` (1.22), with what its sign says."""
    x, y = _v(a, "a"), _v(b, "b")
    with np.errstate(over="ignore", invalid="ignore"):  # (an overflow is refused by Result)
        d = float(x @ y)
    note = ("> 0: acute, pointing the same way" if d > _EPS else
            "< 0: obtuse, pointing opposite ways" if d < -_EPS else "0: orthogonal (perpendicular)")
    return Result("a . b", "ax bx + ay by + az bz  (1.22)", d, note, _given(a=x, b=y))


def cross(a, b) -> Result:
    """The cross product ``a x b`` (1.25): perpendicular to both, right-handed."""
    x, y = _v(a, "a"), _v(b, "b")
    with np.errstate(over="ignore", invalid="ignore"):  # (an overflow is refused by Result)
        c = np.array([x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]])
    return Result("a x b", "(ay bz - az by, az bx - ax bz, ax by - ay bx)^T  (1.25)", c, "",
                  _given(a=x, b=y))


def length(v, name: str = "a") -> Result:
    """The magnitude ``|v| = sqrt(vx^2 + vy^2 + vz^2)`` (1.20)."""
    x = _v(v, name)
    return Result(f"|{name}|", "sqrt(x^2 + y^2 + z^2)  (1.20)", _norm(x), "",
                  _given(**{name: x}))


def normalise(v, name: str = "a") -> Result:
    """The unit vector ``v / |v|`` (1.21); a zero vector is refused."""
    x, n = _nonzero(v, name)
    unit = x / np.max(np.abs(x))  # (scaled first: a / |a| for 1e200 would be 0 / inf)
    unit = unit / np.linalg.norm(unit)
    return Result(f"{name} / |{name}|", f"{name} / |{name}|, |{name}| = {_num(n)}  (1.21)", unit, "",
                  _given(**{name: x}))


def angle(a, b) -> Result:
    """The angle between ``a`` and ``b`` in degrees, ``arccos(a.b / |a||b|)`` (1.24)."""
    x, _ = _nonzero(a, "a")
    y, _ = _nonzero(b, "b")
    xs, ys = x / np.max(np.abs(x)), y / np.max(np.abs(y))  # (the angle is the same; no overflow)
    c = np.cross(xs, ys)
    deg = math.degrees(math.atan2(float(np.sqrt(c @ c)), float(xs @ ys)))
    return Result("angle(a, b)", "arccos(a . b / (|a| |b|))  (1.24)", deg, "degrees", _given(a=x, b=y))


def add(a, b) -> Result:
    """``a + b``, component by component."""
    x, y = _v(a, "a"), _v(b, "b")
    return Result("a + b", "", x + y, "", _given(a=x, b=y))


def subtract(a, b) -> Result:
    """``a - b``, component by component (two points give the vector from b to a)."""
    x, y = _v(a, "a"), _v(b, "b")
    return Result("a - b", "", x - y, "", _given(a=x, b=y))


# matrices -------------------------------------------------------------------------------------
def product(a, b, names: str = "AB") -> Result:
    """The matrix product ``A B`` (1.43): ``B`` applies first to a column vector."""
    x, y = _m(a, names[0]), _m(b, names[1])
    return Result(f"{names[0]} {names[1]}", "C[i][j] = sum_k A[i][k] B[k][j]  (1.43)", x @ y,
                  f"p' = {names[0]} {names[1]} p applies {names[1]} first")


def inverse(m, name: str = "A") -> Result:
    """``A^-1``; a singular matrix is refused in one line that gives its determinant."""
    x = _m(m, name)
    if not is_invertible(x):
        raise ValueError(f"matrix {name} is singular (determinant {_num(float(np.linalg.det(x)))}): "
                         "it has no inverse")
    return Result(f"{name}^-1", f"{name}^-1 with {name} {name}^-1 = {name}^-1 {name} = I", np.linalg.inv(x))


def transpose(m, name: str = "A") -> Result:
    """``A^T``, the matrix flipped about its diagonal (1.44)."""
    return Result(f"{name}^T", f"{name}^T[i][j] = {name}[j][i]  (1.44)", _m(m, name).T.copy())


def determinant(m, name: str = "A") -> Result:
    """``|A|``: 0 for a singular matrix, the volume scale of the transformation otherwise."""
    d = float(np.linalg.det(_m(m, name)))
    note = "0: singular, no inverse" if abs(d) < 1e-12 else ("< 0: mirrors (changes handedness)"
                                                              if d < 0 else "")
    return Result(f"|{name}|", "det " + name, d, note)


def transform(m, v, point: bool = True, names: str = "Aa") -> Result:
    """``p' = A p`` with ``p = (x, y, z, 1)`` for a point or ``(x, y, z, 0)`` for a vector (1.46)."""
    x = _m(m, names[0])
    p = np.append(_v(v, names[1]), 1.0 if point else 0.0)
    kind = "point" if point else "vector"
    return Result(f"{names[0]} {names[1]}", f"p' = {names[0]} p, p = [x y z {int(point)}]^T "
                  f"({kind})  (1.46)", x @ p, "", f"{names[1]} = {_short(p)}")

