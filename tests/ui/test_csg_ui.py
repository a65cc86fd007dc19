"""CSG nodes in the app: the Add menu, operands under the node, the panel, an undoable operation
change, export, background evaluation of big inputs and refusal of an open operand."""

from __future__ import annotations

import pytest
import trimesh

from renderer.scene import CSG, Geometry, Transform, dumps
from renderer.scene.csg import mesh_volume


def _menu_action(menu, text):
    for a in menu.actions():
        if a.text().replace("&", "") == text:
            return a
    raise AssertionError(f"no {text!r} in {[a.text() for a in menu.actions()]}")


def _add_difference(qtbot, win):
    csg_menu = _menu_action(win.add_menu, "CSG").menu()
    _menu_action(csg_menu, "Difference").trigger()
    node = win.selection.current_node(win.doc.scene)
    assert isinstance(node, CSG) and node.operation == "difference"
    return node


def _operands(win, csg, cutter_radius=0.7, slices=32):
    win.doc.add_node(csg, Geometry("cube", "Block", params={"size": 2.0}))
    t = Transform(name="cutter place")
    win.doc.add_node(csg, t)
    win.doc.add_node(t, Geometry("sphere", "Cutter", params={"radius": cutter_radius, "slices": slices,
                                                              "stacks": slices}))
    return t


def test_add_csg_put_primitives_under_it_edit_and_export(qtbot, win, tmp_path):
    csg = _add_difference(qtbot, win)
    assert type(win.inspector.panel).__name__ == "CSGPanel"
    t = _operands(win, csg)
    win.viewport.update()
    qtbot.waitUntil(lambda: csg.result is not None and csg.result.triangle_count > 0, timeout=10000)
    panel = win.inspector.panel
    qtbot.waitUntil(lambda: "triangles from 2 operands" in panel.info.text(), timeout=5000)
    diff = mesh_volume(csg.result)
    assert diff == pytest.approx(8 - mesh_volume(t.children[0].mesh), rel=1e-6)
    # the tree names it
    idx = win.tree.index_of_path(tuple(n.id for n in win.doc.scene.paths(csg)[0]))
    assert idx.siblingAtColumn(1).data() == "CSG \u2212"
    # change the operation in the panel: one undo step
    combo = panel.fields.controls["operation"].combo
    with qtbot.waitSignal(win.tree.proxy.dataChanged, timeout=2000):  # the Kind column repaints
        combo.setCurrentIndex(combo.findText("union"))
    assert csg.operation == "union"
    assert idx.siblingAtColumn(1).data() == "CSG \u222a"
    win.viewport.update()
    qtbot.waitUntil(lambda: csg.result is not None and mesh_volume(csg.result) == pytest.approx(8.0),
                    timeout=5000)
    assert "union" in win.doc.undo_stack.undoText().lower() or "operation" in win.doc.undo_stack.undoText()
    win.doc.undo_stack.undo()
    assert csg.operation == "difference"
    win.viewport.update()
    qtbot.waitUntil(lambda: mesh_volume(csg.result) == pytest.approx(diff), timeout=5000)
    # export: a watertight file with the result's volume; a bad path is one line
    panel = win.inspector.panel
    out = tmp_path / "body.stl"
    assert panel.export_to(str(out))
    m = trimesh.load(out, force="mesh")
    assert m.is_watertight and m.volume == pytest.approx(diff, rel=1e-5)
    assert not panel.export_to(str(tmp_path / "nowhere" / "body.stl"))
    msg = win.statusBar().currentMessage()
    assert "body.stl" in msg and "\n" not in msg


def test_with_a_csg_node_selected_the_add_menu_adds_an_operand_under_it(qtbot, win):
    csg = _add_difference(qtbot, win)
    geo = _menu_action(win.add_menu, "Geometry").menu()
    _menu_action(geo, "cube").trigger()
    _menu_action(_menu_action(win.add_menu, "Geometry").menu(), "sphere").trigger()  # (the cube is
    # selected now: the sphere goes beside it, under the CSG node too)
    assert [c.primitive for c in csg.children] == ["cube", "sphere"]
    win.doc.undo_stack.undo()
    assert [c.primitive for c in csg.children] == ["cube"]


def test_moving_an_operand_in_the_app_updates_the_drawn_result(qtbot, win):
    csg = _add_difference(qtbot, win)
    t = _operands(win, csg, cutter_radius=0.5)
    win.viewport.update()
    qtbot.waitUntil(lambda: csg.result is not None, timeout=10000)
    inside = mesh_volume(csg.result)
    win.doc.set_components(t, {"translation": (1.0, 0.0, 0.0)})
    win.viewport.update()
    qtbot.waitUntil(lambda: mesh_volume(csg.result) > inside + 0.1, timeout=5000)
    assert win.viewport.last_stats.gl_errors == []


def test_big_inputs_evaluate_in_the_background_and_a_stale_result_never_wins(qtbot, win):
    csg = _add_difference(qtbot, win)
    win.csg_jobs.threshold = 1_000  # (a 64 x 64 sphere is 8,000 triangles)
    panel = win.inspector.panel
    seen = []
    win.csg_jobs.started.connect(lambda node: seen.append(
        (node is csg, node.pending, panel.busy.isVisibleTo(panel), win.statusBar().currentMessage())))
    t = _operands(win, csg, cutter_radius=0.5, slices=64)
    win.viewport.update()
    qtbot.waitUntil(lambda: bool(seen), timeout=10000)
    assert seen[0][:3] == (True, True, True)
    assert seen[0][3].startswith("Evaluating CSG 'Difference' (8,")
    # move the cutter while the first job may still run: the result must be the moved one
    win.doc.set_components(t, {"translation": (1.0, 0.0, 0.0)})
    win.viewport.update()
    want = 8.0 - mesh_volume(t.children[0].mesh) / 2
    qtbot.waitUntil(lambda: csg.result is not None and not csg.pending
                    and mesh_volume(csg.result) == pytest.approx(want, rel=1e-6), timeout=60000)
    assert win.csg_jobs.wait(30)
    assert mesh_volume(csg.result) == pytest.approx(want, rel=1e-6)
    assert not panel.busy.isVisibleTo(panel)


def test_an_open_operand_is_refused_with_its_name_and_nothing_else_changes(qtbot, win):
    csg = _add_difference(qtbot, win)
    _operands(win, csg)
    win.viewport.update()
    qtbot.waitUntil(lambda: csg.result is not None, timeout=10000)
    good = csg.result
    win.doc.add_node(csg, Geometry("plane", "Floor"))
    text = dumps(win.doc.scene)
    win.viewport.update()
    qtbot.waitUntil(lambda: csg.error is not None, timeout=5000)
    assert csg.error.startswith("CSG 'Difference': operand 'Floor' is not a closed manifold solid "
                                "(open edges")
    qtbot.waitUntil(lambda: "Floor" in win.statusBar().currentMessage(), timeout=5000)
    assert csg.result is good  # the last good result stays on screen
    assert dumps(win.doc.scene) == text
    win.inspector.show_node(csg)
    assert "not a closed manifold solid" in win.inspector.panel.info.text()
    assert win.viewport.last_stats.gl_errors == []
