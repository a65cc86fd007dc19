"""Textures in the document's undo model: a geometry's own texture (given, removed, its fields
and its image edited) and a texture node's image come back exactly on undo and redo; Duplicate
and Make unique copy textures and undo removes the copies."""

import pytest
from texture_values import png_bytes

from app.document import Document
from renderer import imaging
from renderer.scene import Geometry, Group, Scene, Texture, dumps, load_scene, save_scene


@pytest.fixture()
def doc(qapp):
    return Document(Scene(Group("Root")))


def _png(path, seed, w=4, h=2):
    path.write_bytes(png_bytes(w, h, seed))
    return str(path)


def _pixels(tex):
    return tex.resolve().pixels.tobytes()


def _undo_all(doc):
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()


def _redo_all(doc):
    while doc.undo_stack.canRedo():
        doc.undo_stack.redo()


def test_giving_removing_and_editing_an_own_texture_undo_exactly(doc, tmp_path):
    g = Geometry("cube", "box")
    doc.add_node(doc.scene.root, g)
    own = Texture("box texture")
    own.set_image(_png(tmp_path / "a.png", 1))
    start = dumps(doc.scene)

    def give(n):
        n.texture = own
    doc.edit(g, give, "Give box its own texture")
    doc.edit(g, lambda n: n.texture.set_fields(wrap_s="clamp_to_edge", offset=(0.5, 0.25)),
             "Edit box texture wrap s, offset")
    doc.edit(g, lambda n: n.texture.set_image(_png(tmp_path / "b.png", 2, 8, 8)), "Image b.png")
    after = dumps(doc.scene)
    assert g.texture is own and own.resolve().width == 8

    doc.undo_stack.undo()  # the image: the old file's bytes and picture come back
    assert own.image == str(tmp_path / "a.png") and own.data == png_bytes(4, 2, 1)
    assert own.resolve().width == 4 and own.error is None
    doc.undo_stack.undo()
    assert own.wrap_s == "repeat" and own.offset == (0.0, 0.0)
    doc.undo_stack.undo()
    assert g.texture is None and own._owner is None and dumps(doc.scene) != after
    doc.undo_stack.undo()
    assert g not in doc.scene
    _redo_all(doc)
    assert g.texture is own and own._owner is g and dumps(doc.scene) == after
    assert own.data == png_bytes(8, 8, 2) and own.resolve().width == 8

    def remove(n):
        n.texture = None
    doc.edit(g, remove, "Remove box's own texture")
    assert g.texture is None
    doc.undo_stack.undo()
    assert g.texture is own and own._owner is g and dumps(doc.scene) == after
    _undo_all(doc)
    assert g not in doc.scene and dumps(doc.scene) != start


def test_a_texture_nodes_image_undo_restores_its_bytes_and_picture(doc, tmp_path):
    t = Texture("brick")
    t.set_image(_png(tmp_path / "a.png", 1))
    doc.add_node(doc.scene.root, t)
    before = _pixels(t)
    doc.edit(t, lambda n: n.set_image(_png(tmp_path / "b.png", 2)), "brick image b.png")
    assert _pixels(t) != before
    doc.undo_stack.undo()
    assert t.image == str(tmp_path / "a.png") and t.data == png_bytes(4, 2, 1)
    assert _pixels(t) == before
    doc.undo_stack.redo()
    assert t.image == str(tmp_path / "b.png") and _pixels(t) == imaging.decode_image(
        png_bytes(4, 2, 2), "b.png").pixels.tobytes()
    # the same file name with other bytes (the file was changed and read again)
    _png(tmp_path / "b.png", 3)
    doc.edit(t, lambda n: n.set_image(str(tmp_path / "b.png")), "brick image b.png again")
    doc.undo_stack.undo()
    assert t.data == png_bytes(4, 2, 2) and t.version > 0


def test_undo_back_to_a_refused_image_never_opens_it(doc, tmp_path, monkeypatch):
    (tmp_path / "notes.txt").write_text("not an image")
    root = Group("Root")
    root.add_child(Texture("bad"))
    save_scene(Scene(root), tmp_path / "s.json")
    p = tmp_path / "s.json"
    p.write_text(p.read_text().replace("builtin:checkerboard", "notes.txt"))
    doc.set_scene(load_scene(p, warnings=[]), p)
    t = doc.scene.root.children[0]
    refusal = t.error
    assert "notes.txt" in refusal
    doc.edit(t, lambda n: n.set_image("builtin:checkerboard"), "bad image")
    assert t.error is None

    def opened(*a, **k):
        raise AssertionError(f"undo opened the refused image {a}")
    monkeypatch.setattr(imaging, "load_image", opened)
    monkeypatch.setattr(imaging, "read_image_file", opened)
    doc.undo_stack.undo()
    assert t.image == str(tmp_path / "notes.txt") and t.error == refusal


def test_duplicate_and_make_unique_copy_textures_and_undo_removes_them(doc, tmp_path):
    root = doc.scene.root
    g = Geometry("sphere", "ball")
    g.texture = Texture("ball texture", embed=True)
    g.texture.set_image(_png(tmp_path / "a.png", 1))
    node = Texture("shared")
    node.set_image(_png(tmp_path / "b.png", 2))
    a, b = Group("a"), Group("b")
    for n in (g, a, b):
        doc.add_node(root, n)
    doc.add_node(a, node)
    doc.instance_node(node, b)
    start = dumps(doc.scene)
    doc.duplicate(root, g)
    copy = root.children[root.children.index(g) + 1]
    assert copy.texture is not None and copy.texture is not g.texture
    assert copy.texture.data is g.texture.data and copy.texture.id != g.texture.id
    doc.make_unique(b, node)
    unique = b.children[0]
    assert unique is not node and unique.data is node.data and unique.image == node.image
    doc.edit(unique, lambda n: n.set_fields(env_mode="decal"), "decal")
    assert node.env_mode == "modulate"
    for _ in range(3):
        doc.undo_stack.undo()
    assert dumps(doc.scene) == start and copy not in doc.scene and unique not in doc.scene
