"""What the F1 inspector shows: the current transformation matrix at a node, and how it is built.

``ctm_report`` follows one path from the root to a node as the course's programs do: start
with the view (``gluLookAt``) on the modelview stack, and for each node with a local matrix
``glPushMatrix`` and multiply it in, written as the GL calls that make it (a components
Transform as ``glTranslatef``/``glRotatef``/``glScalef`` in its order).  It replays those calls
on a ``MatrixStack`` and compares the result with the explicit product of the local matrices
(the course's ``isRawMatrixMode`` check), and walks one vertex through the pipeline:
object -> world -> eye -> clip -> NDC -> window.

As the course's Example 3c uses its message box, the report keeps apart the node's own matrix
``M`` (``local``, with its GL calls and its decomposition: 3b's C reads 45 degrees about y),
the composed model matrix ``C`` (the product of the local matrices from the root, no view) and
the running product with the view (``modelview`` = V C, what ``glGetFloatv(GL_MODELVIEW_MATRIX)``
returns).  ``format_matrix`` prints math order; ``glcalls.format_column_major`` the 16 floats
in ``glGetFloatv``'s order, as the course's ``Matrix::toString`` shows them.  Given the camera's
projection call sequence, the report lists it, checks its replay against the projection, and,
when the camera has extra projection calls E, compares what GL draws (P E MV) with the two
readings of the course's remark on post- and pre-multiplying (``claim``).  ``course_note``
recognises Example 3b's C on the path and says how the course's printed C differs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import math as fm
from .math import glcalls

__all__ = ["CtmReport", "ctm_report", "gl_calls", "format_matrix", "decomposition_of", "course_note",
           "COURSE_3B_PRINTED"]

_AXES = {"X": (1, 0, 0), "Y": (0, 1, 0), "Z": (0, 0, 1)}

# Example 3b's print-out as the course shows it ("Matrix C: {...}"): four lines of four, each
# line one column of the matrix (glGetFloatv's order, the last line the translation)
COURSE_3B_PRINTED = (0.71, 0.00, -0.71, 0.0, 0.00, 1.00, 0.00, 0.0, 0.71, 0.00, 0.71, 0.0,
                     -2.74, 0.00, -7.21, 1.0)
_P3B = (1.5, 2.5, 3.5)


@dataclass
class Level:
    name: str
    kind: str
    calls: list[str]
    local: np.ndarray
    running: np.ndarray  # modelview after this level


@dataclass
class CtmReport:
    node_name: str
    projection: np.ndarray
    view: np.ndarray
    modelview: np.ndarray
    levels: list[Level]
    replayed: np.ndarray  # the modelview from replaying the GL calls on a MatrixStack
    agreement: float  # max |replayed - explicit|
    determinant: float
    inverse: np.ndarray | None
    decomposition: dict | None  # of the modelview
    vertex_index: int | None
    walk: list[tuple[str, np.ndarray]] = field(default_factory=list)
    local: np.ndarray = field(default_factory=lambda: np.eye(4))  # the node's own matrix M
    local_calls: list[str] = field(default_factory=list)
    local_decomposition: dict | None = None
    composed: np.ndarray = field(default_factory=lambda: np.eye(4))  # C: product from the root, no view
    composed_decomposition: dict | None = None
    projection_calls: list[str] = field(default_factory=list)
    projection_agreement: float | None = None  # max |replay(projection_calls) - projection|
    claim: list[str] = field(default_factory=list)
    note: list[str] = field(default_factory=list)

    def text(self) -> str:
        """The report as plain text (the dialog's "Copy as text")."""
        out = [f"CTM at {self.node_name}", ""]
        if self.projection_calls:
            out += ["Projection, as the GL calls that build it:",
                    "  " + ";\n  ".join(self.projection_calls) + ";",
                    f"  (replayed: max difference {self.projection_agreement:.3g} from GL_PROJECTION_MATRIX)",
                    ""]
        out += _both("GL_PROJECTION_MATRIX", self.projection)
        out += [f"Node's own matrix M ({'; '.join(self.local_calls) or 'none: identity'})"]
        out += _both(None, self.local, indent="  ")
        out += _decomp_lines("decomposition of M (local)", self.local_decomposition)
        out += ["", "Composed model matrix C (root to node, without the view)"]
        out += _both(None, self.composed, indent="  ")
        out += _decomp_lines("decomposition of C", self.composed_decomposition)
        out += [""] + _both("GL_MODELVIEW_MATRIX = V C (the running product with the view)",
                            self.modelview)
        out += ["Matrix stack from the root:"]
        for lv in self.levels:
            out.append(f"  {lv.kind} '{lv.name}':  " + "; ".join(lv.calls))
            out.append(format_matrix(lv.running, indent="    "))
        out += [
            "",
            f"call sequence vs explicit matrices: max difference {self.agreement:.3g}",
            f"determinant {self.determinant:.6g}",
        ]
        if self.inverse is not None:
            out += ["inverse", format_matrix(self.inverse)]
        out += _decomp_lines("decomposition of the modelview M = T R H S", self.decomposition)
        if self.claim:
            out += [""] + self.claim
        if self.note:
            out += [""] + self.note
        if self.walk:
            label = f"vertex {self.vertex_index}" if self.vertex_index is not None else "the origin"
            out += ["", f"Vertex walk ({label}):"]
            out += [
                f"  {name:<7} {np.array2string(v, precision=4, suppress_small=True)}" for name, v in self.walk
            ]
        return "\n".join(out)


def _both(title, m, indent="  ") -> list[str]:
    head = [title] if title else []
    return head + [f"{indent}math order (rows):", format_matrix(m, indent=indent + "  "),
                   f"{indent}glGetFloatv order (float[16], column by column):",
                   glcalls.format_column_major(m, indent=indent + "  "), ""]


def _decomp_lines(title, d) -> list[str]:
    if not d:
        return [f"{title}: not affine (no decomposition)"]
    return [f"{title}: " + ", ".join(f"{k} {v}" for k, v in d.items())]


def format_matrix(m, indent: str = "  ") -> str:
    """``m`` in math order, row by row (translation in the last column)."""
    return "\n".join(indent + " ".join(f"{v:10.4f}" for v in row) for row in np.asarray(m))


def _rounded(v, n=4) -> list:
    return (np.round(v, n) + 0.0).tolist()  # (+ 0.0: no "-0.0")


def decomposition_of(m) -> dict | None:
    """``M = T R H S`` of ``m`` for reading: translation, rotation as an angle about an axis,
    Euler XYZ angles, scale and shear (rounded); None when ``m`` is not an invertible affine."""
    try:
        d = fm.decompose(m)
    except ValueError:
        return None
    angle, axis = d.axis_angle()
    if angle > 180.0:  # the same rotation, read the short way round
        angle, axis = 360.0 - angle, -axis
    return {
        "translation": _rounded(d.translation),
        "rotation": f"{angle:.3f} deg about {_rounded(axis)}" if abs(angle) >= 5e-4 else "none (0 deg)",
        "euler XYZ": _rounded(d.euler("XYZ"), 3),
        "scale": _rounded(d.scale),
        "shear": _rounded(d.shear),
    }


def gl_calls(node) -> list[tuple[str, np.ndarray]]:
    """The GL calls (text, matrix) whose product is ``node``'s local matrix."""
    kind = getattr(node, "kind", "")
    if kind == "transform" and node.mode == "components":
        calls = []
        for letter in node.order:
            if letter == "T" and node.translation != (0.0, 0.0, 0.0):
                x, y, z = node.translation
                calls.append((f"glTranslatef({x:g}, {y:g}, {z:g})", fm.translate(x, y, z)))
            elif letter == "S" and node.scale != (1.0, 1.0, 1.0):
                x, y, z = node.scale
                calls.append((f"glScalef({x:g}, {y:g}, {z:g})", fm.scale(x, y, z)))
            elif letter == "H" and node.shear != (0.0, 0.0, 0.0):
                xy, xz, yz = node.shear
                calls.append(
                    (f"glMultMatrixf(shear xy={xy:g} xz={xz:g} yz={yz:g})", fm.shear(xy=xy, xz=xz, yz=yz))
                )
            elif letter == "R":
                ang = dict(zip("XYZ", node.rotation, strict=True))
                # R = R_last ... R_first: as calls, the last-applied axis comes first
                for axis in reversed(node.rotation_order):
                    if ang[axis] != 0.0:
                        ax = _AXES[axis]
                        calls.append(
                            (f"glRotatef({ang[axis]:g}, {ax[0]}, {ax[1]}, {ax[2]})", fm.rotate(ang[axis], ax))
                        )
        return calls
    if callable(getattr(node, "gl_calls", None)):  # animation nodes say what they are now
        return node.gl_calls()
    if hasattr(node, "_slot"):
        return [("glMultMatrixf(M)", node.local_matrix)]
    return []


def _example_3b_c() -> np.ndarray:
    return fm.translate(*_P3B) @ fm.rotate(45, 0, 1, 0) @ fm.translate(*(-np.asarray(_P3B)))


def course_note(matrices) -> list[str]:
    """Lines on Example 3b's matrix C if one of ``matrices`` is it (T(P) R_y(45) T(-P) with
    P = (1.5, 2.5, 3.5)): the course's printed C, the correct C and why they differ."""
    c = _example_3b_c()
    if not any(np.allclose(m, c, atol=1e-9) for m in matrices):
        return []
    printed = np.asarray(COURSE_3B_PRINTED).reshape(4, 4).T  # back to math order
    p = np.append(_P3B, 1.0)
    moved = printed @ p
    cm = glcalls.column_major(c)
    rp = c[:3, :3] @ np.asarray(_P3B)
    return [
        "Course note (Example 3b): C = T(P) R(45, y) T(-P), P = (1.5, 2.5, 3.5)",
        "  the course prints C (glGetFloatv order, one column a line):",
        *("    " + " ".join(f"{x:5.2f}" for x in COURSE_3B_PRINTED[i:i + 4]) for i in range(0, 16, 4)),
        "  the correct C, in the same order:",
        *("    " + " ".join(f"{x:7.4f}" for x in cm[i:i + 4]) for i in range(0, 16, 4)),
        "  Why they differ: the rotation part agrees (the print is transposed, as glGetFloatv "
        "returns it, so its last line is the translation).  The translation must be P - R P = "
        f"({_P3B[0]:g} - {rp[0]:.4f}, 0, {_P3B[2]:g} - {rp[2]:.4f}) = "
        f"({c[0, 3]:.4f}, 0, {c[2, 3]:.4f}), so that the fixed point P stays put; the printed "
        f"C moves P to ({moved[0]:.2f}, {moved[1]:.2f}, {moved[2]:.2f}).  No order of the "
        "listing's factors (T(P) R T(-P) or T(-P) R T(P), transposed or not) gives "
        "(-2.74, 0, -7.21): the print does not come from the listing's numbers.  The listing "
        "also writes glRotatef(0.0f, 45.0f, 0.0f, 1.0f), angle and axis swapped: as written it "
        "rotates by 0 degrees and OpenGL's C would be the identity; glRotatef(45, 0, 1, 0) is "
        "meant, and is what this scene does.",
    ]


def _claim(projection_calls, projection, mv) -> list[str]:
    """Compare GL's P E MV with the course's "post-multiplying the modelview is the same as
    pre-multiplying the projection", for the extra calls E after the camera's own projection."""
    calls = list(projection_calls)
    own = [i for i, c in enumerate(calls) if c.text.split("(")[0] in
           ("gluPerspective", "glOrtho", "glFrustum")]
    if not own or own[0] + 1 >= len(calls) or any(c.op == "load" for c in calls[own[0] + 1:]):
        return []
    base = glcalls.replay(calls[:own[0] + 1])
    e = glcalls.replay(calls[own[0] + 1:])
    gl_clip = np.asarray(projection) @ mv
    post_mv = base @ (mv @ e)  # the course's "post-multiplying the modelview"
    pre_p = (e @ base) @ mv  # "pre-multiplying the projection"
    def d(a):
        return float(np.abs(a - gl_clip).max())

    ext = "; ".join(c.text for c in calls[own[0] + 1:])
    return [
        f"Extra projection calls E = {ext}: GL draws with P E MV (P = the camera's own projection)",
        "  pre-multiplying the modelview, P (E MV): the same product regrouped, so the same picture",
        f"  post-multiplying the modelview, P (MV E): max difference {d(post_mv):.3g}",
        f"  pre-multiplying the projection, (E P) MV: max difference {d(pre_p):.3g}",
        "  so a call after the projection's own post-multiplies the projection, which is "
        "pre-multiplying the modelview (the course's sentence has the two the other way round)",
    ]


def ctm_report(scene, path, view, projection, viewport=(640, 480), vertex_index: int | None = 0,
               projection_calls=None) -> CtmReport:
    """The report for the node at the end of ``path`` (a tuple of nodes from the root);
    ``projection_calls`` (``glcalls.Call`` objects) are the camera's, if known."""
    view = np.asarray(view, dtype=np.float64)
    stack = fm.MatrixStack()
    stack.matrix_mode(fm.PROJECTION)
    stack.load(projection)
    stack.matrix_mode(fm.MODELVIEW)
    stack.load(view)
    explicit = view.copy()
    composed = np.eye(4)
    levels = [Level("view", "camera", ["gluLookAt(...)  (the viewing transform)"], view, view.copy())]
    for node in path:
        calls = gl_calls(node)
        if not hasattr(node, "_slot"):
            continue
        stack.push()
        for _text, m in calls:
            stack.mult(m)
        explicit = explicit @ node.local_matrix
        composed = composed @ node.local_matrix
        levels.append(
            Level(
                node.name,
                node.kind,
                ["glPushMatrix()"] + [c for c, _ in calls],
                node.local_matrix,
                stack.top().copy(),
            )
        )
    mv = explicit
    replayed = stack.top().copy()
    det = float(np.linalg.det(mv))
    inv = fm.invert(mv) if fm.is_invertible(mv) else None
    node = path[-1]
    local = np.array(node.local_matrix) if hasattr(node, "_slot") else np.eye(4)
    p_obj = np.array([0.0, 0.0, 0.0, 1.0])
    vi = None
    if getattr(node, "kind", "") == "geometry" and vertex_index is not None and node.mesh.vertex_count:
        vi = int(np.clip(vertex_index, 0, node.mesh.vertex_count - 1))
        p_obj = np.append(node.mesh.positions[vi].astype(np.float64), 1.0)
    world = fm.invert(view) @ mv @ p_obj
    eye = mv @ p_obj
    clip = np.asarray(projection, dtype=np.float64) @ eye
    walk = [("object", p_obj), ("world", world), ("eye", eye), ("clip", clip)]
    if abs(clip[3]) > 1e-300:
        ndc = clip[:3] / clip[3]
        w, h = viewport
        win = np.array([(ndc[0] + 1) * w / 2, (ndc[1] + 1) * h / 2, (ndc[2] + 1) / 2])
        walk += [("NDC", ndc), ("window", win)]
    pcalls = list(projection_calls or [])
    p_agree = None
    if pcalls:
        p_agree = float(np.abs(glcalls.replay(pcalls) - np.asarray(projection)).max())
    return CtmReport(
        node.name,
        np.asarray(projection, dtype=np.float64),
        view,
        mv,
        levels,
        replayed,
        float(np.abs(replayed - mv).max()),
        det,
        inv,
        decomposition_of(mv),
        vi,
        walk,
        local=local,
        local_calls=[c for c, _ in gl_calls(node)],
        local_decomposition=decomposition_of(local),
        composed=composed,
        composed_decomposition=decomposition_of(composed),
        projection_calls=[c.text for c in pcalls],
        projection_agreement=p_agree,
        claim=_claim(pcalls, projection, mv) if pcalls else [],
        note=course_note([lv.local for lv in levels[1:]] + [lv_c for lv_c in _running_models(levels)]),
    )


def _running_models(levels) -> list[np.ndarray]:
    """The composed model matrix after each level (no view): 3c's three calls compose 3b's C."""
    out, m = [], np.eye(4)
    for lv in levels[1:]:
        m = m @ lv.local
        out.append(m)
    return out
