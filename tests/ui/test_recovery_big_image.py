"""An autosave of a scene whose embedded image is over the scene file's embedded-image limit
(192 MiB; lowered here to keep the test fast) restores, image and all: the autosave keeps such
images in files of their own next to it (``autosave-<pid>.image-<n>.img``), which the
recovery reads back and which go when the autosave goes."""

import numpy as np
import pytest
from PIL import Image
from PySide6.QtGui import QUndoCommand

import renderer.scene.texfile as texfile
from app.document import Document
from renderer.scene import Geometry, Group, Scene, Texture

pytestmark = pytest.mark.timeout(120)
LIMIT = 2000  # bytes: instead of 192 MiB


def _noisy_png(path, seed, size=40):
    rng = np.random.default_rng(seed)
    Image.fromarray(rng.integers(0, 256, (size, size, 3), dtype=np.uint8)).save(path)
    assert path.stat().st_size > LIMIT
    return path.read_bytes()


def _scene(tmp_path):
    big = Texture("big", embed=True)
    big.set_image(str(tmp_path / "big.png"), _noisy_png(tmp_path / "big.png", 1))
    gone = Texture("gone")  # its file is deleted: the bytes it holds are all there is
    gone.set_image(str(tmp_path / "gone.png"), _noisy_png(tmp_path / "gone.png", 2))
    (tmp_path / "gone.png").unlink()
    small = Texture("small", embed=True)
    small.set_image("builtin:checkerboard")
    root = Group("Root")
    root.add_child(big).add_child(Geometry("cube", "Cube"))
    g = root.add_child(Geometry("sphere", "Ball"))
    g.texture = gone
    root.add_child(small)
    return Scene(root), big, gone


def _modified(doc):
    doc.undo_stack.push(QUndoCommand("edit"))
    assert doc.modified


def _texture(scene, name):
    for n in scene.root.walk():
        if isinstance(n, Texture) and n.name == name:
            return n
        if isinstance(n, Geometry) and n.texture is not None and n.texture.name == name:
            return n.texture
    raise AssertionError(name)


def _autosaving(tmp_path, monkeypatch):
    """A modified document of ``_scene`` with images over a small embedded limit, and its
    Recovery: ``(recovery, document, big texture, texture whose file is gone)``."""
    from app.recovery import Recovery

    monkeypatch.setattr(texfile, "MAX_EMBEDDED_IMAGE_BYTES", LIMIT)
    scene, big, gone = _scene(tmp_path)
    doc = Document(scene)
    _modified(doc)
    return Recovery(doc, 0), doc, big, gone


def test_an_autosave_with_an_image_over_the_embedded_limit_restores(qapp, tmp_path, monkeypatch):
    from app.recovery import read_autosave

    rec, _doc, big, gone = _autosaving(tmp_path, monkeypatch)
    assert rec.autosave(wait=True)
    again, original = read_autosave(rec.path)
    assert original is None
    for tex in (big, gone):
        back = _texture(again, tex.name)
        assert back.data == tex.data and back.error is None
        assert np.array_equal(back.resolve().pixels, tex.resolve().pixels)
    assert _texture(again, "big").embed
    assert len(rec.path.read_text()) < 2 * LIMIT + 10_000  # the big bytes are not in the text
    rec.discard()
    assert list(rec.folder.iterdir()) == []  # its image files went with it


def test_side_files_are_written_once_and_dropped_when_no_longer_used(qapp, tmp_path, monkeypatch):
    from app.recovery import read_autosave

    rec, doc, big, gone = _autosaving(tmp_path, monkeypatch)
    rec.autosave(wait=True)
    sides = sorted(p for p in rec.folder.iterdir() if p != rec.path)
    assert len(sides) == 2
    stamps = [p.stat().st_mtime_ns for p in sides]
    _modified(doc)
    rec.autosave(wait=True)  # the same bytes: their files are not written again
    assert [p.stat().st_mtime_ns for p in sides] == stamps
    big.set_image("builtin:checkerboard")
    _modified(doc)
    rec.autosave(wait=True)
    left = sorted(p for p in rec.folder.iterdir() if p != rec.path)
    assert len(left) == 1
    again, _ = read_autosave(rec.path)
    assert _texture(again, "gone").data == gone.data
    assert _texture(again, "big").image == "builtin:checkerboard"
    rec.discard()


def test_a_side_file_name_in_an_autosave_cannot_point_elsewhere(qapp, tmp_path):
    from app.recovery import read_autosave

    p = tmp_path / "autosave-5.json"
    secret = tmp_path / "secret.png"
    _noisy_png(secret, 3)
    node = ('{"id": "t", "kind": "texture", "name": "t", "visible": true, '
            '"image": "x.png", "data_file": "../secret.png", "children": []}')
    p.write_text('{"format": "frustum-scene", "version": 2, "root": "t", "nodes": [' + node + ']}')
    with pytest.raises(ValueError, match="data_file"):
        read_autosave(p)


def test_the_startup_offer_restores_it_and_removes_its_image_files(qtbot, win, tmp_path, monkeypatch):
    from app.main import offer_recovery
    from app.recovery import autosave_text, write_autosave

    monkeypatch.setattr(texfile, "MAX_EMBEDDED_IMAGE_BYTES", LIMIT)
    scene, big, gone = _scene(tmp_path)
    orphan = win.recovery.folder / "autosave-999995.json"  # a process that is gone
    side = {}

    def name(tex):
        side[f"autosave-999995.image-{len(side)}.img"] = tex.data
        return f"autosave-999995.image-{len(side) - 1}.img"

    write_autosave(orphan, autosave_text(scene, None, "Big", side=name), side, {})
    assert len(side) == 2
    errors = []
    win.show_error = lambda title, msg: errors.append(msg)
    win.ask_restore = lambda f: True
    offer_recovery(win)
    assert errors == []
    assert _texture(win.doc.scene, "big").data == big.data
    assert _texture(win.doc.scene, "gone").data == gone.data
    assert not orphan.exists()
    assert not list(win.recovery.folder.glob("autosave-999995*"))


def test_image_files_of_a_dead_process_without_an_autosave_are_cleaned(qapp, tmp_path):
    from app.recovery import Recovery

    first = Recovery(Document(Scene()), 0)
    lone = first.folder / "autosave-999994.image-0.img"  # its autosave is gone
    kept = first.folder / "autosave-999993.image-0.img"  # its autosave may still be restored
    for f in (lone, kept):
        f.write_bytes(b"x")
    (first.folder / "autosave-999993.json").write_text("{}")
    Recovery(Document(Scene()), 0)
    assert not lone.exists() and kept.exists()


def test_a_document_that_outlives_its_recovery_does_not_call_into_it(qapp, tmp_path, monkeypatch):
    """The window (and its Recovery) is deleted while the document lives on: the undo stack
    going clean must not reach the deleted object (its thread pool is gone with it)."""
    import shiboken6

    import app.recovery as recovery

    doc = Document(Scene())
    rec = recovery.Recovery(doc, 0)
    calls = []
    monkeypatch.setattr(recovery, "remove_autosave", lambda path: calls.append(path))
    shiboken6.delete(rec)
    _modified(doc)
    doc.undo_stack.undo()  # clean again
    assert doc.undo_stack.isClean() and calls == []
