"""The app shows texture warnings and imports textured meshes: a scene whose texture image is
missing opens (from File > Open, a recent file, the command line, crash recovery) with one
warning line per broken texture in the status bar and a window that does not block; importing
an OBJ with a map_Kd gives the geometry its own texture, in one undo step."""

import numpy as np
from PIL import Image

from renderer.scene import Geometry, Group, Scene, Texture, dumps, save_scene


def _png(path, w=2, h=2):
    Image.fromarray(np.arange(w * h * 3, dtype=np.uint8).reshape(h, w, 3) * 20).save(path)
    return path


def _broken_scene(folder):
    """A scene with a texture node and a geometry's own texture, both naming gone.png (deleted)."""
    img = _png(folder / "gone.png")
    root = Group("Root")
    node = root.add_child(Texture("brick"))
    node.set_image(str(img))
    node.add_child(Geometry("cube", "boxed"))
    g = root.add_child(Geometry("sphere", "ball"))
    g.texture = Texture("ball texture")
    g.texture.set_image(str(img))
    path = folder / "broken.json"
    save_scene(Scene(root), path)
    img.unlink()
    return path, node.id, g.id


def _check_opened_with_warnings(w, path, node_id, geometry_id):
    assert len(w.last_warnings) == 2
    assert all("gone.png" in line and "\n" not in line for line in w.last_warnings)
    assert "gone.png" in w.statusBar().currentMessage()
    box = w.warning_box
    assert box.isVisible() and not box.isModal()
    assert all(line in box.text() for line in w.last_warnings)
    node = w.doc.scene.find(node_id)  # the scene opened, with its textures
    assert isinstance(node, Texture) and "does not exist" in node.error
    assert "does not exist" in w.doc.scene.find(geometry_id).texture.error
    box.close()


def test_opening_a_scene_whose_texture_image_is_missing_shows_the_warnings(qtbot, win, tmp_path):
    path, node_id, geometry_id = _broken_scene(tmp_path)
    assert win.open_file(path, ask=False)
    assert win.doc.path == path and not win.doc.modified
    assert win.last_error is None  # a warning, not an error: no error dialog
    _check_opened_with_warnings(win, path, node_id, geometry_id)
    # File > Open recent goes the same way
    win.open_example("1j")
    recent = next(a for a in win.recent_menu.actions() if a.text() == "broken.json")
    win.last_warnings = ()
    recent.trigger()
    assert win.doc.path == path
    _check_opened_with_warnings(win, path, node_id, geometry_id)
    # a scene without broken textures gives no warnings
    good = tmp_path / "good.json"
    save_scene(Scene(Group("Root")), good)
    assert win.open_file(good, ask=False) and win.last_warnings == ()


def test_the_command_line_and_crash_recovery_show_the_warnings(qtbot, win, tmp_path):
    from app.main import offer_recovery, open_window

    path, node_id, geometry_id = _broken_scene(tmp_path)
    other = open_window(str(path))
    qtbot.addWidget(other)
    _check_opened_with_warnings(other, path, node_id, geometry_id)
    other.doc.set_fields(other.doc.scene.root, {"name": "Edited root"})
    assert other.recovery.autosave(wait=True)
    crashed = other.recovery.path.with_name("autosave-999999.json")  # as if left by a kill
    other.recovery.path.rename(crashed)
    other.doc.undo_stack.setClean()
    other.close()
    third = type(win)()
    qtbot.addWidget(third)
    third.ask_restore = lambda f: True
    offer_recovery(third)
    assert third.doc.scene.root.name == "Edited root" and third.doc.modified
    _check_opened_with_warnings(third, path, node_id, geometry_id)
    third.doc.undo_stack.setClean()
    third.close()


def _textured_obj(folder, image="tex.png"):
    _png(folder / "tex.png", 4, 2)
    (folder / "quad.mtl").write_text(f"newmtl skin\nKd 1 1 1\nmap_Kd {image}\n")
    (folder / "quad.obj").write_text(
        "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl skin\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")
    return folder / "quad.obj"


def _import(qtbot, win, path):
    """The subtree an import adds (issue 12: the OBJ as a Group of its materials and parts)."""
    n = win.doc.undo_stack.count()
    win.import_mesh(path)
    qtbot.waitUntil(lambda: win.doc.undo_stack.count() == n + 1, timeout=10000)
    return win.doc.scene.find(win.selection.current[-1])


def test_importing_an_obj_with_a_map_kd_gives_its_material_a_texture(qtbot, win, tmp_path):
    obj = _textured_obj(tmp_path)
    start = dumps(win.doc.scene)
    root = _import(qtbot, win, obj)
    (mat,) = root.children
    (tex,) = mat.children
    assert mat.name == "skin" and isinstance(tex, Texture)
    assert tex.image == str(tmp_path / "tex.png") and tex.data == (tmp_path / "tex.png").read_bytes()
    assert tex.error is None and tex.resolve().width == 4
    (node,) = tex.children
    assert node.mesh.uvs is not None
    assert win.last_warnings == () and "1 texture" in win.statusBar().currentMessage()
    assert win.doc.undo_stack.count() == 1
    win.doc.undo_stack.undo()  # one step removes the mesh, its material and its texture
    assert root not in win.doc.scene and dumps(win.doc.scene) == start
    win.doc.undo_stack.redo()
    assert node in win.doc.scene and tex.resolve().width == 4


def test_an_import_whose_texture_image_is_missing_shows_the_note(qtbot, win, tmp_path):
    obj = _textured_obj(tmp_path, image="gone.png")
    root = _import(qtbot, win, obj)
    (node,) = root.children[0].children  # (no Texture node: the image is missing)
    assert node.kind == "geometry" and node.texture is None and node.mesh.uvs is not None
    assert len(win.last_warnings) == 1 and "gone.png" in win.last_warnings[0]
    assert "1 note" in win.statusBar().currentMessage() and "gone.png" in win.import_box.text()
    assert win.import_box.isVisible() and not win.import_box.isModal()
    assert win.last_error is None
    win.import_box.close()


def test_opening_a_mesh_from_the_command_line_shows_its_notes(qtbot, win, tmp_path):
    from app.main import open_window

    obj = _textured_obj(tmp_path, image="gone.png")
    w = open_window(str(obj))
    qtbot.addWidget(w)
    geo = next(n for n in w.doc.scene.nodes if isinstance(n, Geometry))
    assert geo.texture is None and geo.mesh.uvs is not None
    assert len(w.last_warnings) == 1 and "gone.png" in w.last_warnings[0]
    assert "gone.png" in w.statusBar().currentMessage() and w.warning_box.isVisible()
    w.warning_box.close()
    w.doc.undo_stack.setClean()
    w.close()
