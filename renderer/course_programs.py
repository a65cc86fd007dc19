"""The course's console programs (Examples 2, 3, 3a and 4), run: what each prints, and notes.

Each ``example_*`` function does the listing's arithmetic in 32-bit floats (the course's
``Vec3``, ``Vec4`` and ``Matrix`` hold ``float``) and prints as its ``operator<<`` does: a vector
as ``(x,y,z)``, a matrix as ``{``, one tab-indented row per line with a space after each value,
``}``, numbers as ``cout`` prints a float by default (6 significant digits, like ``%g``).  The
listings' strings are printed with spaces where the course's text shows underscores (Example 4's
printed output shows they are spaces).  ``PROGRAMS`` maps ``"2"``, ``"3"``, ``"3a"`` and ``"4"``
to a ``Program``: its ``output`` lines and ``notes`` (where the course's text and the program
disagree, or where the listing leaves something out, and what was assumed).

* Example 2 (section 1.4.3): ``d.normalize()`` returns the *length* of ``d`` (and normalises
  ``d`` in place), so the line the listing labels "Normalise d gives" prints 12.6886, not a
  unit vector; the note gives the unit vector.
* Example 3 (section 1.4.5): ``M e`` and ``N = M R`` with ``R`` the 0.5 scale.  The course
  prints no output for it.
* Example 3a (section 1.5.1): ``P' = T P = (4, 6, 8, 1)``, as the course says.
* Example 4 (section 2.2.1): the depth-first ``updateScene`` of its dummy graph, printed by
  traversing ``renderer.examples_course.example_4()``'s scene; the same lines as the course's.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .traversal_print import traversal_lines

__all__ = ["PROGRAMS", "Program", "run", "fmt", "vec_str", "matrix_str"]

F = np.float32
PAUSE = "Press any key to continue . . ."  # system("pause")


class Program(NamedTuple):
    key: str
    title: str
    section: str
    output: tuple[str, ...]
    notes: tuple[str, ...]


def fmt(x) -> str:
    """``cout << x`` for a float: 6 significant digits, no trailing zeros (``%g``)."""
    v = float(F(x))
    return "0" if v == 0 and not np.signbit(v) else f"{v:g}"


def vec_str(v) -> str:
    """The course's ``operator<<`` of a vector: ``(x,y,z)``."""
    return "(" + ",".join(fmt(x) for x in v) + ")"


def matrix_str(m) -> list[str]:
    """The course's ``operator<<`` of a Matrix: ``{``, four tab-indented rows, ``}``."""
    return ["{", *("\t" + "".join(f"{fmt(x)} " for x in row) for row in np.asarray(m)), "}"]


def _cout(lines: list[str], label: str, value: list[str] | str) -> None:
    """``cout << label << value << endl``: a multi-line value continues the label's line."""
    if isinstance(value, str):
        lines.append(label + value)
    else:
        lines.append(label + value[0])
        lines.extend(value[1:])
        lines.append("")  # the Matrix's own endl, then the listing's


def example_2() -> Program:
    a, b, c = (np.array(v, dtype=F) for v in ((1, 2, 3), (1, 2, 4), (1, 2, 1)))
    out: list[str] = []
    _cout(out, "Vector a=", vec_str(a))
    _cout(out, "Vector b=", vec_str(b))
    _cout(out, "Vector c=", vec_str(c))
    length = np.sqrt(np.dot(a, a), dtype=F)
    _cout(out, "a has magnitude=", fmt(length))
    _cout(out, "The cross product of axb=", vec_str(np.cross(a, b).astype(F)))
    _cout(out, "The dot product of a.b=", fmt(np.dot(a, b)))
    d = (a + b + c * F(2.0)).astype(F)
    _cout(out, "Vector d=a+b+(c*2.0f) gives=", vec_str(d))
    norm = np.sqrt(np.dot(d, d), dtype=F)
    _cout(out, "Normalise d gives=", fmt(norm))  # normalize() returns the norm
    out.append(PAUSE)
    notes = (f"'Normalise d gives' prints what d.normalize() returns: the length |d| = {fmt(norm)} "
             f"(d itself becomes the unit vector {vec_str(d / norm)}); the listing prints no unit vector.",
             "The course prints no output for this program; these are its results.")
    return Program("2", "Example 2: the Vec3 class", "1.4.3 A Vector Class", tuple(out), notes)


def example_3() -> Program:
    m = np.array([[11, 12, 13, 14], [21, 22, 23, 24], [31, 32, 33, 34], [41, 42, 43, 44]], dtype=F)
    out: list[str] = []
    _cout(out, "Matrix M: :", matrix_str(m))
    e = np.array([1, 2, 3, 4], dtype=F)
    _cout(out, "Vector e: :", vec_str(e))
    _cout(out, "Vector f= Me: :", vec_str(m @ e))  # m * e is postMult: M times the column e
    r = np.diag(np.array([0.5, 0.5, 0.5, 1.0], dtype=F))
    _cout(out, "Matrix R (scaling matrix): ", matrix_str(r))
    _cout(out, "Matrix N= MR: :", matrix_str(m @ r))  # Matrix::mult(lhs, rhs): lhs rhs
    out.append(PAUSE)
    notes = ("The course prints no output for this program; these are its results.",
             "Vec4.h is not listed: a Vec4 is printed like a Vec3, as (x,y,z,w).",
             "Matrix(a00, a01, ...) fills row by row; m * e is M times the column vector e "
             "(postMult), and N = M R scales M's first three columns by 0.5.")
    return Program("3", "Example 3: the Matrix class", "1.4.5 A Matrix Class", tuple(out), notes)


def example_3a() -> Program:
    m = np.array([[1, 0, 0, 3], [0, 1, 0, 4], [0, 0, 1, 5], [0, 0, 0, 1]], dtype=F)
    p = np.array([1, 2, 3, 1], dtype=F)
    pp = m @ p
    out: list[str] = []
    _cout(out, "Matrix M: ", matrix_str(m))
    _cout(out, "Point P: ", vec_str(p))
    _cout(out, "Point P' = MP: ", vec_str(pp))
    notes = (f"P' = T P = {vec_str(pp)}, as the course says: the point (1, 2, 3) moved by the "
             "vector (3, 4, 5, 0).",
             "The listing's strings lose quote marks in the course's text (cout << Matrix M: << m "
             "and \"Point P:\\ << p would not compile); they are printed as meant.")
    return Program("3a", "Example 3a: a translation as a matrix", "1.5.1 Translation", tuple(out), notes)


def example_4() -> Program:
    from .examples_course import example_4 as graph

    out = ["Creating Scene Objects ", *traversal_lines(graph(), "dfs-pre", style="course"),
           "Scene Updated ", PAUSE]
    notes = ("The same lines as the course prints: updateScene visits a node, then its children "
             "left to right, depth first (open example 4 for the graph, or traverse any scene).",)
    return Program("4", "Example 4: scene graph traversal", "2.2.1 Traversing the Scene Graph",
                   tuple(out), notes)


PROGRAMS = {"2": example_2, "3": example_3, "3a": example_3a, "4": example_4}


def run(key: str) -> Program:
    """The ``Program`` of the course's Example ``key`` (2, 3, 3a or 4)."""
    try:
        return PROGRAMS[key]()
    except KeyError:
        raise ValueError(f"no course program {key!r}; try one of: {', '.join(PROGRAMS)}") from None
