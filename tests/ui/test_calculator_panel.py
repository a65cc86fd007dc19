"""Issue 11 item 8: the vector and frame calculator dock, driven as a user drives it: operands
from the selected node, typed numbers, buttons, the singular-matrix refusal, the change of
frame, the camera's UVN frame following the view, and the dock fitting small screens."""

import os

import numpy as np
import pytest
from clicks import drag, select_in_tree
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import QAbstractSpinBox, QComboBox, QPushButton, QWidget

from renderer import math as fm
from renderer.scene import Transform

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")






def _pick(button, label):
    """Choose ``label`` in a "from selection" button's menu."""
    act = next(a for a in button.menu().actions() if a.text() == label)
    act.trigger()


def _row(text):
    """The numbers of the first ``[x y z w]^T`` in ``text``."""
    first = text.splitlines()[0]
    return [float(x) for x in first[first.index("[") + 1:first.index("]^T")].split()]


def _type(qtbot, spin, text):
    spin.setFocus()
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), text)
    qtbot.keyClick(spin.lineEdit(), Qt.Key_Return)


def _type_vec(qtbot, edit, values):
    for sp, v in zip(edit.spins, values, strict=True):
        _type(qtbot, sp, str(v))


@pytest.fixture()
def calc(qtbot, win):
    win.actions["calculator"].trigger()  # View > Vector and frame calculator
    qtbot.waitUntil(lambda: win.calculator.isVisible())
    return win.calculator


def test_view_menu_opens_the_dock(qtbot, win):
    assert not win.calculator_dock.isVisible()
    win.actions["camera_frame"].trigger()
    assert win.calculator_dock.isVisible()
    assert win.calculator.tabText(win.calculator.currentIndex()) == "Camera frame"
    assert win.calculator_dock in win.docks  # so View > Panels lists it
    win.calculator_dock.toggleViewAction().trigger()
    assert not win.calculator_dock.isVisible()


def test_fill_from_selection_and_compute(qtbot, win, calc):
    win.selection.clear()
    _pick(calc.pickers["a"], "world position")
    assert calc.outputs["vectors"].error.isVisible()
    assert "nothing is selected" in calc.outputs["vectors"].error.text()
    assert calc.vec["a"].value() == (0.0, 0.0, 0.0)
    spun = Transform(name="Spun", translation=(1, 2, 3), rotation=(0, 0, 90))
    win.doc.add_node(win.doc.scene.root, spun)
    select_in_tree(qtbot, win, spun)
    world = win.doc.scene.world_matrix(spun)
    _pick(calc.pickers["a"], "world position")
    assert np.allclose(calc.vec["a"].value(), (1, 2, 3))
    assert not calc.outputs["vectors"].error.isVisible()  # the refusal went with the next fill
    assert [s.text() for s in calc.vec["a"].spins] == ["1", "2", "3"]
    _pick(calc.pickers["b"], "world x axis")  # rotated 90 degrees about z: world +y
    assert np.allclose(calc.vec["b"].value(), world[:3, 0]) and np.allclose(world[:3, 0], (0, 1, 0))
    qtbot.mouseClick(calc.buttons["cross"], Qt.LeftButton)
    out = calc.outputs["vectors"]
    assert not out.error.isVisible()
    want = np.cross((1, 2, 3), world[:3, 0])
    lines = out.text.splitlines()
    assert lines[0] == "a x b ="
    assert [float(line.strip("[] ")) for line in lines[1:4]] == pytest.approx(want.tolist(), abs=1e-12)
    _type_vec(qtbot, calc.vec["b"], (4, -5, 6))  # typed operands
    assert calc.vec["b"].value() == (4.0, -5.0, 6.0)
    qtbot.mouseClick(calc.buttons["dot"], Qt.LeftButton)
    assert out.text.splitlines()[1].strip() == "12"  # 4 - 10 + 18
    qtbot.mouseClick(calc.buttons["angle"], Qt.LeftButton)
    a, b = np.array([1, 2, 3.0]), np.array([4, -5, 6.0])
    deg = np.degrees(np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b)))
    assert float(out.text.splitlines()[1]) == pytest.approx(deg, rel=1e-3)  # 4 digits or more shown
    qtbot.mouseClick(out.copy, Qt.LeftButton)
    copied = QGuiApplication.clipboard().text().splitlines()
    assert float(copied[1]) == pytest.approx(deg, rel=1e-9)  # 10 digits copied
    assert copied[0] == "angle(a, b) =" and copied[2:] == out.text.splitlines()[2:]


def test_matrices_inverse_and_singular_refusal(qtbot, win, calc):
    calc.setCurrentIndex(1)
    node = next(n for n in win.doc.scene.nodes if type(n) is Transform)
    select_in_tree(qtbot, win, node)
    _pick(calc.pickers["A"], "world matrix")
    world = np.array(win.doc.scene.world_matrix(node))
    assert np.allclose(calc.mat["A"].value(), world)
    qtbot.mouseClick(calc.buttons["inverse"], Qt.LeftButton)
    out = calc.outputs["matrices"]
    rows = [[float(x) for x in line.strip(" []").split()] for line in out.text.splitlines()[1:5]]
    assert np.allclose(rows, np.linalg.inv(world))
    before = out.text
    _type(qtbot, calc.mat["A"].cells[2][2], "0")  # flatten z: singular
    qtbot.mouseClick(calc.buttons["inverse"], Qt.LeftButton)
    assert out.error.isVisible() and "singular" in out.error.text() and "\n" not in out.error.text()
    assert out.text == before  # the last result stays
    qtbot.mouseClick(calc.buttons["determinant"], Qt.LeftButton)
    assert out.text.splitlines()[1].strip() == "0" and not out.error.isVisible()
    _type_vec(qtbot, calc.vec["p"], (1, 2, 3))  # Example 3a: T(3, 4, 5) P = (4, 6, 8, 1)
    calc.mat["A"].set_value(fm.translate(3, 4, 5).tolist())
    qtbot.mouseClick(calc.buttons["transform"], Qt.LeftButton)
    assert [float(line.strip(" []")) for line in out.text.splitlines()[1:5]] == [4, 6, 8, 1]


def test_change_of_frame_from_the_selected_node(qtbot, win, calc):
    calc.setCurrentIndex(2)
    spun = Transform(name="Spun", translation=(1, 2, 3), rotation=(0, 0, 90))
    win.doc.add_node(win.doc.scene.root, spun)
    select_in_tree(qtbot, win, spun)
    qtbot.mouseClick(calc.pickers["first"], Qt.LeftButton)  # the first frame's: the node's world frame
    first = calc.frame("first")
    assert np.allclose(first, win.doc.scene.world_matrix(spun))
    _type_vec(qtbot, calc.coords, (1, 0, 0))  # world (1, 0, 0) in the node's frame
    assert calc.coords_label.text() == "b"
    calc.direction.setCurrentIndex(1)  # first -> second: b = (M^T)^-1 a, second = world
    assert calc.coords_label.text() == "a"
    qtbot.mouseClick(calc.buttons["change_frame"], Qt.LeftButton)
    got = _row(calc.outputs["frames"].text)
    assert got == pytest.approx([1 + 0, 2 + 1, 3, 1])  # node x axis is world +y
    calc.coords_kind.setCurrentIndex(1)  # as a vector the origin does not count
    qtbot.mouseClick(calc.buttons["change_frame"], Qt.LeftButton)
    got = _row(calc.outputs["frames"].text)
    assert got == pytest.approx([0, 1, 0, 0], abs=1e-12)
    assert np.allclose(calc.frames["first"][2].value(), (-1, 0, 0))
    _type(qtbot, calc.frames["first"][2].spins[0], "0")  # v2 = 0: the axes are dependent
    qtbot.mouseClick(calc.buttons["change_frame"], Qt.LeftButton)
    err = calc.outputs["frames"].error
    assert err.isVisible() and "not independent" in err.text()


def test_camera_frame_follows_the_camera(qtbot, win, calc):
    win.actions["camera_frame"].trigger()
    cam_view = calc.camera
    qtbot.waitUntil(lambda: cam_view.frame is not None)
    vp = win.viewport
    view0 = vp.view_projection()[0]
    assert "scene camera 'Camera'" in cam_view.which.text()
    assert np.allclose(cam_view.frame.T_view, view0) and cam_view.frame.difference < 1e-9
    assert "R T vs the view drawn: equal" in cam_view.out.text
    first = cam_view.frame
    c = vp.rect().center()
    drag(qtbot, vp, c, c + QPoint(80, 30))  # orbit: the free camera, moved
    qtbot.waitUntil(lambda: cam_view.frame is not first and not np.allclose(cam_view.frame.T_view, view0))
    qtbot.waitUntil(lambda: np.allclose(cam_view.frame.T_view, vp.view_projection()[0]))
    f = cam_view.frame
    assert "free view camera" in cam_view.which.text()
    assert np.allclose(f.look_at, fm.look_at(vp.camera.eye, vp.camera.target, f.up))
    assert np.allclose(f.eye, vp.camera.eye) and np.allclose(f.T[:3, 3], -vp.camera.eye)
    assert np.allclose(np.vstack([f.u, f.v, f.n]), f.R[:3, :3])
    assert "DIFFER" not in cam_view.out.text


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700), "narrowest"])
def test_every_tab_fits_without_horizontal_scrolling(qtbot, win, calc, size):
    if size == "narrowest":  # the dock dragged as narrow as it goes
        win.resize(1024, 700)
        win.resizeDocks([win.calculator_dock], [60], Qt.Horizontal)
    else:
        win.resize(*size)
    qtbot.wait(50)
    calc.mat["A"].set_value((fm.rotate(33, 1, 2, 3) @ fm.translate(-12.5, 3, 7)).tolist())
    qtbot.mouseClick(calc.buttons["inverse"], Qt.LeftButton)  # a matrix of long numbers
    for i in range(calc.count()):
        calc.setCurrentIndex(i)
        qtbot.wait(30)
        sa = calc.currentWidget()
        assert sa.horizontalScrollBar().maximum() == 0, calc.tabText(i)
        vw = sa.viewport().width()
        for w in sa.widget().findChildren(QWidget):
            if not isinstance(w, QAbstractSpinBox | QComboBox | QPushButton):
                continue
            if not w.isVisibleTo(sa.widget()):
                continue
            left = w.mapTo(sa.viewport(), w.rect().topLeft()).x()
            right = w.mapTo(sa.viewport(), w.rect().topRight()).x()
            assert 0 <= left and right < vw, f"{calc.tabText(i)}: {type(w).__name__} {left}..{right} of {vw}"
        assert calc.tabBar().tabRect(calc.count() - 1).right() <= calc.tabBar().width()
    box = calc.outputs["matrices"]
    rows = [line for line in box.text.splitlines() if line.lstrip().startswith("[")]
    assert len(rows) == 4 and box.digits >= 3  # the matrix rows are not wrapped: they fit a line
    assert max(len(r) for r in rows) <= box.columns()
    wide = calc.outputs["matrices"].full.splitlines()[1:5]
    assert np.allclose([[float(x) for x in r.strip(" []").split()] for r in wide],
                       np.linalg.inv(fm.rotate(33, 1, 2, 3) @ fm.translate(-12.5, 3, 7)), rtol=1e-9)


def test_a_shared_node_gives_the_selected_paths_world_position(qtbot, win, calc):
    doc = win.doc
    left = Transform(name="Left", translation=(-4, 0, 0))
    right = Transform(name="Right", translation=(5, 1, 0))
    shared = Transform(name="Shared", translation=(0, 2, 0))
    for t in (left, right):
        doc.add_node(doc.scene.root, t)
    doc.add_node(left, shared)
    doc.instance_node(shared, right)
    paths = [tuple(n.id for n in p) for p in doc.scene.paths(shared)]
    assert len(paths) == 2
    for path in paths:
        win.selection.set([path])
        _pick(calc.pickers["a"], "world position")
        want = (5, 3, 0) if right.id in path else (-4, 2, 0)
        assert np.allclose(calc.vec["a"].value(), want)


@pytest.mark.parametrize("pose", [False, True])
def test_camera_frame_of_a_parented_scene_camera(qtbot, win, calc, pose):
    from renderer.scene import Camera

    doc = win.doc
    rig = Transform(name="Rig", translation=(1, 2, 3), rotation=(0, 40, 0))
    cam = Camera("Parented", eye=(0, 1, 6), center=(0.5, 0, 0), up=(0, 1, 0))
    if pose:  # a pose matrix instead of gluLookAt's arguments
        cam = Camera("Posed", pose=fm.translate(0, 1, 6) @ fm.rotate(-20, 1, 0, 0))
    doc.add_node(doc.scene.root, rig)
    doc.add_node(rig, cam)
    doc.set_active_camera(cam)
    win.actions["camera_frame"].trigger()
    qtbot.waitUntil(lambda: win.viewport.look_through is cam)
    qtbot.waitUntil(lambda: cam.name in calc.camera.which.text())
    f = calc.camera.frame
    view = fm.invert(doc.scene.world_matrix(cam))
    assert np.allclose(f.T_view, view, atol=1e-9) and f.difference < 1e-9
    assert ("pose matrix" in calc.camera.which.text()) is pose
    if not pose:  # the eye and centre carried into the world by the rig
        rig_m = doc.scene.world_matrix(rig)
        assert np.allclose(f.eye, fm.transform_point(rig_m, (0, 1, 6)))
        assert np.allclose(f.center, fm.transform_point(rig_m, (0.5, 0, 0)))
    assert "R T vs the view drawn: equal" in calc.camera.out.text
