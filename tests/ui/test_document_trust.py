"""Work is never lost: undo brings back what a delete took, autosaves always reopen, a failed
recovery keeps the autosave.  Regression tests for issue 8's items 2 and 4, plus property-based
undo sequences (Hypothesis): any sequence of edits, undone, gives back the starting file."""

import json
from pathlib import Path

import pytest
import trimesh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.document import Document, default_scene
from renderer.scene import Camera, Geometry, Group, Light, Scene, Transform, dumps, load_scene


@pytest.fixture()
def doc(qapp):
    return Document(default_scene())


# 4. undo and the active camera, stale parents, make unique -------------------------------------
def test_undo_restores_the_active_camera_of_a_deleted_group(doc):
    rig = Group("Rig")
    cam = Camera("Cam", eye=(0, 0, 5))
    rig.add_child(Transform(translation=(1, 0, 0))).add_child(cam)
    doc.add_node(doc.scene.root, rig)
    doc.set_active_camera(cam)
    doc.remove_node(doc.scene.root, rig)
    assert doc.scene.active_camera is None
    doc.undo_stack.undo()
    assert doc.scene.active_camera is cam
    doc.undo_stack.redo()
    assert doc.scene.active_camera is None
    doc.undo_stack.undo()
    assert doc.scene.active_camera is cam


def test_a_deleted_parent_is_not_a_parent(doc):
    a, b = Group("A"), Group("B")
    shared = Geometry("cube", "Shared")
    doc.add_node(doc.scene.root, a)
    doc.add_node(doc.scene.root, b)
    doc.add_node(a, shared)
    doc.instance_node(shared, b)
    assert len(shared.parents) == 2
    doc.remove_node(doc.scene.root, b)
    assert shared.parents == (a,)  # B holds it for undo, but B is no longer in the scene
    with pytest.raises(ValueError, match="not shared"):
        doc.make_unique(a, shared)
    with pytest.raises(ValueError, match="not a child"):
        doc.make_unique(b, shared)
    count = doc.undo_stack.count()
    assert doc.undo_stack.index() == count  # nothing half-done was pushed
    start = dumps(Document(default_scene()).scene)
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
    assert a.scene is None and b.scene is None and len(dumps(doc.scene)) == len(start)


def test_a_scene_setting_cannot_be_set_to_none(doc):
    # None inherits in a render state node; in the scene's settings it would be saved as
    # "left out" and reload as the default (found by the scene mutation fuzz, via the loader)
    before, count = dumps(doc.scene), doc.undo_stack.count()
    with pytest.raises(ValueError, match="'clear_color' needs a value"):
        doc.set_settings({"lighting": False, "clear_color": None})
    assert dumps(doc.scene) == before and doc.undo_stack.count() == count
    with pytest.raises(ValueError, match="unknown scene setting 'bogus'"):  # was an AttributeError
        doc.set_settings({"lighting": False, "bogus": 1})
    assert dumps(doc.scene) == before and doc.undo_stack.count() == count


def test_deleting_a_node_and_its_descendant_together_is_one_step(doc):
    # found by the undo soak: the descendant went with its ancestor, and deleting it next raised
    # half-way through the macro (the ancestor's delete stayed pushed, the call still failed)
    a = Group("A")
    t = Transform(translation=(1, 0, 0))
    g = Geometry("cube", "Leaf")
    doc.add_node(doc.scene.root, a)
    doc.add_node(a, t)
    doc.add_node(t, g)
    before, count = dumps(doc.scene), doc.undo_stack.count()
    root = doc.scene.root.id
    doc.remove_paths([[root, a.id], [root, a.id, t.id, g.id], [root, a.id, t.id]])
    assert a not in doc.scene and g not in doc.scene and doc.undo_stack.count() == count + 1
    doc.undo_stack.undo()
    assert dumps(doc.scene) == before and g.parents == (t,)


def test_a_move_that_cannot_keep_its_place_pushes_nothing(doc):
    # found by the 1,000-step undo stress: the compensating matrix was refused inside the macro,
    # after the move itself had been pushed (the move happened and the call raised)
    t1, t2, g = Transform(scale=(1e7, 1, 1)), Transform(scale=(1e7, 1, 1)), Group("G")
    doc.add_node(doc.scene.root, t1)
    doc.add_node(t1, t2)
    doc.add_node(t2, g)
    before, count = dumps(doc.scene), doc.undo_stack.count()
    for node, parent in ((g, t2), (t2, t1)):  # wrapped in a new transform / given a matrix
        with pytest.raises(ValueError, match="cannot keep its place under 'Root'"):
            doc.move_node(node, parent, doc.scene.root, keep_world=True)
        assert dumps(doc.scene) == before and doc.undo_stack.count() == count
    doc.move_node(g, t2, doc.scene.root, keep_world=False)  # without keeping its place it moves
    assert g.parents == (doc.scene.root,)


def test_a_far_translation_keeps_its_place_when_moved(doc):
    # a translation by 1e7 is invertible (its 4x4 condition number, ~1e14, said singular)
    t, g = Transform(translation=(1e7, 0, 0), scale=(2, 2, 2)), Group("G")
    doc.add_node(doc.scene.root, t)
    doc.add_node(t, g)
    doc.move_node(g, t, doc.scene.root, keep_world=True)
    assert doc.scene.world_matrix(g)[0, 3] == 1e7 and g.parents[0].name == "G (kept in place)"


# property-based undo sequences ---------------------------------------------------------------
_OPS = st.lists(st.tuples(st.sampled_from(["add", "delete", "move", "instance", "unique", "edit",
                                           "duplicate", "camera", "undo", "redo"]),
                          st.integers(0, 10_000), st.integers(0, 10_000)), min_size=1, max_size=40)


def _apply(doc, op, i, j):
    nodes = doc.scene.nodes
    node = nodes[i % len(nodes)]
    other = nodes[j % len(nodes)]
    parents = node.parents
    try:
        if op == "add":
            doc.add_node(node, Geometry("cube") if i % 3 else Camera(eye=(0, 1, 4)))
        elif op == "delete" and parents:
            doc.remove_node(parents[0], node)
        elif op == "move" and parents:
            doc.move_node(node, parents[0], other)
        elif op == "instance":
            doc.instance_node(node, other)
        elif op == "unique" and parents:
            doc.make_unique(parents[j % len(parents)], node)
        elif op == "edit" and isinstance(node, Transform):
            doc.set_components(node, {"translation": (i % 7, j % 5, 1.0)})
        elif op == "duplicate" and parents:
            doc.duplicate(parents[0], node)
        elif op == "camera":
            cams = [n for n in nodes if isinstance(n, Camera)]
            doc.set_active_camera(cams[i % len(cams)] if cams and j % 2 else None)
        elif op == "undo":
            doc.undo_stack.undo()
        elif op == "redo":
            doc.undo_stack.redo()
    except ValueError:
        pass  # refused edits are fine; they must leave nothing behind (checked below)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(_OPS)
def test_random_edit_sequences_undo_to_the_start_and_redo_to_the_end(qapp, ops):
    doc = Document(default_scene())
    start = dumps(doc.scene)
    cam0 = doc.scene.active_camera
    for op, i, j in ops:
        before = dumps(doc.scene)
        index = doc.undo_stack.index()
        _apply(doc, op, i, j)
        if doc.undo_stack.index() == index and op not in ("undo", "redo"):
            assert dumps(doc.scene) == before  # a refused edit changed nothing
    while doc.undo_stack.canRedo():
        doc.undo_stack.redo()
    end = dumps(doc.scene)
    end_cam = doc.scene.active_camera
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
    assert dumps(doc.scene) == start and doc.scene.active_camera is cam0
    while doc.undo_stack.canRedo():
        doc.undo_stack.redo()
    assert dumps(doc.scene) == end and doc.scene.active_camera is end_cam
    assert dumps(load_scene_text(dumps(doc.scene))) == dumps(doc.scene)  # and it saves and loads


def load_scene_text(text):
    from renderer.scene import loads

    return loads(text)


# 2. autosave and recovery ----------------------------------------------------------------------
def _relative_scene(tmp_path):
    sub = tmp_path / "sub"
    sub.mkdir()
    trimesh.creation.icosahedron().export(sub / "ico.ply")
    nodes = [{"id": "r", "kind": "group", "children": ["l", "m"]},
             {"id": "l", "kind": "light"},
             {"id": "m", "kind": "geometry", "name": "Ico", "mesh": {"file": "ico.ply"}}]
    (sub / "scene.json").write_text(json.dumps({"format": "frustum-scene", "version": 1, "root": "r",
                                                "nodes": nodes}))
    return sub / "scene.json"


def test_the_autosave_of_a_scene_opened_by_a_relative_path_recovers(qtbot, win, tmp_path, monkeypatch):
    from app.main import offer_recovery
    from app.mainwindow import MainWindow

    path = _relative_scene(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert win.open_file("sub/scene.json", ask=False)
    win.doc.add_node(win.doc.scene.root, Group("Added"))
    assert win.recovery.autosave(wait=True)
    crashed = win.recovery.path.with_name("autosave-999998.json")
    win.recovery.path.rename(crashed)
    monkeypatch.chdir(path.parent)  # another current folder at the next start
    other = MainWindow()
    qtbot.addWidget(other)
    other.ask_restore = lambda f: True
    offer_recovery(other)
    names = [n.name for n in other.doc.scene.nodes]
    assert "Added" in names and "Ico" in names and not crashed.exists()
    assert other.doc.path == path.absolute() and other.doc.modified
    assert other.doc.title == "scene.json"
    other.doc.undo_stack.setClean()
    other.close()


def test_a_recovery_that_fails_keeps_the_autosave_and_says_where(qtbot, win, tmp_path):
    from app.main import offer_recovery

    folder = win.recovery.folder
    broken = folder / "autosave-999997.json"
    broken.write_text('{"format": "frustum-scene", "version": 1, "nodes": []}')
    errors = []
    win.show_error = lambda title, msg: errors.append(msg)
    win.ask_restore = lambda f: True
    before = dumps(win.doc.scene)
    offer_recovery(win)
    assert broken.exists() and errors and str(broken) in errors[0]
    assert dumps(win.doc.scene) == before


def test_orphan_temporary_files_in_the_recovery_folder_are_cleaned(qapp, tmp_path):
    from app.recovery import Recovery

    doc = Document(Scene(Group("Root", children=[Light()])))
    first = Recovery(doc, 0)
    stale = first.folder / ".autosave-1.json.999996.abcd.tmp"
    stale.write_bytes(b"x" * 1000)
    Recovery(doc, 0)
    assert not stale.exists()


def test_an_autosave_always_reopens_when_the_mesh_file_is_referenced_absolutely(qapp, tmp_path):
    from app.recovery import autosave_text, read_autosave

    scene = load_scene(_relative_scene(tmp_path))
    p = tmp_path / "elsewhere" / "autosave-1.json"
    p.parent.mkdir()
    p.write_text(autosave_text(scene, tmp_path / "sub" / "scene.json"))
    again, original = read_autosave(p)
    assert original == tmp_path / "sub" / "scene.json"
    assert Path(again.find("m").source) == tmp_path / "sub" / "ico.ply"


def test_the_recovery_prompt_names_the_document(qapp, tmp_path):
    from app.main import recovery_question
    from app.recovery import autosave_origin, autosave_text

    scene = load_scene(_relative_scene(tmp_path))
    p = tmp_path / "autosave-7.json"
    p.write_text(autosave_text(scene, tmp_path / "sub" / "scene.json"))
    assert autosave_origin(p) == tmp_path / "sub" / "scene.json"
    q = recovery_question(p, autosave_origin(p))
    assert "scene.json" in q and "autosave-7" not in q
    p.write_text(autosave_text(scene, None))
    assert autosave_origin(p) is None and "untitled" in recovery_question(p, None)
    # opened on another file or example, the prompt says a restore replaces it (a Yes replaced
    # example:1e-drift with the recovered shapes without a word; found in the new-user trial)
    q = recovery_question(p, None, "Example shapes", "example:1e-drift")
    assert "in place of example:1e-drift" in q and "Example shapes" in q
    assert "in place of" not in recovery_question(p, None, "Example shapes")


def test_an_unsaved_example_recovers_under_its_name(qtbot, win):
    """The startup Example 6, edited and killed, came back as "an untitled scene" / Untitled."""
    from app.main import offer_recovery, recovery_question
    from app.mainwindow import MainWindow
    from app.recovery import autosave_origin, autosave_title

    assert win.windowTitle().startswith("Example 6")
    win.doc.add_node(win.doc.scene.root, Group("Added"))
    assert win.recovery.autosave(wait=True)
    crashed = win.recovery.path.with_name("autosave-999995.json")
    win.recovery.path.rename(crashed)
    assert autosave_title(crashed) == "Example 6" and autosave_origin(crashed) is None
    assert "Example 6" in recovery_question(crashed, None, "Example 6")
    other = MainWindow()
    qtbot.addWidget(other)
    other.ask_restore = lambda f: True
    other.open_example("1j")  # whatever the new window shows first
    offer_recovery(other)
    assert other.windowTitle().replace("[*]", "").startswith("Example 6") and other.doc.modified
    assert any(n.name == "Added" for n in other.doc.scene.nodes)
    other.doc.undo_stack.setClean()
    other.close()
