"""The BSP tree dock (issue 10, part 2): build from the scene or the selection with every
strategy, statistics and the tree widget against the BSPTree, hovering a node highlights its
polygon in the viewport, partition planes, and the orders from the eye against the tree's."""

import os

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtWidgets import QAbstractSpinBox, QCheckBox, QComboBox, QPushButton, QWidget

from renderer.bsp_overlay import POLYGON_COLOUR
from renderer.spatial.bsp import STRATEGIES

SHOTS = os.environ.get("FRUSTUM_PANEL_SHOTS")


def _open(qtbot, win, example):
    win.open_example(example)
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None)
    dock = next(d for d in win.docks if d.widget() is win.bsp_panel)
    dock.show()
    dock.raise_()
    qtbot.wait(30)
    return win.bsp_panel


def _build(panel, strategy, weight=None):
    panel.strategy.setCurrentIndex(panel.strategy.findData(strategy))
    if weight is not None:
        panel.weight.setValue(weight)
    panel.build_button.click()  # (synchronous: the busy cursor shows while it runs)
    return panel.tree


def _all_items(item):
    out = [item]
    for k in range(item.childCount()):
        out += _all_items(item.child(k))
    return out


def _yellow_share(img):
    c = np.array([int(255 * x) for x in POLYGON_COLOUR[:3]])
    return (np.abs(img.astype(np.int16) - c).max(axis=2) < 40).mean()


def test_build_every_strategy_on_the_cyclic_overlap(qtbot, win, grab):
    panel = _open(qtbot, win, "cyclic-overlap")
    assert [panel.strategy.itemData(k) for k in range(panel.strategy.count())] == list(STRATEGIES)
    for strategy in STRATEGIES:
        tree = _build(panel, strategy, weight=0.25 if strategy == "mixed" else None)
        assert tree is not None and tree.stats["strategy"] == strategy
        s = tree.stats
        assert s["polygons_in"] == 3  # the three polygons of figure 2.12
        # three mutually overlapping polygons cannot be ordered without a split
        assert s["splits"] >= 1 and s["polygons_out"] == 3 + s["splits"]
        labels = panel.stat_labels
        for key in ("nodes", "depth", "polygons_in", "polygons_out", "splits"):
            assert labels[key].text() == f"{s[key]:,}", key
        assert labels["seconds"].text().endswith(" ms")
        assert panel.weight.isEnabled() == (strategy == "mixed")
        # the tree widget: one root, children made on expand, front/back as in the tree
        tw = panel.tree_widget
        assert tw.topLevelItemCount() == 1
        root = tw.topLevelItem(0)
        assert panel.item_node(root) == 0 and root.text(0).startswith("root:")
        assert root.childCount() == 0  # lazily: nothing below until it is opened
        tw.expandAll()
        items = _all_items(root)
        assert sorted(panel.item_node(it) for it in items) == list(range(tree.node_count))
        for it in items:
            node = panel.item_node(it)
            kids = [int(c) for c in (tree.front[node], tree.back[node]) if c >= 0]
            assert [panel.item_node(it.child(k)) for k in range(it.childCount())] == kids
            for k in range(it.childCount()):
                side = "front" if panel.item_node(it.child(k)) == tree.front[node] else "back"
                assert it.child(k).text(0).startswith(side + ":")
            n_polys = int(tree.node_offsets[node + 1] - tree.node_offsets[node])
            assert f"{n_polys} polygon" in it.text(0)
            for o in tree.node_info(node)["owners"]:
                assert panel.names[o] in it.toolTip(0)
    assert set(panel.names.values()) == {"Polygon A", "Polygon B", "Polygon C"}


def test_hover_highlights_the_nodes_polygon_and_planes_show(qtbot, win, grab):
    panel = _open(qtbot, win, "cyclic-overlap")
    tree = _build(panel, "first")
    win.viewport.hint = None
    before = grab(win)
    assert panel.overlay.highlight_or_none() is None and panel.overlay.planes_or_none() is None
    tw = panel.tree_widget
    root = tw.topLevelItem(0)
    root.setExpanded(True)
    item = next(root.child(k) for k in range(root.childCount())
                if tree.node_offsets[panel.item_node(root.child(k)) + 1]
                > tree.node_offsets[panel.item_node(root.child(k))])
    node = panel.item_node(item)
    rect = tw.visualItemRect(item)
    qtbot.mouseMove(tw.viewport(), rect.center())
    qtbot.waitUntil(lambda: panel.overlay.highlight == node, timeout=3000)
    scene = panel.overlay.highlight_or_none()
    assert scene is not None
    frags = range(tree.node_offsets[node], tree.node_offsets[node + 1])
    want = np.concatenate([tree.polygons.corners(f) for f in frags])
    mesh = next(n.mesh for n in scene.nodes if getattr(n, "mesh", None) is not None)
    np.testing.assert_allclose(mesh.positions[:len(want)], want, rtol=1e-6, atol=1e-6)
    lit = grab(win)
    assert _yellow_share(lit) > _yellow_share(before) + 1e-4  # the outline is drawn
    if SHOTS:
        win.grab().save(os.path.join(SHOTS, "bsp-hover.png"))
    # leaving the tree goes back to the selected node (none)
    qtbot.mouseMove(win.viewport, win.viewport.rect().center())
    qtbot.waitUntil(lambda: panel.overlay.highlight is None, timeout=3000)
    tw.setCurrentItem(item)
    assert panel.overlay.highlight == node
    # partition planes, to a depth
    panel.show_planes.setChecked(True)
    planes = panel.overlay.planes_or_none()
    assert planes is not None
    shown = {n for _c, _d, n in panel.overlay.planes_shown}
    assert shown == {n for _c, _d, n in tree.partition_planes(*panel.overlay.box)}
    with_planes = grab(win)
    assert (np.abs(with_planes.astype(np.int16) - lit).max(axis=2) > 60).mean() > 1e-4
    panel.max_depth.setValue(0)
    assert {d for _c, d, _n in panel.overlay.planes_shown} == {0}
    panel.show_planes.setChecked(False)
    assert panel.overlay.planes_or_none() is None
    assert win.viewport.last_stats.gl_errors == []


def test_orders_from_the_eye_follow_the_camera(qtbot, win):
    panel = _open(qtbot, win, "cyclic-overlap")
    tree = _build(panel, "least_splits")

    def check():
        eye, fwd = panel.eye_and_forward()
        view, _ = win.viewport.view_projection()
        np.testing.assert_allclose(eye, np.linalg.inv(view)[:3, 3], atol=1e-9)
        owners = tree.object_order(eye)
        np.testing.assert_array_equal(panel.runs[0], owners)
        rows = [panel.order_list.item(k).text() for k in range(panel.order_list.count())]
        assert [r.split(". ", 1)[1].rstrip("*") for r in rows] == [panel.names[o] for o in owners]
        # a starred run holds a piece of a polygon the build split
        pieces = np.bincount(tree.polygons.origin)
        order = tree.front_to_back(eye)
        assert any(r.endswith("*") for r in rows) == bool((pieces[tree.polygons.origin[order]] > 1).any())
        assert panel.nearest == tree.nearest_object(eye)
        assert panel.names[panel.nearest] in panel.nearest_label.text()
        hit = tree.ray(eye, fwd)
        if hit is None:
            assert "nothing" in panel.ray_label.text()
        else:
            assert panel.ray_hit[2] == hit[2]
            assert panel.names[hit[2]] in panel.ray_label.text()
        return rows

    first = check()
    # far to near: Draw_BSP_Tree's painter order, the same runs reversed
    panel.direction.setCurrentIndex(1)
    eye = panel.eye[0]
    far = [panel.order_list.item(k).text().split(". ", 1)[1].rstrip("*")
           for k in range(panel.order_list.count())]
    assert far == [panel.names[o] for o in tree.object_order(eye)[::-1]]
    btf = tree.back_to_front(eye)
    assert panel.names[int(tree.polygons.owner[btf[0]])] == far[0]
    assert "far to near" in panel.order_note.text()
    panel.direction.setCurrentIndex(0)
    # a row selects its object (the scene tree follows the shared selection)
    row = panel.order_list.item(0)
    rect = panel.order_list.visualItemRect(row)
    qtbot.mouseClick(panel.order_list.viewport(), Qt.LeftButton, pos=rect.center())
    owner = int(panel.runs[0][0])
    assert win.selection.current == tuple(n.id for n in win.doc.scene.cache.path(owner))
    assert win.selection.current_node(win.doc.scene).name == panel.names[owner]
    # orbit: the list follows (throttled: a moment after the view changes)
    vp = win.viewport
    c = vp.rect().center()
    with qtbot.waitSignal(panel.orders_changed, timeout=3000):  # a left drag orbits
        qtbot.mousePress(vp, Qt.LeftButton, pos=c)
        for k in range(1, 9):
            qtbot.mouseMove(vp, c + QPoint(40 * k, 0))
        qtbot.mouseRelease(vp, Qt.LeftButton, pos=c + QPoint(320, 0))
    second = check()
    # the eye's cell: the tree opens down the eye's side of every plane (figure 2.13(d))
    panel.eye_button.click()
    path = tree.eye_path(panel.eye_and_forward()[0])
    item = panel.tree_widget.currentItem()
    assert panel.item_node(item) == path[-1][0]
    chain = []
    while item is not None:
        chain.append(panel.item_node(item))
        item = item.parent()
    assert chain[::-1] == [n for n, _s in path]
    assert panel.overlay.highlight == path[-1][0]
    assert f"node {path[-1][0]}" in win.statusBar().currentMessage()
    assert len(first) >= 3 and len(second) >= 3
    # look straight at the middle of polygon A from its front: the centre ray hits it
    a = next(o for o, n in panel.names.items() if n == "Polygon A")
    frag = int(np.flatnonzero(tree.polygons.owner == a)[0])
    mid = tree.polygons.corners(frag).mean(axis=0)
    n = tree.polygons.plane[frag, :3]
    with qtbot.waitSignal(panel.orders_changed, timeout=3000):
        vp.camera.look_from(mid + 4.0 * n, mid)
        vp.view_changed.emit()  # (what the viewport says after it moves the camera)
    check()
    assert panel.ray_hit is not None and panel.names[panel.ray_hit[2]] == "Polygon A"
    assert panel.ray_hit[0] == pytest.approx(4.0, abs=0.05)


def test_example_6_lazy_tree_subtree_and_errors(qtbot, win):
    panel = _open(qtbot, win, "6")
    tree = _build(panel, "axis")
    assert tree.node_count > 1000
    tw = panel.tree_widget
    assert tw.topLevelItemCount() == 1 and tw.topLevelItem(0).childCount() == 0
    tw.topLevelItem(0).setExpanded(True)
    assert tw.topLevelItem(0).childCount() == int(tree.front[0] >= 0) + int(tree.back[0] >= 0)
    assert panel.order_list.count() == min(len(tree.object_order(panel.eye[0])), 500)
    # the selected subtree: nothing selected is one line in the status bar, the tree stays
    panel.source.setCurrentText("selected subtree")
    win.selection.clear()
    panel.build_button.click()
    assert "nothing is selected" in win.statusBar().currentMessage()
    assert panel.tree is tree
    # one geometry selected: its polygons only
    cache = win.doc.scene.cache
    geo = next(i for i, nd in enumerate(cache.nodes) if nd.kind == "geometry")
    win.selection.set([tuple(nd.id for nd in cache.path(geo))])
    sub = _build(panel, "balanced")
    assert sub is not tree and set(np.unique(sub.polygons.owner)) == {geo}
    # renaming or moving the light changes no polygon; hiding one does, and the panel says so
    light = next(nd for nd in win.doc.scene.nodes if nd.kind == "light")
    win.doc.set_fields(light, {"name": "Lamp"}, "Rename")
    win.doc.set_fields(light, {"position": (1.0, 2.0, 3.0, 1.0)}, "Move the light")
    assert not panel.stale_label.isVisibleTo(panel)
    node = cache.nodes[geo]
    win.doc.set_fields(node, {"visible": False}, "Hide")
    assert panel.stale_label.isVisibleTo(panel)
    win.doc.undo_stack.undo()
    # a scene with no polygons: refused in one line
    sel_root = (win.doc.scene.root.id,)
    win.doc.set_fields(win.doc.scene.root, {"visible": False}, "Hide all")
    win.selection.set([sel_root])
    panel.source.setCurrentText("whole scene")
    panel.build_button.click()
    assert "no polygons" in win.statusBar().currentMessage()
    assert "\n" not in win.statusBar().currentMessage()


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700)])
def test_bsp_panel_fits(qtbot, win, size):
    win.resize(*size)
    win.reset_layout()
    win.resize(*size)
    panel = _open(qtbot, win, "cyclic-overlap")
    _build(panel, "mixed")
    panel.tree_widget.expandAll()
    qtbot.wait(50)
    if SHOTS:
        os.makedirs(SHOTS, exist_ok=True)
        win.grab().save(os.path.join(SHOTS, f"bsp-window-{size[0]}.png"))
    sb = panel.horizontalScrollBar()
    vw = panel.viewport().width()
    assert sb.maximum() == 0, f"horizontal scroll range {sb.maximum()} (viewport {vw})"
    kinds = (QAbstractSpinBox, QComboBox, QPushButton, QCheckBox)
    body = panel.widget()
    seen = 0
    for w in body.findChildren(QWidget):
        if not isinstance(w, kinds) or not w.isVisibleTo(body):
            continue
        left = w.mapTo(panel.viewport(), w.rect().topLeft()).x()
        right = w.mapTo(panel.viewport(), w.rect().topRight()).x()
        assert left >= 0 and right < vw, f"{type(w).__name__} spans {left}..{right} of {vw}"
        seen += 1
    assert seen >= 6
    # the tree and the list wrap nothing off to the side: no horizontal scrolling either
    assert panel.tree_widget.horizontalScrollBar().maximum() == 0
    assert panel.order_list.horizontalScrollBar().maximum() == 0
    # ranges and steps as the controls promise
    assert (panel.weight.minimum(), panel.weight.maximum(), panel.weight.singleStep()) == (0, 1, 0.05)
    assert (panel.max_depth.minimum(), panel.max_depth.maximum()) == (0, 64)


def test_shared_mesh_instances_are_told_apart_by_their_parents(qtbot, win):
    from renderer import math as fm
    from renderer.scene import Geometry, Group, Scene, Transform

    cube = Geometry("cube", "Cube")
    root = Group("root")
    for name, x in (("A", -2.0), ("B", 2.0)):
        t = root.add_child(Transform(fm.translate(x, 0, 0), name=name))
        t.add_child(cube)
    win.doc.set_scene(Scene(root))
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None)
    panel = win.bsp_panel
    assert panel.tree is None  # a new scene drops the old tree
    tree = _build(panel, "least_splits")
    assert sorted(panel.names.values()) == ["A / Cube", "B / Cube"]
    assert tree.stats["polygons_in"] == 12  # six quads per cube, merged from the triangles
