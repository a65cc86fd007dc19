"""Issue 8 item 21: every History entry names the node it changed (and the field, where it
helps), whichever panel, menu or tree gesture made it."""

import os

import numpy as np
import pytest
from PySide6.QtCore import Qt

from renderer.scene import Camera, Light, RenderState

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _node(win, prefix):
    return next(n for n in win.doc.scene.nodes if n.name.startswith(prefix))


def _path(win, node):
    return tuple(n.id for n in win.doc.scene.paths(node)[0])


def _show(qtbot, win, node):
    win.selection.set([_path(win, node)])
    qtbot.wait(10)
    return win.inspector.panel


def _fields(panel):
    from widgets.inspector import FieldsPanel

    return next(p for p in panel.findChildren(FieldsPanel))


def _last(win):
    st = win.doc.undo_stack
    return st.text(st.count() - 1)


def test_every_history_entry_names_its_node(qtbot, win):
    doc, st = win.doc, win.doc.undo_stack
    expect = []  # (undo index, words the entry must contain)

    def step(*words):
        expect.append((st.count() - 1, words))

    t = _node(win, "makeTranslate(2")
    panel = _show(qtbot, win, t)
    panel.ctl["translation"].edited.emit((3.0, 0.0, 0.0), None)  # Transform panel: a component
    step("makeTranslate(2, 0, 0)", "translation")
    assert _last(win) == "Edit makeTranslate(2, 0, 0) translation"
    panel.mode.edited.emit("matrix", None)  # the mode choice
    step("makeTranslate(2, 0, 0)", "mode")
    _show(qtbot, win, t).raw.edited.emit(np.eye(4).tolist(), None)  # the raw matrix
    step("makeTranslate(2, 0, 0)", "matrix")

    g = _node(win, "Primitive(SPHERE, 1.0")
    panel = _show(qtbot, win, g)
    name = next(iter(panel.params))
    panel.params[name].edited.emit(panel.params[name].value() + 2, None)  # a primitive parameter
    step(g.name, name)
    _fields(panel).controls["visible"].edited.emit(False, None)  # a field
    step("Hide", g.name)  # worded as the tree's check box
    for on in (False, True) if panel.own.isChecked() else (True,):  # its own material (off and on again)
        panel.own.setChecked(on)
        step(g.name, "material")
    panel = win.inspector.panel
    mat = panel._mat_panel
    mat.presets.setCurrentIndex(1)
    mat.presets.activated.emit(1)  # a material preset
    step(g.name, mat.presets.itemText(1))
    _fields(mat).controls["shininess"].edited.emit(40.0, None)  # a material field
    step(g.name, "shininess")

    light = _node(win, "Light")
    panel = _show(qtbot, win, light)
    panel.kind.edited.emit("directional", None)
    step(light.name, "directional")
    _fields(panel).controls["diffuse"].edited.emit((0.5, 0.5, 0.5, 1.0), None)
    step(light.name, "diffuse")
    panel._ga.edited.emit((0.3, 0.3, 0.3, 1.0), None)  # the scene's global ambient
    step("scene", "global ambient")

    rs = RenderState("Wire state")
    win.add_node(rs)
    step("Wire state")
    panel = _show(qtbot, win, rs)
    panel.rows["polygon_mode"][1].edited.emit("line", None)  # a render-state field
    step("Wire state", "polygon mode")
    win.selection.clear()
    qtbot.wait(10)
    win.inspector.panel.rows["clear_color"][1].edited.emit((0.1, 0.1, 0.1, 1.0), None)
    step("scene", "clear color")

    cam = doc.scene.active_camera
    cam2 = Camera("Side camera", eye=(5, 0, 0))
    win.add_node(cam2)
    step("Side camera")
    panel = _show(qtbot, win, cam2)
    qtbot.mouseClick(panel.look, Qt.LeftButton)  # make it active
    step("Side camera")
    doc.set_active_camera(None)
    step("Side camera")
    doc.set_active_camera(cam)
    step(cam.name)

    model = win.tree.model
    idx = win.tree.index_of_path(_path(win, light))
    src = win.tree.proxy.mapToSource(idx) if hasattr(win.tree, "proxy") else idx
    model.setData(src, "Key light", Qt.EditRole)  # rename in the tree
    step("Light", "Key light")
    model.setData(src, Qt.Unchecked, Qt.CheckStateRole)  # hide in the tree
    step("Key light")

    a, b = _node(win, "Primitive(SPHERE, 2.5, 20)"), _node(win, "Primitive(SPHERE, 2.5, 10)")
    win.selection.set([_path(win, a)])
    win.actions["duplicate"].trigger()
    step(a.name)
    pa, pb = _node(win, "makeTranslate(2"), _node(win, "makeTranslate(-2")
    doc.move_node(b, pb, pa)
    step(b.name, pa.name)
    win.selection.set([_path(win, a), _path(win, pb)])
    win.actions["instance"].trigger()
    step(a.name, pb.name)
    win.selection.set([_path(win, a)])
    win.actions["unique"].trigger()
    step(a.name)
    win.add_node(Light("Fill light"))
    step("Fill light")
    win.selection.set([_path(win, rs), _path(win, _node(win, "Fill light"))])
    win.actions["delete"].trigger()
    step("Wire state", "Fill light")
    assert _last(win) == "Delete Wire state, Fill light"

    assert st.count() == len(expect) and len({i for i, _w in expect}) == len(expect)
    for i, words in expect:
        for w in words:
            assert w in st.text(i), (i, st.text(i), w)


def test_deleting_many_nodes_lists_the_first_names(qtbot, win):
    doc = win.doc
    lights = [Light(f"Lamp {i}") for i in range(5)]
    for lamp in lights:
        doc.add_node(doc.scene.root, lamp)
    doc.remove_paths([_path(win, lamp) for lamp in lights])
    assert _last(win) == "Delete Lamp 0, Lamp 1, Lamp 2 and 2 more"


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700)])
def test_long_history_entries_wrap_in_the_dock(qtbot, win, size):
    win.resize(*size)
    win.reset_layout()
    win.resize(*size)
    doc = win.doc
    a = _node(win, "Primitive(SPHERE, 2.5, 20)")
    t = _node(win, "makeTranslate(-2")
    doc.instance_node(a, t)
    doc.set_components(t, {"translation": (1, 2, 3), "rotation": (0, 1, 0), "scale": (1, 2, 1)})
    qtbot.wait(50)
    h = win.history
    assert h.horizontalScrollBar().maximum() == 0
    idx = h.model().index(h.model().rowCount() - 1, 0)
    rect = h.visualRect(idx)
    assert rect.right() <= h.viewport().width()
    assert rect.height() > h.fontMetrics().height() * 1.5  # wrapped onto a second line
