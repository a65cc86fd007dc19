"""File > Import and File > Export driven as a user does (issue 12): the real file dialog filled
in and accepted, the progress dialog's Cancel clicked, files dropped on the window; the imported
subtree in the tree, one undo step, a corrupt file refused in one line with the document as it
was, and ``frustum FILE`` opening a model as a document."""

import numpy as np
import pytest
from PIL import Image
from PySide6.QtCore import QMimeData, QPoint, QPointF, Qt, QTimer, QUrl
from PySide6.QtGui import QDragEnterEvent, QDropEvent
from PySide6.QtWidgets import QApplication, QFileDialog, QPushButton

from renderer.scene import Camera, Geometry, Light, Material, dumps

pytestmark = pytest.mark.timeout(120)

QUADS = ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 3 1 0\nv 2 1 0\n"
         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n")


def two_objects(folder):
    """An OBJ with two objects, each with its own MTL material (one textured)."""
    Image.new("RGB", (4, 4), (40, 200, 40)).save(folder / "leaf.png")
    (folder / "pair.mtl").write_text("newmtl Red\nKd 0.9 0.1 0.1\nKs 0.5 0.5 0.5\nNs 250\n"
                                     "newmtl Leaf\nKd 1 1 1\nmap_Kd leaf.png\nd 0.5\n")
    (folder / "pair.obj").write_text("mtllib pair.mtl\n" + QUADS + "o Brick\nusemtl Red\n"
                                     "f 1 2 3 4\no Leafy\nusemtl Leaf\nf 5/1 6/2 7/3 8/4\n")
    return folder / "pair.obj"


def _fill_file_dialog(qtbot, path):
    """When the File > Import dialog is up, type ``path`` into it and accept it."""
    def fill():
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, QFileDialog):
            QTimer.singleShot(50, fill)
            return
        dlg.selectFile(str(path))
        dlg.accept()

    QTimer.singleShot(50, fill)


def _tree_names(win):
    model = win.tree.model
    out = []

    def walk(parent):
        for r in range(model.rowCount(parent)):
            idx = model.index(r, 0, parent)
            out.append(model.data(idx, Qt.DisplayRole))
            walk(idx)

    from PySide6.QtCore import QModelIndex

    walk(QModelIndex())
    return out


def _import_through_the_menu(qtbot, win, path):
    n = win.doc.undo_stack.count()
    _fill_file_dialog(qtbot, path)
    win.actions["import"].trigger()  # (runs the dialog; the timer fills it in)
    qtbot.waitUntil(lambda: win.doc.undo_stack.count() == n + 1 or bool(win.last_error),
                    timeout=20000)


def test_import_an_obj_with_two_objects_then_undo_removes_both(qtbot, win, tmp_path):
    path = two_objects(tmp_path)
    before = dumps(win.doc.scene)
    _import_through_the_menu(qtbot, win, path)
    assert win.last_error is None
    names = _tree_names(win)
    for name in ("pair", "Red", "Brick", "Leaf", "Leafy"):
        assert name in names, names
    root = win.doc.scene.find(win.selection.current[-1])
    assert root.name == "pair" and root.parents == (win.doc.scene.root,)
    red, leaf = root.children
    assert isinstance(red, Material) and red.diffuse == (0.9, 0.1, 0.1, 1.0)
    assert red.shininess == pytest.approx(32.0)
    assert leaf.diffuse[3] == 0.5 and leaf.children[0].blend is True  # d 0.5: blended
    # the summary: one status-bar line, and the Import window
    line = win.statusBar().currentMessage()
    assert line.startswith("Imported pair.obj: ") and "2 meshes" in line and "1 texture" in line
    assert "\n" not in line
    assert win.import_box.isVisible() and "2 materials" in win.import_box.text()
    win.import_box.close()
    assert win.doc.undo_stack.undoText() == "Import pair.obj"
    win.actions["undo"].trigger()  # Ctrl+Z: the whole import goes
    names = _tree_names(win)
    assert not {"pair", "Brick", "Leafy"} & set(names)
    assert dumps(win.doc.scene) == before
    win.actions["redo"].trigger()
    assert {"Brick", "Leafy"} <= set(_tree_names(win))


def test_import_goes_into_a_selected_group_but_never_inside_an_object(qtbot, win, tmp_path):
    from renderer.scene import Group
    from tests.support.clicks import select_in_tree

    obj = next(n for n in win.doc.scene.nodes if n.kind == "transform")
    select_in_tree(qtbot, win, obj)
    _import_through_the_menu(qtbot, win, two_objects(tmp_path))
    first = next(n for n in win.doc.scene.nodes if n.name == "pair")
    assert first.parents == (win.doc.scene.root,)  # at the root, as Blender imports
    assert "into" not in win.statusBar().currentMessage()
    folder = Group("Imports")
    win.doc.add_node(win.doc.scene.root, folder)
    select_in_tree(qtbot, win, folder)
    (tmp_path / "b").mkdir()
    _import_through_the_menu(qtbot, win, two_objects(tmp_path / "b"))
    second = next(n for n in win.doc.scene.nodes if n.name == "pair" and n is not first)
    assert second.parents == (folder,)  # a group chosen as the container
    assert "into 'Imports'" in win.statusBar().currentMessage()


def test_cancel_adds_nothing(qtbot, win, tmp_path):
    # a mesh big enough that the reader is still parsing when Cancel is clicked
    import trimesh

    big = trimesh.creation.icosphere(subdivisions=6)
    path = tmp_path / "big.obj"
    path.write_text("o Ball\n" + "".join(f"v {x:.5f} {y:.5f} {z:.5f}\n" for x, y, z in big.vertices)
                    + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in big.faces))
    before = dumps(win.doc.scene)
    n = win.doc.undo_stack.count()
    job = win.import_model(path)
    cancel = win.import_progress.findChild(QPushButton)
    assert cancel.text() == "Cancel"
    cancel.click()
    qtbot.waitUntil(lambda: job not in win._jobs, timeout=30000)
    qtbot.wait(50)
    assert win.doc.undo_stack.count() == n and dumps(win.doc.scene) == before
    assert "cancelled" in win.statusBar().currentMessage()
    assert win.last_error is None


def test_a_corrupt_file_is_one_line_and_the_document_is_unchanged(qtbot, win, tmp_path):
    bad = tmp_path / "broken.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\no A\nf 1 2 99\n")
    before = dumps(win.doc.scene)
    n = win.doc.undo_stack.count()
    _import_through_the_menu(qtbot, win, bad)
    assert win.last_error is not None and "broken.obj" in win.last_error
    assert "\n" not in win.last_error
    assert win.statusBar().currentMessage() == win.last_error
    assert win.doc.undo_stack.count() == n and dumps(win.doc.scene) == before
    win.error_box.close()
    bad3 = tmp_path / "broken.3mf"
    bad3.write_bytes(b"PK\x03\x04 not really a zip")
    win.import_model(bad3)
    qtbot.waitUntil(lambda: "broken.3mf" in (win.last_error or ""), timeout=20000)
    assert win.doc.undo_stack.count() == n and dumps(win.doc.scene) == before
    win.error_box.close()


def _drop(win, paths):
    """Files dragged from a file manager and dropped on the middle of the viewport (which takes
    only images: a model file goes on to the window)."""
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(p)) for p in paths])
    vp = win.viewport
    at = QPoint(vp.width() // 2, vp.height() // 2)
    enter = QDragEnterEvent(at, Qt.CopyAction, mime, Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(vp, enter)
    accepted = enter.isAccepted()
    if not accepted:  # (no one takes it: there is no drop)
        return False, None
    drop = QDropEvent(QPointF(at), Qt.CopyAction, mime, Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(vp, drop)
    return accepted, drop.dropAction()


def test_drop_a_model_file_imports_it(qtbot, win, tmp_path):
    import trimesh

    path = two_objects(tmp_path)
    s = trimesh.Scene()
    s.add_geometry(trimesh.creation.box(), node_name="Crate", geom_name="crate",
                   transform=trimesh.transformations.translation_matrix([3, 0, 0]))
    s.graph.update(frame_to="Crate 2", frame_from=s.graph.base_frame, geometry="crate",
                   matrix=trimesh.transformations.translation_matrix([-3, 0, 0]))
    three = tmp_path / "crates.3mf"
    three.write_bytes(trimesh.exchange.threemf.export_3MF(s))
    n = win.doc.undo_stack.count()
    accepted, action = _drop(win, [path, three])
    assert accepted and action == Qt.CopyAction
    qtbot.waitUntil(lambda: win.doc.undo_stack.count() == n + 2, timeout=20000)
    names = _tree_names(win)
    assert {"Brick", "Leafy", "Crate", "Crate 2"} <= set(names)
    crates = next(x for x in win.doc.scene.nodes if x.name == "crates")
    a, b = crates.children
    assert a.children[0] is b.children[0]  # the 3MF's mesh placed twice: one shared Geometry
    # a file of another type is not imported (the viewport offers it to the shape under the
    # cursor as an image, and says why not)
    other = tmp_path / "notes.txt"
    other.write_text("x")
    count = win.doc.undo_stack.count()
    _drop(win, [other])
    qtbot.wait(300)
    assert win.doc.undo_stack.count() == count and not win._jobs


def test_frustum_file_opens_a_model_as_a_document(qtbot, tmp_path):
    from app.main import open_window

    w = open_window(str(two_objects(tmp_path)))
    qtbot.addWidget(w)
    scene = w.doc.scene
    cam = scene.active_camera
    assert isinstance(cam, Camera) and isinstance(cam.children[0], Light)  # framing, head-light
    assert {n.name for n in scene.nodes} >= {"pair", "Brick", "Leafy"}
    assert w.windowTitle().startswith("pair.obj")
    # the framing camera sees all of the model
    view = np.linalg.inv(scene.world_matrix(cam))
    proj = cam.projection_matrix(1.0)
    lo, hi = scene.bounds()
    for corner in [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]:
        clip = proj @ view @ np.array([*corner, 1.0])
        assert np.all(np.abs(clip[:3] / clip[3]) <= 1.0)
    assert not w.doc.modified
    w.close()


def test_export_the_selected_subtree(qtbot, win, tmp_path):
    pytest.importorskip("renderer.interchange.export")
    from tests.support.clicks import select_in_tree

    _import_through_the_menu(qtbot, win, two_objects(tmp_path))
    root = next(n for n in win.doc.scene.nodes if n.name == "pair")
    select_in_tree(qtbot, win, root)
    asked = []

    def ask(node):
        asked.append(node)
        return str(tmp_path / "out" / "pair_again.glb"), True

    (tmp_path / "out").mkdir()
    win.ask_export = ask
    win.actions["export"].trigger()
    assert asked == [root] and (tmp_path / "out" / "pair_again.glb").stat().st_size > 0
    assert "Exported pair to" in win.statusBar().currentMessage()
    # and back: the same parts
    n = win.doc.undo_stack.count()
    win.import_model(tmp_path / "out" / "pair_again.glb")
    qtbot.waitUntil(lambda: win.doc.undo_stack.count() == n + 1 or bool(win.last_error),
                    timeout=20000)
    assert win.last_error is None
    again = win.doc.scene.find(win.selection.current[-1])
    names = {x.name for x in again.walk() if isinstance(x, Geometry)}
    assert {"Brick", "Leafy"} <= names
    # a folder that does not exist: one line, nothing written
    assert not win.export_to(tmp_path / "nowhere" / "x.glb")
    assert "\n" not in win.last_error
    win.error_box.close()


def test_an_import_whose_ids_the_scene_has_gets_fresh_ones(qtbot, win):
    # a Frustum-written glTF keeps its nodes' ids: imported back into the scene it came from,
    # the copies are new nodes (the reader's subtree, added as the worker hands it over)
    from renderer.interchange.result import ImportedScene, ImportSummary
    from renderer.scene import Group

    taken = next(n for n in win.doc.scene.nodes if n.kind == "transform")
    root = Group("again", id=taken.id)
    root.add_child(Geometry("cube", "Cube", id=win.doc.scene.root.id))
    root.add_child(Geometry("sphere", "Ball"))
    n = win.doc.undo_stack.count()
    win._imported(ImportedScene(root, summary=ImportSummary(nodes=3, meshes=2)), "again.glb")
    assert win.doc.undo_stack.count() == n + 1 and win.last_error is None
    assert root in win.doc.scene and root.id != taken.id and win.doc.scene.find(taken.id) is taken
    assert len({x.id for x in win.doc.scene.nodes}) == len(win.doc.scene.nodes)
    win.import_box.close()
    win.actions["undo"].trigger()
    assert root not in win.doc.scene and taken in win.doc.scene


def test_the_export_dialog_offers_the_selected_subtree_and_the_suffixes(qtbot, win, tmp_path):
    from PySide6.QtWidgets import QCheckBox

    node = next(n for n in win.doc.scene.nodes if n.kind == "transform")
    seen = {}

    def fill():
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, QFileDialog):
            QTimer.singleShot(50, fill)
            return
        seen["filters"] = dlg.nameFilters()
        seen["name"] = dlg.selectedFiles()[0]
        check = dlg.findChild(QCheckBox)
        seen["check"] = (check.text(), check.isChecked())
        qtbot.mouseClick(check, Qt.LeftButton, pos=QPoint(8, check.height() // 2))  # (its box)
        dlg.selectNameFilter("STL (*.stl)")
        dlg.selectFile(str(tmp_path / "part"))
        dlg.accept()

    QTimer.singleShot(50, fill)
    path, only = win.ask_export(node)
    assert [f.split("(")[-1] for f in seen["filters"]] == ["*.glb)", "*.gltf)", "*.obj)", "*.stl)",
                                                           "*.ply)"]
    assert seen["name"].endswith("Example 6.glb")
    assert seen["check"] == (f"Selected subtree only ({node.name})", False)
    assert path == str(tmp_path / "part.stl") and only is True
    # with nothing selected there is no check box, and the whole scene goes
    QTimer.singleShot(50, lambda: _cancel_dialog(seen))
    assert win.ask_export(None) == (None, False) and seen["boxes"] == 0


def _cancel_dialog(seen):
    from PySide6.QtWidgets import QCheckBox

    dlg = QApplication.activeModalWidget()
    if not isinstance(dlg, QFileDialog):
        QTimer.singleShot(50, lambda: _cancel_dialog(seen))
        return
    seen["boxes"] = len(dlg.findChildren(QCheckBox))
    dlg.reject()


def test_a_one_mesh_file_adds_just_its_geometry(qtbot, win, tmp_path):
    import trimesh

    path = tmp_path / "knot.stl"
    trimesh.creation.torus(1.0, 0.3).export(path)
    n = win.doc.undo_stack.count()
    win.import_model(path)
    qtbot.waitUntil(lambda: win.doc.undo_stack.count() == n + 1, timeout=20000)
    node = win.doc.scene.find(win.selection.current[-1])
    assert isinstance(node, Geometry) and node.name == "knot" and node.parents == (win.doc.scene.root,)
    assert node.source == str(path.resolve())  # (saved as a reference to the file, as before)
    assert win.statusBar().currentMessage().startswith("Imported knot.stl: 1 node, 1 mesh, ")
    win.import_box.close()
