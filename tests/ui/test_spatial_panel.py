"""The Spatial dock (issue 10, course 2.4): the bounding-volume overlay follows the panel and
View > Bounding volumes and equals ``SceneBVH.volumes``; culling and freeze culling toggle the
viewport's culling; the stats show the renderer's counts; a click shows its pick; the dock fits
the window at 1280x800 and 1024x700."""

import itertools

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QRect, Qt
from PySide6.QtWidgets import QAbstractSpinBox, QCheckBox, QComboBox, QLabel, QWidget

from renderer import math as fm
from renderer.scene import Geometry, Group, Light, Scene, Transform
from renderer.spatial import scenebvh
from renderer.volume_overlay import depth_color, frustum_corners


def _spatial(win, qtbot):
    win.show_spatial()
    qtbot.waitUntil(lambda: win.spatial.isVisible(), timeout=3000)
    return win.spatial


def _paint(win):
    """Draw a frame and wait for it (its stats are new)."""
    from PySide6.QtTest import QTest

    vp, before = win.viewport, win.viewport.last_stats
    vp.repaint()
    for _ in range(300):  # (3 s at most)
        if vp.last_stats is not before:
            return
        vp.update()
        QTest.qWait(10)
    raise AssertionError("the viewport drew no frame")


def _cubes(n=12, step=3.0):
    """``n`` x ``n`` cubes in rows (one Transform per row, one per cube): a scene whose corner
    view culls most of it."""
    root = Group("cubes")
    root.add_child(Light("sun", position=(1, 2, 1.5, 0)))
    for i in range(n):
        row = root.add_child(Transform(translation=(0, 0, i * step), name=f"row {i}"))
        for j in range(n):
            t = row.add_child(Transform(translation=(j * step, 0, 0), name=f"cube {i},{j}"))
            t.add_child(Geometry("cube", f"cube {i} {j}"))
    return Scene(root)


def _brute_corners(vols):
    out = []
    for m, lo, hi in zip(vols.matrix, vols.lo, vols.hi, strict=True):
        out.append([fm.transform_point(m, [(lo, hi)[b][j] for j, b in enumerate(bits)])
                    for bits in itertools.product((0, 1), repeat=3)])
    return np.array(out).reshape(-1, 8, 3)


def _check_overlay(win, kind, depth):
    """The overlay the viewport draws is ``SceneBVH.volumes(depth, kind)`` of the scene."""
    panel = win.spatial
    _paint(win)
    assert panel.overlay_scene in win.viewport.extra_overlays
    shown = panel.overlay_scene()
    bvh = scenebvh.scene_bvh(win.doc.scene)
    bvh.refit()
    vols = bvh.volumes(depth, kind=kind)
    if not len(vols):
        assert panel.overlay.mesh is None and panel.overlay.count == 0
        return 0
    assert shown is panel.overlay.scene
    mesh = panel.overlay.mesh
    assert panel.overlay.count == len(vols)
    if kind == "box":
        assert np.allclose(mesh.positions.reshape(-1, 8, 3), _brute_corners(vols), atol=1e-4)
        assert len(mesh.indices) == 12 * len(vols)
    else:
        p = mesh.positions.astype(np.float64).reshape(len(vols), -1, 3)
        dist = np.linalg.norm(p - vols.center[:, None], axis=-1)
        assert np.allclose(dist, vols.radius[:, None], rtol=1e-4, atol=1e-4)
    assert np.allclose(mesh.colors, depth_color(depth))
    return len(vols)


def test_volumes_follow_the_panel_and_the_menu_on_example_6(qtbot, win):
    assert not win.spatial_dock.isVisible()  # hidden at first
    win.actions["volumes_box"].trigger()  # the menu shows the dock, for the depth
    qtbot.waitUntil(lambda: win.spatial.isVisible(), timeout=3000)
    panel = _spatial(win, qtbot)
    top = panel.max_depth()
    assert top == scenebvh.scene_bvh(win.doc.scene).max_depth() > len(win.doc.scene.cache.levels) - 1
    assert panel.depth.maximum() == top  # (shown: the spin's range is the hierarchy's)
    seen = set()
    for kind in ("box", "sphere"):
        win.actions[f"volumes_{kind}"].trigger()  # View > Bounding volumes
        assert panel.volume_kind == kind and panel.kind.currentData() == kind
        for depth in range(top + 1):
            panel.set_depth(depth)
            seen.add((kind, _check_overlay(win, kind, depth)))
    assert len({n for _, n in seen}) > 2  # the levels differ
    panel.set_kind("off")  # the panel drives the menu
    assert win.actions["volumes_off"].isChecked()
    _paint(win)
    assert panel.overlay_scene() is None
    panel.set_depth(top + 5)
    assert panel.depth.value() == top


def test_the_boxes_are_drawn(qtbot, win, grab):
    """Pixels of the depth-0 colour appear where the root's box is drawn, and go with it."""
    panel = _spatial(win, qtbot)
    win.viewport.dismiss_hint()
    want = (np.asarray(depth_color(0)[:3]) * 255).astype(int)

    def count():
        img = grab(win).astype(int)
        return int((np.abs(img - want).sum(axis=2) < 40).sum())

    before = count()
    panel.set_kind("box")
    panel.set_depth(0)
    with_boxes = count()
    panel.set_kind("off")
    assert with_boxes > before + 200, (before, with_boxes)
    assert count() == before


def test_bigger_scene_levels_and_overlay_rebuilds(qtbot, win):
    win.doc.set_scene(_cubes())
    panel = _spatial(win, qtbot)
    _paint(win)
    assert panel.depth.maximum() == scenebvh.scene_bvh(win.doc.scene).max_depth()
    panel.set_kind("box")
    for depth in (0, 1, 2, 3, 4):
        panel.set_depth(depth)
        n = _check_overlay(win, "box", depth)
        if depth == 1:
            assert n == 12  # the rows
        if depth == 2:
            assert n == 144  # the cubes' transforms
    rebuilds = panel.overlay.rebuilds
    for _ in range(3):
        _paint(win)
    win.viewport.camera.orbit(40, 10)  # the view moves, the volumes do not
    _paint(win)
    assert panel.overlay.rebuilds == rebuilds  # still frames and orbiting: no rebuild
    row = next(n for n in win.doc.scene.nodes if n.name == "row 3")
    win.doc.set_fields(row, {"translation": (0.0, 5.0, 9.0)}, "move row 3")
    _check_overlay(win, "box", 4)
    assert panel.overlay.rebuilds == rebuilds + 1  # the matrices changed: one rebuild
    panel.set_kind("sphere")
    _check_overlay(win, "sphere", 4)


def _look_at_a_corner(win):
    vp = win.viewport
    vp._take_camera()
    vp.camera.look_from((-4.0, 2.0, -4.0), (0.0, 0.0, 0.0))
    vp.update()


def test_culling_and_freeze(qtbot, win):
    vp = win.viewport
    win.doc.set_scene(_cubes())
    panel = _spatial(win, qtbot)
    assert panel.culling.isEnabled() and panel.culling.isChecked() == vp.culling
    _look_at_a_corner(win)
    _paint(win)
    st = vp.last_stats
    assert st.culled_geometry > 0 and st.culled_triangles == 12 * st.culled_geometry
    qtbot.waitUntil(lambda: panel.stat_labels["culled_geometry"].text() == f"{st.culled_geometry:,}",
                    timeout=2000)
    assert panel.stat_labels["culled_triangles"].text() == f"{st.culled_triangles:,}"
    assert panel.stat_labels["cull_tested"].text() == f"{st.cull_tested:,}"
    assert panel.cull_ms_label.text().endswith(" ms")
    # off: the panel, the viewport and View > Frustum culling agree; nothing is culled
    panel.culling.setChecked(False)
    assert not vp.culling and not win.actions["culling"].isChecked()
    assert not panel.freeze.isEnabled()
    _paint(win)
    assert vp.last_stats.culled_geometry == 0
    win.actions["culling"].setChecked(True)  # the menu drives the panel
    assert panel.culling.isChecked() and vp.culling and panel.freeze.isEnabled()
    # freeze: the culled set of this camera stays while the view moves away; its frustum shows
    _paint(win)
    culled = vp.last_stats.culled_geometry
    panel.freeze.setChecked(True)
    assert vp.frozen_viewproj is not None and win.actions["freeze_culling"].isChecked()
    frozen = vp.frozen_viewproj.copy()
    vp.frame_all()
    _paint(win)
    assert vp.last_stats.culled_geometry == culled
    assert panel.overlay.frozen_mesh is not None
    assert np.allclose(panel.overlay.frozen_mesh.positions, frustum_corners(frozen), rtol=1e-5, atol=1e-4)
    panel.freeze.setChecked(False)
    _paint(win)
    assert vp.frozen_viewproj is None and vp.last_stats.culled_geometry == 0  # (framed: all in)
    assert panel.overlay_scene() is None and panel.overlay.frozen_mesh is None


def test_the_stats_update_at_most_ten_times_a_second(qtbot, win):
    import time

    panel = _spatial(win, qtbot)
    qtbot.wait(200)
    frames, before = 0, panel.stats_updates
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 0.8:
        win.viewport.repaint()  # a frame: frame_done
        frames += 1
        qtbot.wait(5)
    seconds = time.perf_counter() - t0
    updates = panel.stats_updates - before
    assert 1 <= updates <= 10 * seconds + 1, (updates, frames, seconds)
    assert panel._shown_stats is not None
    qtbot.wait(150)  # the last frame's stats are shown once the timer fires
    assert panel._shown_stats is win.viewport.last_stats


def test_a_click_shows_its_pick(qtbot, win):
    panel = _spatial(win, qtbot)
    vp = win.viewport
    _paint(win)
    at = QPoint(vp.width() // 2, vp.height() // 2)
    want = vp.pick_at(at.x(), at.y())
    assert want is not None  # example 6: the green sphere is in the middle
    qtbot.mouseClick(vp, Qt.LeftButton, pos=at)
    qtbot.waitUntil(lambda: panel.last_hit is not None, timeout=2000)
    hit = panel.last_hit
    assert hit.node is want.node and hit.triangle == want.triangle
    assert win.selection.paths == [tuple(n.id for n in hit.path)]
    assert panel.pick_labels["node"].toolTip().endswith(want.node.name)
    assert panel.pick_labels["triangle"].text() == f"{want.triangle:,}"
    assert panel.pick_labels["distance"].text() == f"{want.distance:.4f}"
    if getattr(want, "normal", None) is not None:
        nx = [float(v) for v in panel.pick_labels["normal"].text().strip("()").split(",")]
        assert np.linalg.norm(nx) == pytest.approx(1.0, abs=2e-3)
    # a drag is not a click: the last pick stays
    qtbot.mousePress(vp, Qt.LeftButton, pos=QPoint(5, 5))
    qtbot.mouseMove(vp, QPoint(60, 40))
    qtbot.mouseRelease(vp, Qt.LeftButton, pos=QPoint(60, 40))
    qtbot.wait(50)
    assert panel.last_hit is hit
    # a click on the empty corner: a miss
    qtbot.mouseClick(vp, Qt.LeftButton, pos=QPoint(3, 3))
    qtbot.waitUntil(lambda: panel.last_hit is None, timeout=2000)
    assert panel.pick_labels["node"].text() == "nothing under the cursor"


def _check_fits(qtbot, win, panel):
    """No horizontal scrolling; every control inside the dock, every text in its widget."""
    qtbot.wait(30)
    assert panel.horizontalScrollBar().maximum() == 0
    vw = panel.viewport().width()
    body = panel.widget()
    assert body.width() <= vw
    for w in body.findChildren(QWidget):
        kinds = QAbstractSpinBox | QComboBox | QCheckBox | QLabel
        if not isinstance(w, kinds) or not w.isVisibleTo(body):
            continue
        left = w.mapTo(panel.viewport(), w.rect().topLeft()).x()
        right = w.mapTo(panel.viewport(), w.rect().topRight()).x()
        assert left >= 0 and right < vw, f"{type(w).__name__} {w.text() if hasattr(w, 'text') else ''!r}"
        if not (isinstance(w, QLabel | QCheckBox) and w.text()):
            continue
        if isinstance(w, QLabel) and w.wordWrap():  # wrapped, no line wider than the label
            need = w.fontMetrics().boundingRect(QRect(0, 0, w.width(), 10000), Qt.TextWordWrap,
                                                w.text()).width()
        else:
            need = w.fontMetrics().horizontalAdvance(w.text())
        assert need <= w.width() + 2, f"{w.text()!r} needs {need} px of {w.width()}"


def _long_pick(win, panel):
    hit = win.viewport.pick_at(win.viewport.width() // 2, win.viewport.height() // 2)
    assert hit is not None
    hit.node.name = "a_very_long_geometry_name_without_any_spaces_in_it_at_all_" * 2
    panel.show_hit(hit)


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700), (1600, 1000)])
def test_the_dock_fits(qtbot, win, size):
    """Nothing cut off, no horizontal scrolling, also with a long pick shown."""
    win.resize(*size)
    win.reset_layout()
    win.resize(*size)
    panel = _spatial(win, qtbot)
    _long_pick(win, panel)
    for kind in ("box", "sphere"):
        panel.set_kind(kind)
        _check_fits(qtbot, win, panel)


def test_the_dock_reflows_when_narrowed(qtbot, win):
    win.resize(1280, 800)
    panel = _spatial(win, qtbot)
    win.resizeDocks([win.spatial_dock], [1], Qt.Horizontal)  # as narrow as it goes
    qtbot.wait(50)
    assert win.spatial_dock.width() < 300
    _long_pick(win, panel)
    panel.set_kind("box")
    panel.set_depth(2)
    _check_fits(qtbot, win, panel)
