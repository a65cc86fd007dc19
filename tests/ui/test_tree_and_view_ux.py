"""Issue 8, tree and view UX: each test drives the app as a person would and fails on the code
before its fix."""

import gc
import os

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, Qt
from PySide6.QtWidgets import QApplication

from renderer import math as fm

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _node(win, prefix):
    return next(n for n in win.doc.scene.nodes if n.name.startswith(prefix))


def _path(win, node, i=0):
    return tuple(n.id for n in win.doc.scene.paths(node)[i])


# 6: quitting a modified document with Discard -------------------------------------------------
def test_quit_with_discard_writes_nothing_to_stderr(qtbot, capfd):
    from app.mainwindow import MainWindow

    w = MainWindow()
    w.show()
    qtbot.waitExposed(w)
    w.add_primitive("cube")
    assert w.doc.modified
    asked = []
    w.ask_save_changes = lambda: asked.append(1) or "discard"
    doc = w.doc
    capfd.readouterr()
    w.actions["quit"].trigger()  # File > Quit
    assert asked and not w.isVisible()
    w.deleteLater()
    QApplication.sendPostedEvents(None, QEvent.DeferredDelete)
    del w
    gc.collect()
    doc.undo_stack.clear()  # what the stack does when it goes away at exit
    del doc
    gc.collect()
    QApplication.processEvents()
    assert capfd.readouterr().err == ""


# 17: F and Home fit the viewport's aspect ratio; Home frames only what is drawn -----------------
def _corners(box):
    lo, hi = np.asarray(box)
    return [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]


def _ndc(vp, points):
    view, proj = vp.view_projection()
    return np.array([fm.transform_point(proj @ view, p)[:2] for p in points])


@pytest.fixture()
def narrow(qtbot):
    """A 300 x 800 viewport on a wide scene: a row of cubes plus one hidden far away."""
    from renderer.scene import Geometry, Group, Scene, Transform
    from widgets.selection import Selection
    from widgets.viewport import Viewport

    root = Group("Root")
    scene = Scene(root)
    for i, x in enumerate((-6.0, 0.0, 6.0)):
        t = root.add_child(Transform(fm.translate(x, 0, 0), name=f"T{i}"))
        t.add_child(Geometry("cube", f"Cube {i}"))
    far = root.add_child(Transform(fm.translate(0, 0, -200), name="Far"))
    hidden = far.add_child(Geometry("cube", "Hidden"))
    hidden.visible = False
    sel = Selection()
    vp = Viewport(sel)
    qtbot.addWidget(vp)
    vp.resize(300, 800)
    vp.show()
    qtbot.waitExposed(vp)
    vp.set_scene(scene)
    vp.sel = sel
    return vp


@pytest.mark.parametrize("ortho", [False, True])
def test_home_fits_a_narrow_viewport_and_ignores_hidden_nodes(qtbot, narrow, ortho):
    vp = narrow
    if ortho:
        qtbot.keyClick(vp, Qt.Key_5)
        assert vp.camera.projection == "orthographic"
    qtbot.keyClick(vp, Qt.Key_1)  # front view: the row of cubes is horizontal on screen
    qtbot.keyClick(vp, Qt.Key_Home)
    visible = [n for n in vp.scene.nodes if n.name.startswith("Cube")]
    pts = [c for n in visible for c in _corners(vp.scene.bounds(n))]
    ndc = _ndc(vp, pts)
    assert np.all(np.abs(ndc) <= 1.0), ndc
    # the hidden cube 200 units away did not make the picture tiny
    assert np.abs(ndc[:, 0]).max() > 0.5


def test_f_frames_the_selection_in_a_narrow_viewport(qtbot, narrow):
    vp = narrow
    t1 = next(n for n in vp.scene.nodes if n.name == "T1")
    vp.sel.set([(vp.scene.root.id, t1.id)])
    qtbot.keyClick(vp, Qt.Key_1)
    qtbot.keyClick(vp, Qt.Key_F)
    ndc = _ndc(vp, _corners(vp.scene.bounds(t1)))
    assert np.all(np.abs(ndc) <= 1.0), ndc
    assert np.abs(ndc).max() > 0.4


# 19: the active camera's edits show at once; fly mode looks the right way; its hint goes -------
def _drag(qtbot, widget, start, end, steps=6, button=Qt.LeftButton, mods=Qt.NoModifier):
    qtbot.mousePress(widget, button, mods, start)
    for i in range(1, steps + 1):
        p = start + (end - start) * (i / steps)
        qtbot.mouseMove(widget, p)
    qtbot.mouseRelease(widget, button, mods, end)


def _select_in_tree(qtbot, win, node):
    idx = win.tree.index_of_path(_path(win, node))
    assert idx.isValid()
    view = win.tree.view
    view.scrollTo(idx)
    qtbot.mouseClick(view.viewport(), Qt.LeftButton, pos=view.visualRect(idx).center())


def test_editing_the_active_cameras_fovy_shows_at_once(qtbot, win, grab):
    vp = win.viewport
    cam = win.doc.scene.active_camera
    assert cam is not None and vp.look_through is cam
    c = vp.rect().center()
    _drag(qtbot, vp, c, c + QPoint(60, 0))  # orbit: the viewport leaves the scene camera
    assert vp.look_through is None
    _select_in_tree(qtbot, win, cam)
    from widgets.inspector import FieldsPanel

    panel = next(p for p in win.inspector.findChildren(FieldsPanel) if "fovy" in p.controls)
    fovy = panel.controls["fovy"].spin
    before = grab(win)
    fovy.selectAll()
    qtbot.keyClicks(fovy, "25")
    qtbot.keyClick(fovy, Qt.Key_Return)
    assert cam.fovy == pytest.approx(25.0)
    assert vp.look_through is cam
    _view, proj = vp.view_projection()
    np.testing.assert_allclose(proj, cam.projection_matrix(vp.width() / vp.height()))
    assert np.abs(grab(win).astype(int) - before).sum() > 0


def test_fly_mode_drag_up_looks_up_and_esc_clears_its_hint(qtbot, win):
    vp = win.viewport
    vp.setFocus()
    qtbot.keyClick(vp, Qt.Key_F, Qt.ShiftModifier)
    assert vp.fly
    assert "Fly mode" in win.statusBar().currentMessage()
    look_y = -vp.camera._dir()[1]
    c = vp.rect().center()
    _drag(qtbot, vp, c, c - QPoint(0, 80))  # drag up
    assert -vp.camera._dir()[1] > look_y + 0.1  # looks further up
    qtbot.keyClick(vp, Qt.Key_Escape)
    assert not vp.fly
    assert win.statusBar().currentMessage() == ""


# 16: tree drags: plain moves (keeping the world transform), Ctrl instances, cycles say why -----
def _tree_drag(qtbot, win, node, onto, mods=Qt.NoModifier):
    """A real QDrag from ``node``'s row onto ``onto``'s row: the modifiers ride on the mouse
    events, which is where Qt's drag reads them from."""
    from PySide6.QtCore import QPointF, QTimer
    from PySide6.QtGui import QMouseEvent

    view = win.tree.view
    view.expandAll()
    vp = view.viewport()
    a = view.visualRect(win.tree.index_of_path(_path(win, node))).center()
    b = view.visualRect(win.tree.index_of_path(_path(win, onto))).center()

    def send(kind, pos, button, buttons):
        QApplication.sendEvent(vp, QMouseEvent(kind, QPointF(pos), QPointF(vp.mapToGlobal(pos)),
                                               button, buttons, mods))

    def finish():  # runs inside QDrag.exec's loop
        for i in range(1, 6):
            send(QEvent.MouseMove, a + (b - a) * (i / 5), Qt.NoButton, Qt.LeftButton)
            qtbot.wait(20)
        send(QEvent.MouseButtonRelease, b, Qt.LeftButton, Qt.NoButton)

    QTimer.singleShot(50, finish)
    send(QEvent.MouseButtonPress, a, Qt.LeftButton, Qt.LeftButton)
    for i in range(1, 8):  # past the start-drag distance: QDrag.exec blocks until the release
        send(QEvent.MouseMove, a + QPoint(0, 3 * i), Qt.NoButton, Qt.LeftButton)
    qtbot.wait(20)


def test_ctrl_drag_in_the_tree_instances(qtbot, win):
    sphere, dummy = _node(win, "Primitive(SPHERE, 1.0"), _node(win, "Dummy B")
    _tree_drag(qtbot, win, sphere, dummy, Qt.ControlModifier)
    assert {p.name for p in sphere.parents} == {"Root", "Dummy B"}
    assert win.doc.undo_stack.undoText().startswith("Instance")


def test_plain_drag_in_the_tree_moves_keeping_the_world_transform(qtbot, win):
    sphere, dummy = _node(win, "Primitive(SPHERE, 2.5, 20)"), _node(win, "Dummy A")
    world = win.doc.scene.world_matrix(sphere).copy()
    _tree_drag(qtbot, win, sphere, dummy)
    assert len(sphere.parents) == 1 and sphere.parents[0].name != "makeTranslate(2, 0, 0)"
    assert dummy.is_ancestor_of(sphere)
    np.testing.assert_allclose(win.doc.scene.world_matrix(sphere), world, atol=1e-12)


def test_a_drag_that_would_make_a_cycle_says_why(qtbot, win):
    t = _node(win, "makeTranslate(2, 0, 0)")
    child = t.children[0]
    _tree_drag(qtbot, win, t, child)
    assert win.doc.undo_stack.count() == 0
    assert "cycle" in win.statusBar().currentMessage()


# 21: the Name column refits; the shared mark is a glyph the font has; history names the node --
def test_name_column_refits_after_file_new_and_adding(qtbot, win):
    win.actions["new"].trigger()
    win.add_primitive("cube")
    win.add_primitive("sphere")
    view = win.tree.view
    qtbot.waitUntil(lambda: view.columnWidth(0) >= view.sizeHintForColumn(0), timeout=2000)
    idx = win.tree.index_of_path(win.selection.current)
    assert idx.isValid() and view.visualRect(idx).isValid()
    text = idx.data()
    fm_ = view.fontMetrics()
    # the whole name shows: indentation + check box + text fit in the column
    assert view.visualRect(idx).left() + fm_.horizontalAdvance(text) <= view.columnWidth(0)


def test_shared_mark_is_drawn_with_a_glyph_of_the_tree_font(qtbot, win):
    sphere, dummy = _node(win, "Primitive(SPHERE, 1.0"), _node(win, "Dummy B")
    win.doc.instance_node(sphere, dummy)
    text = win.tree.index_of_path(_path(win, sphere)).data()
    assert "2" in text and text != sphere.name
    fm_ = win.tree.view.fontMetrics()
    mark = text[len(sphere.name):].strip()
    assert all(fm_.inFontUcs4(ord(ch)) for ch in mark), mark


def test_history_lines_name_the_node(qtbot, win):
    sphere = _node(win, "Primitive(SPHERE, 1.0")
    idx = win.tree.index_of_path(_path(win, sphere))
    view = win.tree.view
    view.scrollTo(idx)
    opt_rect = view.visualRect(idx)
    # click the visibility check box (at the left of the name cell)
    style = view.style()
    from PySide6.QtWidgets import QStyle, QStyleOptionViewItem

    opt = QStyleOptionViewItem()
    opt.rect = opt_rect
    opt.features |= QStyleOptionViewItem.HasCheckIndicator
    box = style.subElementRect(QStyle.SE_ItemViewItemCheckIndicator, opt, view)
    qtbot.mouseClick(view.viewport(), Qt.LeftButton, pos=box.center())
    assert not sphere.visible
    assert win.doc.undo_stack.undoText() == f"Hide {sphere.name}"
    from PySide6.QtWidgets import QLineEdit

    view.setCurrentIndex(idx)
    qtbot.keyClick(view, Qt.Key_F2)  # rename in place
    editor = view.viewport().findChild(QLineEdit)
    editor.selectAll()
    qtbot.keyClicks(editor, "Ball")
    qtbot.keyClick(editor, Qt.Key_Return)  # the delegate commits on the next event-loop turn
    qtbot.waitUntil(lambda: sphere.name == "Ball", timeout=2000)
    assert win.doc.undo_stack.undoText() == f"Rename {'Primitive(SPHERE, 1.0, 36)'} to Ball"
    hist = win.history.model()
    lines = [hist.index(i, 0).data() for i in range(hist.rowCount())]
    assert f"Hide {'Primitive(SPHERE, 1.0, 36)'}" in lines


# 22: a new scene is lit; imports and duplicates are selected and visible; examples are named --
def test_file_new_has_a_camera_with_a_head_light_and_a_cube_is_lit(qtbot, win, grab):
    win.actions["new"].trigger()
    scene = win.doc.scene
    cam = scene.active_camera
    assert cam is not None and [c.kind for c in cam.children] == ["light"]
    assert not win.doc.modified
    win.add_primitive("cube")
    img = grab(win)
    h, w, _ = img.shape
    centre = img[h // 2 - 20: h // 2 + 20, w // 2 - 20: w // 2 + 20].astype(int)
    assert centre.sum(axis=2).mean() > 120  # lit grey, not black on black


def test_imported_mesh_is_selected_and_framed(qtbot, win, tmp_path):
    obj = tmp_path / "tetra.obj"
    # a small tetrahedron far from the origin: it is off screen unless the view frames it
    obj.write_text("v 40 40 40\nv 41 40 40\nv 40 41 40\nv 40 40 41\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    win.import_mesh(obj)
    qtbot.waitUntil(lambda: any(n.name == "tetra" for n in win.doc.scene.nodes), timeout=10000)
    node = _node(win, "tetra")
    assert win.selection.current[-1] == node.id
    ndc = _ndc(win.viewport, _corners(win.doc.scene.bounds(node)))
    assert np.all(np.abs(ndc) <= 1.0) and np.abs(ndc).max() > 0.3


@pytest.mark.parametrize("prefix", ["makeTranslate(2, 0, 0)", "Primitive(SPHERE, 1.0"])
def test_duplicate_selects_the_copy_beside_the_original_in_one_step(qtbot, win, prefix):
    node = _node(win, prefix)
    _select_in_tree(qtbot, win, node)
    count = win.doc.undo_stack.count()
    before = win.doc.scene.bounds(node).copy()
    win.actions["duplicate"].trigger()
    assert win.doc.undo_stack.count() == count + 1
    assert win.doc.undo_stack.undoText() == f"Duplicate {node.name}"
    copy = win.doc.scene.find(win.selection.current[-1])
    assert copy is not node and copy.name == f"{node.name} copy"
    after = win.doc.scene.bounds(copy)
    assert after[0][0] >= before[1][0] - 1e-9  # beside, not on top of, the original
    np.testing.assert_allclose(win.doc.scene.bounds(node), before)
    win.doc.undo_stack.undo()
    assert copy not in win.doc.scene


def test_an_example_opens_with_its_name_as_the_title(qtbot, win):
    act = next(a for a in win.example_menu.actions() if a.text().startswith("1j:"))
    assert "1j" in act.toolTip() and act.toolTip() == act.statusTip()
    act.trigger()
    assert win.windowTitle().replace("[*]", "") == "Example 1j \u2014 Frustum"
    win.actions["new"].trigger()
    assert win.windowTitle().startswith("Untitled")


def test_keyboard_and_mouse_help_lists_every_binding_whole(qtbot, win):
    from PySide6.QtCore import QTimer

    from widgets.help_dialog import ShortcutsDialog

    seen = {}

    def inspect():
        d = QApplication.activeModalWidget()
        seen["dialog"] = d
        if not isinstance(d, ShortcutsDialog):
            return
        t = d.table
        fm_ = t.fontMetrics()
        texts, cut = [], []
        for r in range(t.rowCount()):
            for c in range(2):
                item = t.item(r, c)
                if item is None or t.columnSpan(r, c) > 1:
                    continue
                texts.append(item.text())
                if fm_.horizontalAdvance(item.text()) + 6 > t.columnWidth(c):
                    cut.append(item.text())
        seen["texts"], seen["cut"] = texts, cut
        seen["fits"] = t.viewport().width() >= t.columnWidth(0) + t.columnWidth(1)
        d.grab().save(str(__import__("pathlib").Path(os.environ.get("TMPDIR", "/tmp")) / "help.png"))
        d.reject()

    QTimer.singleShot(200, inspect)
    win.actions["shortcuts"].trigger()  # Help > Keyboard and mouse (modal)
    assert "texts" in seen, f"the dialog did not open ({seen.get('dialog')})"
    texts = seen["texts"]
    assert seen["cut"] == [] and seen["fits"]
    for binding in ("Left drag", "Shift + F", "Ctrl+Z", "F1", "Ctrl+D"):
        assert binding in texts
    assert any("Ctrl + drag" in t for t in texts) and any("Instance" in t for t in texts)


def test_first_run_hint_shows_until_the_first_interaction_and_only_once(qtbot, win):
    from PySide6.QtWidgets import QLabel

    from widgets.selection import Selection
    from widgets.viewport import Viewport

    def hint(vp):
        labels = [lab for lab in vp.findChildren(QLabel) if lab.isVisible()]
        return next((lab for lab in labels if "F1" in lab.text() and "orbit" in lab.text()), None)

    vp = win.viewport
    assert hint(vp) is not None
    c = vp.rect().center()
    _drag(qtbot, vp, c, c + QPoint(40, 0))  # the first orbit
    assert hint(vp) is None
    again = Viewport(Selection())  # the next run
    qtbot.addWidget(again)
    again.show()
    qtbot.waitExposed(again)
    assert hint(again) is None


def test_view_menu_says_whether_the_view_is_through_the_scene_camera(qtbot, win):
    vp, act = win.viewport, win.actions["look"]
    cam = win.doc.scene.active_camera
    assert act.isChecked() and cam.name in act.text() and act.text().startswith("Looking through")
    c = vp.rect().center()
    _drag(qtbot, vp, c, c + QPoint(50, 0))  # orbit: the free camera
    assert not act.isChecked() and act.text() == f"Look through {cam.name}"
    act.trigger()
    assert vp.look_through is cam and act.isChecked()
    act.trigger()
    assert vp.look_through is None and not act.isChecked()


def test_duplicating_a_light_keeps_its_scope_and_selects_the_copy(qtbot, win):
    light = _node(win, "Light")
    _select_in_tree(qtbot, win, light)
    win.actions["duplicate"].trigger()
    copy = win.doc.scene.find(win.selection.current[-1])
    assert copy.name == "Light copy" and copy.parents == light.parents  # a sibling, not wrapped


def test_a_dragged_node_stays_selected_where_it_landed(qtbot, win):
    """Blender's outliner keeps the moved object selected; the trial found nothing selected."""
    sphere, dummy = _node(win, "Primitive(SPHERE, 2.5, 20)"), _node(win, "Dummy A")
    _tree_drag(qtbot, win, sphere, dummy)
    qtbot.waitUntil(lambda: bool(win.selection.paths), timeout=2000)
    path = win.selection.paths[0]
    assert path[-1] == sphere.id and dummy.id in path
    assert win.inspector.panel is not None and type(win.inspector.panel).__name__ == "GeometryPanel"
    assert win.tree.view.selectionModel().selectedRows(0)
