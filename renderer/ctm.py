"""What the F1 inspector shows: the current transformation matrix at a node, and how it is built.

``ctm_report`` follows one path from the root to a node as the course's programs do: start
with the view (``gluLookAt``) on the modelview stack, and for each node with a local matrix
``glPushMatrix`` and multiply it in, written as the GL calls that make it (a components
Transform as ``glTranslatef``/``glRotatef``/``glScalef`` in its order).  It replays those calls
on a ``MatrixStack`` and compares the result with the explicit product of the local matrices
(the course's ``isRawMatrixMode`` check), and walks one vertex through the pipeline:
object -> world -> eye -> clip -> NDC -> window.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import math as fm

__all__ = ["CtmReport", "ctm_report", "gl_calls", "format_matrix"]

_AXES = {"X": (1, 0, 0), "Y": (0, 1, 0), "Z": (0, 0, 1)}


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
    decomposition: dict | None
    vertex_index: int | None
    walk: list[tuple[str, np.ndarray]] = field(default_factory=list)

    def text(self) -> str:
        out = [
            f"CTM at {self.node_name}",
            "",
            "GL_PROJECTION_MATRIX",
            format_matrix(self.projection),
            "",
            "GL_MODELVIEW_MATRIX",
            format_matrix(self.modelview),
            "",
            "Matrix stack from the root:",
        ]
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
        if self.decomposition:
            d = self.decomposition
            out.append("decomposition M = T R H S: " + ", ".join(f"{k} {v}" for k, v in d.items()))
        if self.walk:
            label = f"vertex {self.vertex_index}" if self.vertex_index is not None else "the origin"
            out += ["", f"Vertex walk ({label}):"]
            out += [
                f"  {name:<7} {np.array2string(v, precision=4, suppress_small=True)}" for name, v in self.walk
            ]
        return "\n".join(out)


def format_matrix(m, indent: str = "  ") -> str:
    return "\n".join(indent + " ".join(f"{v:10.4f}" for v in row) for row in np.asarray(m))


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
    if hasattr(node, "_slot"):
        return [("glMultMatrixf(M)", node.local_matrix)]
    return []


def ctm_report(scene, path, view, projection, viewport=(640, 480), vertex_index: int | None = 0) -> CtmReport:
    """The report for the node at the end of ``path`` (a tuple of nodes from the root)."""
    view = np.asarray(view, dtype=np.float64)
    stack = fm.MatrixStack()
    stack.matrix_mode(fm.PROJECTION)
    stack.load(projection)
    stack.matrix_mode(fm.MODELVIEW)
    stack.load(view)
    explicit = view.copy()
    levels = [Level("view", "camera", ["gluLookAt(...)  (the viewing transform)"], view, view.copy())]
    for node in path:
        calls = gl_calls(node)
        if not hasattr(node, "_slot"):
            continue
        stack.push()
        for _text, m in calls:
            stack.mult(m)
        explicit = explicit @ node.local_matrix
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
    try:
        d = fm.decompose(mv)
        angle, axis = d.axis_angle()
        decomposition = {
            "translation": np.round(d.translation, 4).tolist(),
            "rotation": f"{angle:.3f} deg about {np.round(axis, 4).tolist()}",
            "euler XYZ": np.round(d.euler("XYZ"), 3).tolist(),
            "scale": np.round(d.scale, 4).tolist(),
            "shear": np.round(d.shear, 4).tolist(),
        }
    except ValueError:
        decomposition = None
    node = path[-1]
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
        decomposition,
        vi,
        walk,
    )
