"""Defects a new-user trial found (real X input): each fails on the code before its fix."""

import os

import pytest
from PySide6.QtCore import Qt

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


@pytest.mark.parametrize("arg, title", [("example:1j", "Example 1j"), ("1c", "Example 1c")])
def test_an_example_named_on_the_command_line_is_the_title(qtbot, arg, title, monkeypatch):
    from app import main

    monkeypatch.setattr(main, "offer_recovery", lambda win: None)
    win = main.open_window(arg)
    qtbot.addWidget(win)
    assert win.windowTitle().replace("[*]", "") == f"{title} \u2014 Frustum"
    win.doc.undo_stack.setClean()
    win.close()


def test_fly_mode_started_from_the_tree_takes_w_a_s_d(qtbot, win):
    """Select in the tree, Shift+F, then W: the view flies forward (the keys used to go to the
    tree, and the click that fixed it changed the selection)."""
    view = win.tree.view
    view.setFocus()
    assert win.focusWidget() is view  # (the window's focus widget: Xvfb has no window manager)
    win.actions["fly"].trigger()  # Shift+F, the application shortcut
    assert win.viewport.fly
    target = win.focusWidget()
    assert target is win.viewport
    before = win.viewport.view_projection()[0].copy()
    qtbot.keyPress(target, Qt.Key_W)
    qtbot.wait(300)
    qtbot.keyRelease(target, Qt.Key_W)
    after = win.viewport.view_projection()[0]
    assert abs(after - before).max() > 1e-3
    win.viewport.set_fly(False)


def test_the_ctm_inspector_fits_a_1024x700_screen(qtbot, win):
    from PySide6.QtCore import QRect

    win.toggle_ctm()
    qtbot.waitUntil(win.ctm.isVisible)
    win.ctm.fit_into(QRect(0, 0, 1024, 700))  # what showEvent does with the screen's free area
    assert win.ctm.height() <= 640 and win.ctm.y() + win.ctm.height() <= 700
    assert win.ctm.x() + win.ctm.width() <= 1024
    win.toggle_ctm()


def test_the_status_bar_counts_draw_calls_in_english(qtbot, win):
    from renderer.scene import Geometry, Group, Light, Scene

    win.doc.set_scene(Scene(Group("Root", children=[Light(), Geometry("cube")])))
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None and win.viewport.last_stats.draw_calls == 1)
    win.viewport.repaint()
    qtbot.waitUntil(lambda: win.draw_label.text() == "1 draw call")


def test_add_and_import_go_beside_a_selected_geometry_not_under_it(qtbot, win, tmp_path):
    """A mesh imported with a shared sphere selected used to become its child, drawn once per
    instance of the sphere."""
    import trimesh

    from renderer.scene import Geometry

    doc = win.doc
    sphere = next(n for n in doc.scene.nodes if n.name.startswith("Primitive(SPHERE, 1.0"))
    parent = sphere.parents[0]
    win.selection.set([tuple(n.id for n in doc.scene.paths(sphere)[0])])
    win.add_node(Geometry("cube", "Added"))
    added = next(n for n in doc.scene.nodes if n.name == "Added")
    assert added.parents == (parent,) and win.selection.current[-1] == added.id
    win.selection.set([tuple(n.id for n in doc.scene.paths(sphere)[0])])
    trimesh.creation.icosahedron().export(tmp_path / "ico.ply")
    job = win.import_mesh(tmp_path / "ico.ply")
    qtbot.waitUntil(lambda: any(n.name == "ico" for n in doc.scene.nodes), timeout=10000)
    ico = next(n for n in doc.scene.nodes if n.name == "ico")
    assert ico.parents == (parent,) and not sphere.children
    assert win.selection.current[-1] == ico.id
    job.wait() if hasattr(job, "wait") else None


def test_fitted_near_and_far_keep_the_grid_when_it_shows(qtbot, win):
    """With the default fitted clip planes, the free camera's far plane cut the floor grid at
    the objects' depth (a thin band of grid round two cubes)."""
    import numpy as np

    from renderer import math as fm
    from renderer.overlay import GRID_BOUNDS
    from renderer.scene import Geometry, Group, Light, Scene

    vp = win.viewport
    win.doc.set_scene(Scene(Group("Root", children=[Light(), Geometry("cube")])))
    vp.frame_all()
    view, proj = vp.view_projection()
    corners = np.array([[x, 0.0, z] for x in GRID_BOUNDS[:, 0] for z in GRID_BOUNDS[:, 2]])
    eye = [fm.transform_point(view, c) for c in corners]
    near, far = vp.camera.clip_planes(vp.clip_bounds())
    assert max(-p[2] for p in eye) <= far * 1.0001  # the far plane is past every grid corner
    vp.show_grid = vp.show_axes = False
    assert vp.camera.clip_planes(vp.clip_bounds())[1] < far  # without them, fitted to the cube
