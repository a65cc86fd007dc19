"""The tree model: qtmodeltester, paths for shared nodes, events, edits through the editor."""

from PySide6.QtCore import QModelIndex, Qt

from app.document import Document, default_scene
from renderer.scene import Group
from widgets.scene_model import SceneModel


def _model(qapp):
    doc = Document(default_scene())
    model = SceneModel(doc)
    model.set_scene(doc.scene)
    return doc, model


def test_model_passes_qtmodeltester_through_edits(qtmodeltester, qapp):
    doc, model = _model(qapp)
    qtmodeltester.check(model)
    root = doc.scene.root
    g = Group("extra")
    doc.add_node(root, g)
    green = next(n for n in doc.scene.nodes if n.name.startswith("Primitive(SPHERE, 1.0"))
    doc.instance_node(green, g)  # shared: two places in the tree
    doc.set_fields(green, {"name": "renamed"})
    doc.remove_node(root, green)
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    qtmodeltester.check(model)


def test_shared_nodes_appear_once_per_parent_and_are_marked(qapp):
    doc, model = _model(qapp)
    root = doc.scene.root
    green = next(n for n in doc.scene.nodes if n.name.startswith("Primitive(SPHERE, 1.0"))
    t1 = next(n for n in doc.scene.nodes if n.name.startswith("makeTranslate(2"))
    doc.instance_node(green, t1)
    idx = model.indexes_of(green)
    assert len(idx) == 2
    assert all("\u00d72" in model.data(i) for i in idx)
    assert model.data(model.index(0, 0)) == root.name
    assert model.rowCount(QModelIndex()) == 1 and model.rowCount(model.index(0, 0)) == len(root.children)


def test_rename_and_visibility_go_through_the_undo_stack(qapp):
    doc, model = _model(qapp)
    first = model.index(0, 0, model.index(0, 0))
    node = model.node_at(first)
    assert model.setData(first, "Renamed", Qt.EditRole)
    assert node.name == "Renamed" and doc.undo_stack.count() == 1
    assert model.setData(first, Qt.Unchecked, Qt.CheckStateRole)
    assert not node.visible
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert node.visible and node.name != "Renamed"


def test_a_cyclic_drop_is_refused_with_a_reason(qapp):
    doc, model = _model(qapp)
    reasons = []
    model.refused.connect(reasons.append)
    t1 = next(n for n in doc.scene.nodes if n.name.startswith("makeTranslate(2"))
    child = t1.children[0]
    t1_index = model.indexes_of(t1)[0]
    child_index = model.indexes_of(child)[0]
    md = model.mimeData([t1_index])
    model.dropMimeData(md, Qt.MoveAction, -1, 0, child_index)  # t1 under its own child
    assert reasons and "cycle" in reasons[0]
    assert child.parents == (t1,) and doc.undo_stack.count() == 0
