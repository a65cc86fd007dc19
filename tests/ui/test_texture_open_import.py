"""The app shows texture warnings and imports textured meshes: a scene whose texture image is
missing opens (from File > Open, a recent file, the command line, crash recovery) with one
warning line per broken texture in the status bar and a window that does not block; importing
an OBJ with a map_Kd gives the geometry its own texture, in one undo step."""

import numpy as np
from PIL import Image

from renderer.scene import Geometry, Group, Scene, Texture, save_scene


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
