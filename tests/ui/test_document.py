"""The document's editor: one undo step per edit, refusals change nothing, undo restores exactly."""

import numpy as np
import pytest

from app.commands import new_merge_key
from app.document import Document, default_scene
from renderer import math as fm
from renderer.scene import Geometry, Group, Transform, dumps


@pytest.fixture()
def doc(qapp):
    return Document(default_scene())


def _find(doc, prefix):
    return next(n for n in doc.scene.nodes if n.name.startswith(prefix))


def test_every_edit_is_one_undo_step_and_undo_restores_exactly(doc):
    start = dumps(doc.scene)
    t1 = _find(doc, "makeTranslate(2")
    green = _find(doc, "Primitive(SPHERE, 1.0")
    doc.set_components(t1, {"translation": (3, 1, 0)})
    doc.set_fields(green, {"name": "Green ball"})
    doc.set_params(green, {"step": 12.0})
    doc.set_matrix(_find(doc, "makeTranslate(-2"), fm.rotate(30, 0, 1, 0))
    doc.add_node(doc.scene.root, Group("New group"))
    doc.set_settings({"clear_color": (0, 0, 0, 1)})
    assert doc.undo_stack.count() == 6 and doc.modified
    after = dumps(doc.scene)
    for _ in range(6):
        doc.undo_stack.undo()
    assert dumps(doc.scene) == start
    for _ in range(6):
        doc.undo_stack.redo()
    assert dumps(doc.scene) == after


def test_refused_edits_change_nothing(doc):
    before = dumps(doc.scene)
    cam = doc.scene.active_camera
    with pytest.raises(ValueError, match="near must be > 0"):
        doc.set_fields(cam, {"near": 0})
    with pytest.raises(ValueError, match="cycle"):
        doc.add_node(_find(doc, "Primitive(SPHERE, 1.0"), doc.scene.root)
    with pytest.raises(ValueError, match="radius"):
        doc.set_params(_find(doc, "Primitive(SPHERE, 1.0"), {"radius": -2})
    with pytest.raises(ValueError, match="NaN"):
        doc.set_matrix(_find(doc, "makeTranslate(2"), np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="not one of"):
        doc.set_settings({"shading": "cartoon"})
    assert dumps(doc.scene) == before and doc.undo_stack.count() == 0


def test_slider_drags_merge_into_one_step(doc):
    t = _find(doc, "makeTranslate(2")
    key = new_merge_key()
    for x in np.linspace(2, 4, 10):
        doc.set_components(t, {"translation": (x, 0, 0)}, merge=key)
    doc.set_components(t, {"translation": (9, 0, 0)}, merge=new_merge_key())
    assert doc.undo_stack.count() == 2
    doc.undo_stack.undo()
    assert t.translation == (4, 0, 0)
    doc.undo_stack.undo()
    assert t.translation == (2, 0, 0)


def test_move_keeps_the_world_transform(doc):
    root = doc.scene.root
    t1 = _find(doc, "makeTranslate(2")
    t2 = _find(doc, "makeTranslate(-2")
    blue = t1.children[0]
    world = doc.scene.world_matrix(blue).copy()
    doc.move_node(blue, t1, t2)  # a Geometry: it gets wrapped in a compensating transform
    assert np.allclose(doc.scene.world_matrix(blue), world)
    assert blue.parents[0].name.endswith("(kept in place)")
    moved = doc.scene.world_matrix(t2).copy()
    doc.move_node(t2, root, t1)  # a Transform: its own matrix compensates
    assert np.allclose(doc.scene.world_matrix(t2), moved)
    assert doc.undo_stack.count() == 2
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert blue.parents == (t1,) and t2.parents == (root,)


def test_instance_make_unique_duplicate_and_delete(doc):
    root = doc.scene.root
    green = _find(doc, "Primitive(SPHERE, 1.0")
    t1 = _find(doc, "makeTranslate(2")
    doc.instance_node(green, t1)
    assert len(green.parents) == 2
    doc.make_unique(t1, green)
    assert len(green.parents) == 1 and t1.children[-1] is not green
    assert isinstance(t1.children[-1], Geometry)
    doc.duplicate(root, t1)
    assert root.children[root.children.index(t1) + 1].name == f"{t1.name} copy"
    doc.remove_paths([(root.id, t1.id)])
    assert t1 not in doc.scene
    for _ in range(4):
        doc.undo_stack.undo()
    assert t1 in doc.scene and green.parents == (root,)


def test_open_failure_keeps_the_document(doc, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    before = dumps(doc.scene)
    doc.set_components(_find(doc, "makeTranslate(2"), {"translation": (5, 0, 0)})
    with pytest.raises(ValueError, match="not valid JSON"):
        doc.open(bad)
    assert doc.undo_stack.count() == 1 and dumps(doc.scene) != before


def test_save_and_open_round_trip(doc, tmp_path):
    doc.set_fields(doc.scene.root, {"name": "Mine"})
    doc.save(tmp_path / "a.json")
    assert not doc.modified and doc.title == "a.json"
    other = Document()
    other.open(tmp_path / "a.json")
    assert dumps(other.scene) == dumps(doc.scene)
    assert isinstance(Transform, type)
