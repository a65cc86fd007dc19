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
