"""The app as a person uses it: click, type, drag; the viewport pixels and the files tell."""

import json

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from renderer import math as fm
from renderer.scene import dumps


def _node(win, prefix):
    return next(n for n in win.doc.scene.nodes if n.name.startswith(prefix))


def _select_in_tree(qtbot, win, node):
    idx = win.tree.index_of_path(tuple(n.id for n in win.doc.scene.paths(node)[0]))
    assert idx.isValid()
    view = win.tree.view
    view.scrollTo(idx)
    rect = view.visualRect(idx)
    qtbot.mouseClick(view.viewport(), Qt.LeftButton, pos=rect.center())
    return idx


def test_window_starts_on_example_6(win):
    assert win.windowTitle().replace("[*]", "") == "Example 6 \u2014 Frustum"
    names = [n.name for n in win.doc.scene.nodes]
    assert "Primitive(SPHERE, 2.5, 20)" in names
    st = win.viewport.last_stats
    assert st.draw_calls >= 3 and st.gl_errors == []
    assert "triangles" in win.tri_label.text()


def test_selecting_in_the_tree_drives_the_inspector_and_highlight(qtbot, win, grab):
    before = grab(win)
    blue = _node(win, "Primitive(SPHERE, 2.5, 20)")
    _select_in_tree(qtbot, win, blue)
    assert win.selection.current[-1] == blue.id
    assert type(win.inspector.panel).__name__ == "GeometryPanel"
    after = grab(win)

    def highlight(img):  # the overlay's exact colour (1, 0.55, 0)
        return (
            (img[:, :, 0] > 245) & (np.abs(img[:, :, 1].astype(int) - 140) < 6) & (img[:, :, 2] < 10)
        ).sum()

    assert highlight(before) == 0 and highlight(after) > 200


def test_clicking_in_the_viewport_selects_in_the_tree(qtbot, win):
    vp = win.viewport
    view, proj = vp.view_projection()
    # project the green sphere's centre (the origin) to a pixel and click it
    ndc = fm.transform_point(proj @ view, (0, 0, 0))
    x = (ndc[0] + 1) / 2 * vp.width()
    y = (1 - ndc[1]) / 2 * vp.height()
    qtbot.mouseClick(vp, Qt.LeftButton, pos=QPoint(int(x), int(y)))
    green = _node(win, "Primitive(SPHERE, 1.0")
    assert win.selection.current[-1] == green.id
    sel = win.tree.view.selectionModel().selectedRows(0)
    assert len(sel) == 1 and win.tree.model.node_at(win.tree.proxy.mapToSource(sel[0])) is green
    qtbot.mouseClick(vp, Qt.LeftButton, pos=QPoint(5, 5))  # empty background clears it
    assert win.selection.paths == []


def test_changing_a_material_changes_the_viewport_pixels(qtbot, win, grab):
    red = _node(win, "Primitive(SPHERE, 2.5, 10)")
    _select_in_tree(qtbot, win, red)
    panel = win.inspector.panel
    before = grab(win)
    diffuse = panel._mat_panel.parts[0].controls["diffuse"]
    diffuse.vec.spins[2].setValue(0.95)  # as if typed into the blue spin box
    assert red.material.diffuse[2] == pytest.approx(0.95)
    after = grab(win)
    assert (np.abs(after.astype(int) - before).max(axis=2) > 30).mean() > 0.01
    assert win.doc.undo_stack.count() == 1
    win.doc.undo_stack.undo()
    assert red.material.diffuse == (0.89, 0.25, 0.14, 1.0)


def test_f1_shows_the_matrices_renderer_math_computes(qtbot, win):
    blue = _node(win, "Primitive(SPHERE, 2.5, 20)")
    _select_in_tree(qtbot, win, blue)
    win.activateWindow()
    qtbot.waitUntil(win.isActiveWindow)
    qtbot.keyClick(win.viewport, Qt.Key_F1)
    assert win.ctm.isVisible()
    r = win.ctm.report
    view, proj = win.viewport.view_projection()
    assert np.allclose(r.modelview, view @ win.doc.scene.world_matrix(blue))
    assert np.allclose(r.modelview, fm.look_at((0, 0, 10), (0, 0, 0), (0, 1, 0)) @ fm.translate(2, 0, 0))
    assert np.allclose(r.projection, proj) and r.agreement < 1e-12
    assert "GL_MODELVIEW_MATRIX" in win.ctm.view.toPlainText()
    win.ctm.copy_text()
    from PySide6.QtGui import QGuiApplication

    assert "GL_PROJECTION_MATRIX" in QGuiApplication.clipboard().text()
    # live: moving the transform updates the dialog
    win.doc.set_components(_node(win, "makeTranslate(2"), {"translation": (3, 0, 0)})
    qtbot.waitUntil(lambda: np.isclose(win.ctm.report.modelview[0, 3], 3.0))
    qtbot.keyClick(win.ctm, Qt.Key_F1)
    assert not win.ctm.isVisible()


def test_camera_keys_and_drags_change_the_view_as_specified(qtbot, win):
    vp = win.viewport
    assert vp.look_through is not None  # looking through Example 6's camera
    v0, _ = vp.view_projection()
    fov0 = vp.camera.fovy
    qtbot.keyClick(vp, Qt.Key_A)  # narrow the field of view by one degree (the course's key)
    assert vp.look_through is None and vp.camera.fovy == pytest.approx(fov0 - 1)
    qtbot.keyClick(vp, Qt.Key_S)
    qtbot.keyClick(vp, Qt.Key_S)
    assert vp.camera.fovy == pytest.approx(fov0 + 1)
    v1, _ = vp.view_projection()
    assert np.allclose(v0, v1)  # fov keys do not move the eye
    qtbot.keyClick(vp, Qt.Key_Right)  # arrows move the view: the scene moves right (xOffset++)
    v2, _ = vp.view_projection()
    assert v2[0, 3] > v1[0, 3] and np.allclose(v2[:3, :3], v1[:3, :3])
    # left drag orbits: the eye stays at the same distance from the target
    d0 = vp.camera.distance
    qtbot.mousePress(vp, Qt.LeftButton, pos=QPoint(300, 300))
    for x in range(305, 400, 10):
        qtbot.mouseMove(vp, QPoint(x, 300))
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=QPoint(400, 300))
    assert vp.camera.yaw != 0 and vp.camera.distance == pytest.approx(d0)
    # wheel zooms in
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QWheelEvent

    ev = QWheelEvent(
        QPointF(vp.width() / 2, vp.height() / 2),
        QPointF(),
        QPoint(),
        QPoint(0, 120),
        Qt.NoButton,
        Qt.NoModifier,
        Qt.NoScrollPhase,
        False,
    )
    vp.wheelEvent(ev)
    assert vp.camera.distance < d0
    qtbot.keyClick(vp, Qt.Key_7)  # top view
    assert vp.camera.pitch == pytest.approx(89.9)
    qtbot.mouseClick(vp, Qt.RightButton, pos=QPoint(100, 100))  # a right click resets
    assert vp.look_through is win.doc.scene.active_camera
    v3, _ = vp.view_projection()
    assert np.allclose(v3, v0)


def test_fly_mode_moves_the_eye_and_esc_leaves(qtbot, win):
    vp = win.viewport
    qtbot.keyClick(vp, Qt.Key_F, Qt.ShiftModifier)
    assert vp.fly
    eye = vp.camera.eye.copy()
    qtbot.keyPress(vp, Qt.Key_W)
    qtbot.wait(100)
    qtbot.keyRelease(vp, Qt.Key_W)
    assert np.linalg.norm(vp.camera.eye - eye) > 0.1
    qtbot.keyClick(vp, Qt.Key_Escape)
    assert not vp.fly


def test_undo_redo_restores_exactly(qtbot, win, tmp_path):
    win.doc.save(tmp_path / "start.json")
    start = (tmp_path / "start.json").read_text()
    blue = _node(win, "Primitive(SPHERE, 2.5, 20)")
    _select_in_tree(qtbot, win, blue)
    win.add_primitive("torus")
    win.doc.set_params(blue, {"step": 45.0})
    win.duplicate_selected()
    win.delete_selected()
    win.doc.save(tmp_path / "end.json")
    end = (tmp_path / "end.json").read_text()
    while win.doc.undo_stack.canUndo():
        win.actions["undo"].trigger()
    win.doc.save(tmp_path / "undone.json")
    assert _strip(tmp_path / "undone.json") == _strip_text(start)
    while win.doc.undo_stack.canRedo():
        win.actions["redo"].trigger()
    win.doc.save(tmp_path / "redone.json")
    assert _strip(tmp_path / "redone.json") == _strip_text(end)


def _strip_text(text):
    return json.loads(text)


def _strip(path):
    return json.loads(path.read_text())


def test_history_click_jumps_to_a_state(qtbot, win):
    t = _node(win, "makeTranslate(2")
    for x in (3, 4, 5):
        win.doc.set_components(t, {"translation": (x, 0, 0)})
    hist = win.history
    idx = hist.model().index(1, 0)  # after the first edit
    qtbot.mouseClick(hist.viewport(), Qt.LeftButton, pos=hist.visualRect(idx).center())
    assert t.translation == (3, 0, 0)


def test_drag_and_drop_reparent_keeps_the_world_transform(qtbot, win):
    t1, t2 = _node(win, "makeTranslate(2"), _node(win, "makeTranslate(-2")
    blue = t1.children[0]
    world = win.doc.scene.world_matrix(blue).copy()
    model = win.tree.model
    src = model.indexes_of(blue)[0]
    dst = model.indexes_of(t2)[0]
    model.dropMimeData(model.mimeData([src]), Qt.MoveAction, -1, 0, dst)
    assert blue not in t1.children and np.allclose(win.doc.scene.world_matrix(blue), world)
    # a drop that would make a cycle is refused, with the reason in the status bar
    model.dropMimeData(
        model.mimeData([model.indexes_of(t2)[0]]), Qt.MoveAction, -1, 0, model.indexes_of(blue)[0]
    )
    assert "cycle" in win.statusBar().currentMessage()


def test_open_save_round_trip_and_recent_files(qtbot, win, tmp_path):
    p = tmp_path / "scene.json"
    win.doc.set_fields(win.doc.scene.root, {"name": "Saved root"})
    assert win._save_to(p)
    assert not win.isWindowModified() and win.windowTitle().startswith("scene.json")
    text = dumps(win.doc.scene)
    win.open_example("1j")
    assert win.open_file(p)
    assert dumps(win.doc.scene) == text
    assert str(p.resolve()) in win.recent_files()
    assert win.recent_menu.actions()[0].text() == "scene.json"


def test_a_corrupt_file_shows_an_error_and_changes_nothing(qtbot, win, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(
        '{"format": "frustum-scene", "version": 1, "root": "r", "nodes": [{"id": "r", '
        '"kind": "material", "shininess": 900}]}'
    )
    t = _node(win, "makeTranslate(2")
    win.doc.set_components(t, {"translation": (7, 0, 0)})
    before = dumps(win.doc.scene)
    assert not win.open_file(bad, ask=False)
    assert "shininess" in win.last_error and win.error_box.isVisible()
    assert dumps(win.doc.scene) == before and win.doc.modified
    win.error_box.close()


def test_import_mesh_in_the_background_and_a_bad_mesh(qtbot, win, tmp_path):
    import trimesh

    good = tmp_path / "knot.ply"
    trimesh.creation.torus(1.0, 0.3).export(good)
    n = len(win.doc.scene.nodes)
    job = win.import_mesh(good)
    qtbot.waitUntil(lambda: len(win.doc.scene.nodes) == n + 1, timeout=10000)
    node = next(x for x in win.doc.scene.nodes if x.name == "knot")
    assert node.source == str(good.resolve()) and win.doc.undo_stack.count() == 1
    bad = tmp_path / "bad.stl"
    bad.write_bytes(b"solid x\nfacet normal garbage\n")
    win.import_mesh(bad)
    qtbot.waitUntil(lambda: win.last_error is not None, timeout=10000)
    assert "bad.stl" in win.last_error and len(win.doc.scene.nodes) == n + 1
    win.error_box.close()
    cancelled = win.import_mesh(good)
    cancelled.cancel()
    qtbot.waitUntil(lambda: cancelled not in win._jobs, timeout=10000)
    assert len(win.doc.scene.nodes) == n + 1 and job


def test_screenshot_at_any_resolution(qtbot, win, tmp_path):
    from PIL import Image

    p = tmp_path / "shot.png"
    assert win.save_screenshot(p, 640, 360)
    img = np.asarray(Image.open(p).convert("RGB"))
    assert img.shape == (360, 640, 3)
    assert (np.abs(img.astype(int) - 255).sum(axis=2) > 60).mean() > 0.02  # spheres on white
    assert not win.save_screenshot(tmp_path / "x.png", 0, 10)
    win.error_box.close()


def test_autosave_and_recovery_after_a_kill(qtbot, win, tmp_path, monkeypatch):
    from app.main import offer_recovery
    from app.mainwindow import MainWindow

    t = _node(win, "makeTranslate(2")
    win.doc.set_components(t, {"translation": (6, 0, 0)})
    assert win.recovery.autosave(wait=True)
    saved = win.recovery.path
    assert saved.exists()
    crashed = saved.with_name("autosave-999999.json")  # as if left by a killed process
    saved.rename(crashed)
    other = MainWindow()
    qtbot.addWidget(other)
    other.ask_restore = lambda f: True
    offer_recovery(other)
    t2 = next(n for n in other.doc.scene.nodes if n.name.startswith("makeTranslate(2"))
    assert t2.translation == (6, 0, 0) and other.doc.modified and not crashed.exists()
    other.doc.undo_stack.setClean()
    other.close()


def test_viewport_toggles_change_the_picture(qtbot, win, grab):
    fill = grab(win)
    win.set_override("polygon_mode", "line")
    line = grab(win)
    assert (np.abs(line.astype(int) - fill).max(axis=2) > 40).mean() > 0.05
    win.set_override("polygon_mode", None)
    win.set_grid(False)
    win.set_axes(False)
    assert (grab(win) != fill).any()
    assert win.doc.undo_stack.count() == 0  # display toggles are not document edits


def test_shortcuts_dialog_lists_every_binding(qtbot, win, monkeypatch):
    from widgets.help_dialog import ShortcutsDialog
    from widgets.viewport import BINDINGS

    d = ShortcutsDialog(BINDINGS, win.shortcut_list, win)
    texts = {d.table.item(r, 0).text() for r in range(d.table.rowCount())}
    assert "Left drag" in texts and "F1" in texts and "Ctrl+Z" in texts
    d.close()


def test_layout_persists_and_resets(qtbot, win):
    win.docks[2].hide()
    win.close()
    from app.mainwindow import MainWindow

    again = MainWindow()
    qtbot.addWidget(again)
    again.show()
    assert not again.docks[2].isVisible()
    again.reset_layout()
    assert again.docks[2].isVisible()
    again.close()


def test_close_with_unsaved_changes_prompts(qtbot, win):
    win.doc.set_fields(win.doc.scene.root, {"name": "dirty"})
    win.ask_save_changes = lambda: "cancel"
    assert not win.close() and win.isVisible()
    win.ask_save_changes = lambda: "discard"
    assert win.close()


def test_the_default_size_fits_a_small_screen():
    """On a 1024x700 screen the window opened at 1280x800, its right side and status bar off
    screen (no window manager to shrink it)."""
    from PySide6.QtCore import QSize

    from app.mainwindow import fit_size

    assert fit_size(QSize(1280, 800), QSize(1024, 700)) == QSize(1024, 700)
    assert fit_size(QSize(1280, 800), QSize(1920, 1080)) == QSize(1280, 800)
    assert fit_size(QSize(1280, 800), None) == QSize(1280, 800)


def test_the_window_opens_within_the_screen(win):
    avail = win.screen().availableGeometry().size()
    assert win.default_size().width() <= avail.width() and win.default_size().height() <= avail.height()
