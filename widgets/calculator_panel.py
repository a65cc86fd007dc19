"""The vector and frame calculator (course 1.4): the course's Vec3/Matrix operations on operands
typed in or taken from the selection, the change of frame, and the active camera's UVN frame.

Four tabs, each a vertical-only scroll area so that a narrow dock never scrolls sideways:

* Vectors: ``a`` and ``b``; dot, cross, length, normalise, angle, sum, difference.
* Matrices: ``A``, ``B`` and ``p``; ``A B``, ``B A``, inverse, transpose, determinant, ``A p``.
* Frames: two frames ``(P0, v1, v2, v3)`` and ``(Q0, u1, u2, u3)`` and a representation to
  carry from one to the other (``a = M^T b``, course 1.36 to 1.40).
* Camera frame: ``u``, ``v``, ``n`` and ``T_view = R T`` of the camera the viewport draws
  with (``widgets.camera_frame``), following it as it moves.

Every operand row has a "from selection" menu: the selected node's world position or its world
x/y/z axis for a vector, its world or local matrix for a matrix, its world frame for a frame
(the selected *path*: a shared node has one world matrix per path).  The arithmetic is
``renderer.math.calc`` and ``renderer.math.frames``; results print with the course's
conventions (column vectors, ``p' = M p``), selectable, and "Copy" puts them on the clipboard.
A refused operation (a zero vector normalised, a singular matrix inverted, dependent axes)
says why in one red line and leaves the last result as it was.  Nothing here edits the document.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import (
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QMenu,
    QPushButton,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from renderer.math import calc
from renderer.math.frames import change_of_frame, frame_matrix

from .camera_frame import CameraFrameView
from .controls import MatrixEdit, VecEdit
from .inputs import Combo
from .ranges import UiRange
from .result_box import ResultBox, scrolling

__all__ = ["CalculatorPanel"]

#: operand fields: any finite value can be typed; steps proportional to the value, at least 0.1
OPERAND = UiRange(-1e6, 1e6, 4, None, base=0.1)


def _button(text: str, tip: str, slot) -> QPushButton:
    b = QPushButton(text)
    b.setToolTip(tip)
    b.clicked.connect(lambda _=False: slot())
    return b


def _grid(buttons, columns: int = 3) -> QGridLayout:
    g = QGridLayout()
    g.setSpacing(4)
    for i, b in enumerate(buttons):
        g.addWidget(b, i // columns, i % columns)
    return g


class CalculatorPanel(QTabWidget):
    """The calculator dock's contents.

    Parameters
    ----------
    viewport : widgets.viewport.Viewport
        Where the scene (for "from selection") and the camera (for the UVN frame) come from.
    selection : widgets.selection.Selection
        Whose current path "from selection" reads.
    """

    def __init__(self, viewport, selection, parent=None):
        super().__init__(parent)
        self.vp, self.selection = viewport, selection
        self.vec: dict[str, VecEdit] = {}
        self.mat: dict[str, MatrixEdit] = {}
        self.buttons: dict[str, QPushButton] = {}
        self.pickers: dict[str, QPushButton] = {}  # operand name: its "from selection" button
        self.outputs: dict[str, ResultBox] = {}
        self.last = None  # the last Result (its value can become an operand)
        self.addTab(scrolling(self._vectors_tab()), "Vectors")
        self.addTab(scrolling(self._matrices_tab()), "Matrices")
        self.addTab(scrolling(self._frames_tab()), "Frames")
        self.camera = CameraFrameView(viewport)
        self.addTab(scrolling(self.camera), "Camera frame")
        self.currentChanged.connect(lambda _i: self.camera.refresh())

    # the selected node ------------------------------------------------------------------------
    def selected_world(self):
        """``(name, world matrix, local matrix or None)`` of the selected path; ValueError if none."""
        scene, path = self.vp.scene, self.selection.current
        if scene is None or not path:
            raise ValueError("nothing is selected: select a node in the scene tree or the viewport")
        try:
            node = scene.find(path[-1])
        except ValueError:
            raise ValueError("the selected node is no longer in the scene") from None
        paths = [tuple(n.id for n in p) for p in scene.paths(node)]
        index = paths.index(tuple(path)) if tuple(path) in paths else 0
        with np.errstate(all="ignore"):
            world = np.array(scene.world_matrix(node, index))
        if not np.all(np.isfinite(world)):
            raise ValueError(f"{node.name!r}: its world matrix is not finite")
        local = np.array(node.local_matrix) if hasattr(node, "local_matrix") else None
        return node.name, world, local

    def _fill(self, out: ResultBox, fn) -> None:
        try:
            fn()
        except ValueError as exc:
            out.refuse(str(exc))
        else:
            out.clear_refusal()

    def fill_vector(self, name: str, what: str) -> None:
        """Operand vector ``name`` from the selection: ``what`` is position, x, y or z (axis)."""
        def go():
            node, world, _ = self.selected_world()
            col = {"position": 3, "x": 0, "y": 1, "z": 2}[what]
            self.vec[name].set_value(tuple(world[:3, col].tolist()))
            self.vec[name].setToolTip(f"{node}: world {what if what == 'position' else what + ' axis'}")

        self._fill(self.outputs["vectors" if name in "ab" else "matrices"], go)

    def fill_matrix(self, name: str, what: str) -> None:
        """Operand matrix ``name`` from the selection (``what``: world, local) or identity."""
        def go():
            if what == "identity":
                m = np.eye(4)
            else:
                node, world, local = self.selected_world()
                if what == "local" and local is None:
                    raise ValueError(f"{node!r} has no matrix of its own: its local matrix is I")
                m = world if what == "world" else local
            self.mat[name].set_value(m.tolist())

        self._fill(self.outputs["matrices"], go)

    def _from_selection(self, choices, slot) -> QPushButton:
        b = QPushButton("from selection")
        b.setToolTip("fill from the selected node (the path selected in the tree or the viewport)")
        menu = QMenu(b)
        for key, label in choices:
            menu.addAction(label, lambda k=key: slot(k))
        b.setMenu(menu)
        return b

    def _vec_row(self, grid, row, name, label=None):
        self.vec[name] = VecEdit(3, rng=OPERAND)
        grid.addWidget(QLabel(label or name), row, 0)
        grid.addWidget(self.vec[name], row, 1)
        pick = self._from_selection(
            [("position", "world position"), ("x", "world x axis"), ("y", "world y axis"),
             ("z", "world z axis")], lambda k, n=name: self.fill_vector(n, k))
        grid.addWidget(pick, row + 1, 1)
        self.pickers[name] = pick

    # tabs -------------------------------------------------------------------------------------
    def _compute(self, out: str, fn) -> None:
        box = self.outputs[out]
        try:
            r = fn()
        except ValueError as exc:
            box.refuse(str(exc))
            return
        self.last = r
        box.show_result(r)

    def _vectors_tab(self) -> QWidget:
        w = QWidget()
        lay = QVBoxLayout(w)
        grid = QGridLayout()
        self._vec_row(grid, 0, "a")
        self._vec_row(grid, 2, "b")
        grid.setColumnStretch(1, 1)
        lay.addLayout(grid)
        a, b = (lambda: self.vec["a"].value()), (lambda: self.vec["b"].value())
        ops = [("dot", "a · b", "dot product (1.22)", lambda: calc.dot(a(), b())),
               ("cross", "a × b", "cross product (1.25)", lambda: calc.cross(a(), b())),
               ("angle", "angle", "angle between a and b in degrees (1.24)", lambda: calc.angle(a(), b())),
               ("length_a", "|a|", "length of a (1.20)", lambda: calc.length(a(), "a")),
               ("length_b", "|b|", "length of b (1.20)", lambda: calc.length(b(), "b")),
               ("add", "a + b", "sum", lambda: calc.add(a(), b())),
               ("normalise_a", "a / |a|", "a normalised (1.21)", lambda: calc.normalise(a(), "a")),
               ("normalise_b", "b / |b|", "b normalised (1.21)", lambda: calc.normalise(b(), "b")),
               ("subtract", "a − b", "difference (from point b to point a)", lambda: calc.subtract(a(), b()))]
        self.outputs["vectors"] = ResultBox()
        lay.addLayout(_grid(self._op_buttons("vectors", ops)))
        chain = [_button(f"result → {n}", f"the last vector result as {n}", lambda n=n: self.use_result(n))
                 for n in "ab"]
        lay.addLayout(_grid(chain, 2))
        lay.addWidget(self.outputs["vectors"], 1)
        return w

    def _op_buttons(self, out, ops):
        made = []
        for key, text, tip, fn in ops:
            self.buttons[key] = _button(text, tip, lambda fn=fn, out=out: self._compute(out, fn))
            made.append(self.buttons[key])
        return made

    def use_result(self, name: str) -> None:
        """The last result's value as operand ``name`` (a vector's x, y, z; a 4x4 matrix)."""
        out = self.outputs["vectors" if name in "ab" else "matrices"]
        v = None if self.last is None else np.asarray(self.last.value, dtype=np.float64)
        if name in self.vec and v is not None and v.shape in ((3,), (4,)):
            self.vec[name].set_value(tuple(v[:3].tolist()))
        elif name in self.mat and v is not None and v.shape == (4, 4):
            self.mat[name].set_value(v.tolist())
        else:
            out.refuse(f"the last result is not a {'vector' if name in self.vec else '4x4 matrix'}")

    def _matrices_tab(self) -> QWidget:
        w = QWidget()
        lay = QVBoxLayout(w)
        for name in "AB":
            self.mat[name] = MatrixEdit()
            self.mat[name].set_value(np.eye(4).tolist())
            head = QHBoxLayout()
            head.addWidget(QLabel(f"<b>{name}</b>"))
            head.addStretch(1)
            self.pickers[name] = self._from_selection(
                [("world", "world matrix"), ("local", "local matrix"), ("identity", "identity")],
                lambda k, n=name: self.fill_matrix(n, k))
            head.addWidget(self.pickers[name])
            head.addWidget(_button("result", f"use the last matrix result as {name}",
                                   lambda n=name: self.use_result(n)))
            lay.addLayout(head)
            lay.addWidget(self.mat[name])
        grid = QGridLayout()
        self._vec_row(grid, 0, "p")
        self.p_kind = Combo(8)
        self.p_kind.addItems(["point (w = 1)", "vector (w = 0)"])
        grid.addWidget(self.p_kind, 1, 0)
        grid.setColumnStretch(1, 1)
        lay.addLayout(grid)
        ma, mb = (lambda: self.mat["A"].value()), (lambda: self.mat["B"].value())
        ops = [("product", "A B", "matrix product: B applies first (1.43)", lambda: calc.product(ma(), mb())),
               ("product_ba", "B A", "matrix product: A applies first",
                lambda: calc.product(mb(), ma(), "BA")),
               ("transform", "A p", "p' = A p (1.46)",
                lambda: calc.transform(ma(), self.vec["p"].value(), self.p_kind.currentIndex() == 0, "Ap")),
               ("inverse", "A⁻¹", "inverse (a singular A is refused)", lambda: calc.inverse(ma())),
               ("transpose", "Aᵀ", "transpose (1.44)", lambda: calc.transpose(ma())),
               ("determinant", "|A|", "determinant", lambda: calc.determinant(ma()))]
        self.outputs["matrices"] = ResultBox()
        lay.addLayout(_grid(self._op_buttons("matrices", ops)))
        lay.addWidget(self.outputs["matrices"], 1)
        return w

    def _frames_tab(self) -> QWidget:
        w = QWidget()
        lay = QVBoxLayout(w)
        self.outputs["frames"] = ResultBox(12)
        self.frames: dict[str, list[VecEdit]] = {}
        for key, title, names in (("first", "First frame", ("P0", "v1", "v2", "v3")),
                                  ("second", "Second frame", ("Q0", "u1", "u2", "u3"))):
            head = QHBoxLayout()
            head.addWidget(QLabel(f"<b>{title}</b>"))
            head.addStretch(1)
            head.addWidget(_button("world", "the world frame: origin 0, axes x, y, z",
                                   lambda k=key: self.set_frame(k, np.eye(4))))
            self.pickers[key] = _button("from selection", "the selected node's world frame (world matrix)",
                                        lambda k=key: self.fill_frame(k))
            head.addWidget(self.pickers[key])
            lay.addLayout(head)
            grid = QGridLayout()
            edits = []
            for i, n in enumerate(names):
                e = VecEdit(3, rng=OPERAND)
                grid.addWidget(QLabel(n), i, 0)
                grid.addWidget(e, i, 1)
                edits.append(e)
            grid.setColumnStretch(1, 1)
            lay.addLayout(grid)
            self.frames[key] = edits
            self.set_frame(key, np.eye(4))
        grid = QGridLayout()
        self.coords = VecEdit(3, rng=OPERAND)
        self.coords_label = QLabel("b")
        self.coords_label.setToolTip("the representation to carry over: b in the second frame, "
                                     "or a in the first")
        grid.addWidget(self.coords_label, 0, 0)
        grid.addWidget(self.coords, 0, 1)
        self.coords_kind = Combo(8)
        self.coords_kind.addItems(["point (4th = 1)", "vector (4th = 0)"])
        self.direction = Combo(10)
        self.direction.addItems(["second → first: a = Mᵀ b", "first → second: b = (Mᵀ)⁻¹ a"])
        self.direction.currentIndexChanged.connect(lambda i: self.coords_label.setText("ba"[i]))
        grid.addWidget(self.coords_kind, 1, 1)
        grid.addWidget(self.direction, 2, 1)
        grid.setColumnStretch(1, 1)
        lay.addLayout(grid)
        self.buttons["change_frame"] = _button("Change frame", "represent the coordinates in the other frame "
                                               "(course 1.36 to 1.40)", self.change_frame)
        lay.addWidget(self.buttons["change_frame"])
        lay.addWidget(self.outputs["frames"], 1)
        return w

    def set_frame(self, key: str, m) -> None:
        m = np.asarray(m, dtype=np.float64)
        for e, col in zip(self.frames[key], (3, 0, 1, 2), strict=True):
            e.set_value(tuple(m[:3, col].tolist()))

    def fill_frame(self, key: str) -> None:
        """Frame ``key`` (first, second) from the selected node's world matrix."""
        def go():
            _name, world, _ = self.selected_world()
            self.set_frame(key, world)

        self._fill(self.outputs["frames"], go)

    def frame(self, key: str) -> np.ndarray:
        origin, x, y, z = (e.value() for e in self.frames[key])
        return frame_matrix(origin, x, y, z, f"{key} frame")

    def change_frame(self) -> None:
        box = self.outputs["frames"]
        try:
            r = change_of_frame(self.frame("first"), self.frame("second"), self.coords.value(),
                                point=self.coords_kind.currentIndex() == 0,
                                forward=self.direction.currentIndex() == 0)
        except ValueError as exc:
            box.refuse(str(exc))
            return
        box.show_result(r)
