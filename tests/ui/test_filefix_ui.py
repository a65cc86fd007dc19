"""File fixes of the new-user trial that need the main window."""

from PySide6.QtWidgets import QMessageBox


def test_unsaved_changes_dialog_names_the_document_as_the_title_does(qtbot, win, monkeypatch):
    win.open_example("7")
    win.doc.set_fields(win.doc.scene.root, {"name": "dirty"})
    assert win.windowTitle().startswith("Example 7")
    seen = []

    def fake_exec(box):
        seen.append(box.text())
        return QMessageBox.Cancel

    monkeypatch.setattr(QMessageBox, "exec", fake_exec)
    del win.ask_save_changes  # the real dialog (the fixture replaced it)
    assert win.ask_save_changes() == "cancel"
    assert seen == ["Example 7 has unsaved changes. Save them first?"]
    win.ask_save_changes = lambda: "discard"


def test_saving_a_texture_whose_image_file_is_gone_keeps_it_and_says_so(qtbot, win, tmp_path):
    from texture_values import png_bytes

    from renderer.scene import Geometry, Texture, load_scene

    data = png_bytes(4, 4, 9)
    (tmp_path / "photo.png").write_bytes(data)
    tex = Texture("photo", embed=True)
    tex.set_image(str(tmp_path / "photo.png"))
    tex.add_child(Geometry("cube"))
    win.doc.scene.root.add_child(tex)
    out = tmp_path / "s.json"
    assert win._save_to(out)
    (tmp_path / "photo.png").unlink()
    assert win.open_file(str(out), ask=False)
    t = win.doc.scene.find(tex.id)
    win.doc.set_fields(t, {"embed": False})
    assert win._save_to(out)
    msg = win.statusBar().currentMessage()
    assert "photo.png" in msg and "embed" in msg and "\n" not in msg
    assert len(win.last_warnings) == 1
    back = load_scene(out).find(tex.id)
    assert not back.embed and back.data == data
