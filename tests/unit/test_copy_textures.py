"""Duplicate and Make unique (``copy.clone``) with textures: a geometry keeps its own texture
(a copy with a new id, the same fields, the same image and bytes), a texture node keeps its
bytes, a refused image stays refused in the copy, and copies are independent of the original."""

import pytest
from texture_values import png_bytes, texture_fields_equal, varied_texture

from renderer import imaging
from renderer.geometry import MeshData
from renderer.scene import Geometry, Group, Material, Scene, Texture, fields_of, load_scene, save_scene
from renderer.scene.copy import clone


def _png(path, seed=0, w=4, h=2):
    path.write_bytes(png_bytes(w, h, seed))
    return path


def _quad():
    return MeshData(positions=[[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
                    indices=[[0, 1, 2], [0, 2, 3]], uvs=[[0, 0], [1, 0], [1, 1], [0, 1]])


def _same_texture(copy, orig):
    assert copy is not orig and copy.id != orig.id
    assert texture_fields_equal(copy, orig) == []
    assert copy.data is orig.data  # the image's bytes are immutable: shared, not re-encoded


@pytest.mark.parametrize("source", [False, True])
def test_a_mesh_geometry_keeps_its_own_texture_and_material(tmp_path, source):
    src = None
    if source:
        import trimesh

        src = tmp_path / "quad.ply"
        trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 1, 2]]).export(src)
    g = Geometry(mesh=_quad(), name="quad", source=src)
    g.color = (0.5, 0.25, 1.0, 1.0)
    g.get_material().set_fields(name="skin", diffuse=(0.1, 0.2, 0.3, 1.0), shininess=7.0)
    g.texture = varied_texture(3, image=str(_png(tmp_path / "t.png", 3)), data=png_bytes(4, 2, 3))
    c = clone(g)
    assert c.id != g.id and c.mesh is g.mesh and c.source == g.source and c.color == g.color
    assert c.texture is not None and c.texture._owner is c
    _same_texture(c.texture, g.texture)
    assert c.texture.error is None and c.texture.resolve().width == 4
    assert c.material is not g.material
    assert all(getattr(c.material, k) == getattr(g.material, k) for k in fields_of(Material))


def test_copies_keep_image_bytes_read_from_a_file_that_is_gone_since(tmp_path):
    """A texture's bytes are read once (the loader, ``set_image``); a copy has them too, so it
    shows the same image even when the file was deleted or replaced after loading."""
    node = Texture("brick", embed=False)
    node.set_image(str(_png(tmp_path / "brick.png", 1, 4, 2)))
    node.add_child(Geometry("cube", "boxed"))
    prim = Geometry("sphere", "ball")
    own = Texture("own", embed=False)
    own.set_image(str(_png(tmp_path / "own.png", 2, 8, 4)))
    prim.texture = own
    (tmp_path / "brick.png").unlink()
    _png(tmp_path / "own.png", 9, 2, 2)  # replaced with another picture
    for orig, copy in ((node, clone(node)), (own, clone(prim).texture)):
        _same_texture(copy, orig)
        assert copy.error is None
        assert copy.resolve().pixels.tobytes() == orig.resolve().pixels.tobytes()


def test_a_refused_image_stays_refused_in_the_copy_and_is_never_opened(tmp_path, monkeypatch):
    (tmp_path / "notes.txt").write_text("not an image type")
    root = Group("Root")
    t = root.add_child(Texture("bad"))
    t.add_child(Geometry("cube"))
    g = root.add_child(Geometry("cone", "cone"))
    g.texture = Texture("bad own")
    save_scene(Scene(root), tmp_path / "s.json")
    text = (tmp_path / "s.json").read_text().replace("builtin:checkerboard", "notes.txt")
    (tmp_path / "s.json").write_text(text)
    warnings = []
    scene = load_scene(tmp_path / "s.json", warnings=warnings)
    assert len(warnings) == 2
    loaded_t, loaded_g = scene.find(t.id), scene.find(g.id)

    def opened(*a, **k):
        raise AssertionError(f"a copy opened the refused image {a}")

    monkeypatch.setattr(imaging, "load_image", opened)
    monkeypatch.setattr(imaging, "read_image_file", opened)
    for orig, copy in ((loaded_t, clone(loaded_t)), (loaded_g.texture, clone(loaded_g).texture)):
        assert copy.error == orig.error and "notes.txt" in copy.error
        assert copy.resolve().pixels.tobytes() == imaging.placeholder().pixels.tobytes()


def test_mark_unusable_lasts_until_the_image_changes():
    t = Texture("t")
    t.mark_unusable("image x.png: is a FIFO,\nnot a regular file")
    assert t.error == "image x.png: is a FIFO, not a regular file"
    t.set_image("builtin:checkerboard")
    assert t.error is None


def test_deep_copies_are_independent(tmp_path):
    g = Geometry("cube", "boxed")
    g.texture = Texture("own", wrap_s="clamp_to_edge")
    g.texture.set_image(str(_png(tmp_path / "a.png", 1)))
    node = Texture("node", embed=True)
    node.set_image(str(_png(tmp_path / "b.png", 2)))
    node.add_child(g)  # the geometry below the texture node, with its own texture
    copy = clone(node)
    cg = copy.children[0]
    assert cg is not g and cg.texture is not g.texture
    cg.texture.set_fields(wrap_s="mirrored_repeat", offset=(0.5, 0.0))
    cg.texture.set_image(str(_png(tmp_path / "c.png", 3, 2, 2)))
    copy.set_fields(env_mode="decal")
    copy.set_image("builtin:checkerboard")
    assert g.texture.wrap_s == "clamp_to_edge" and g.texture.offset == (0.0, 0.0)
    assert g.texture.image == str(tmp_path / "a.png") and g.texture.data == png_bytes(4, 2, 1)
    assert node.env_mode == "modulate" and node.image == str(tmp_path / "b.png")
    assert node.data == png_bytes(4, 2, 2) and node.resolve().width == 4
    cg.texture = None  # removing the copy's own texture leaves the original's
    assert g.texture is not None and g.texture._owner is g


def test_shared_nodes_in_the_subtree_stay_shared_in_the_copy():
    root = Group("Root")
    tex = Texture("shared")
    a, b = root.add_child(Group("a")), root.add_child(Group("b"))
    a.add_child(tex)
    b.add_child(tex)
    c = clone(root)
    assert c.children[0].children[0] is c.children[1].children[0]
    assert c.children[0].children[0] is not tex


def test_a_new_image_name_drops_the_old_images_bytes(tmp_path):
    """Assigning ``image`` (not set_image) used to keep the previous file's bytes, which were
    then decoded under the new name: the old picture under the new file's name."""
    from PIL import Image

    from renderer.scene import Texture

    red, blue = tmp_path / "red.png", tmp_path / "blue.png"
    Image.new("RGB", (4, 4), (255, 0, 0)).save(red)
    Image.new("RGB", (4, 4), (0, 0, 255)).save(blue)
    t = Texture("t")
    t.set_image(str(red))
    assert t.data is not None and tuple(t.resolve().pixels[0, 0]) == (255, 0, 0)
    t.set_fields(image=str(blue))
    assert t.data is None and tuple(t.resolve().pixels[0, 0]) == (0, 0, 255)
    t.image = str(red)
    assert tuple(t.resolve().pixels[0, 0]) == (255, 0, 0)
