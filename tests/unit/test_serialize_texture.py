"""Scene file version 2: texture nodes and a geometry's own texture save and load, images by
path relative to the scene file or embedded; a broken image loads with a warning; version 1 loads."""

import base64
import json
import os
import shutil

import pytest
from texture_values import png_bytes, texture_fields_equal, varied_texture, varied_values

from renderer import imaging
from renderer.scene import (
    Geometry,
    Group,
    Scene,
    SceneFormatError,
    Texture,
    dumps,
    fields_of,
    load_scene,
    loads,
    save_scene,
    texfile,
)


def _write_png(path, seed=0):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(png_bytes(4, 2, seed))
    return path


def _textured_scene(folder):
    """A texture node shared by two parents, a file texture, an embedded one, an own texture."""
    root = Group("Root")
    shared = Texture(**varied_values(1))
    root.add_child(shared).add_child(Geometry("cube", "under shared"))
    second = root.add_child(Group("Second parent"))
    second.add_child(shared)
    filetex = root.add_child(Texture("brick", **{k: v for k, v in varied_values(2).items()
                                                 if k not in ("embed", "name")}, embed=False))
    filetex.set_image(str(_write_png(folder / "img" / "brick.png", 2)))
    filetex.add_child(Geometry("sphere", "bricked"))
    emb = root.add_child(Texture("photo", embed=True))
    emb.set_image(str(_write_png(folder / "photo.png", 3)))
    emb.add_child(Geometry("cone"))
    g = root.add_child(Geometry("torus", "own"))
    own = Texture(**{**varied_values(4), "embed": False})
    own.set_image(str(folder / "img" / "brick.png"))
    g.texture = own
    return Scene(root), shared, filetex, emb, g


def test_every_texture_field_saves_and_loads_equal(tmp_path):
    root = Group("Root")
    textures = [varied_texture(seed) for seed in range(6)]
    for t in textures:
        root.add_child(t).add_child(Geometry("cube"))
    holders = []
    for seed in range(6, 10):
        g = root.add_child(Geometry("sphere", f"g{seed}"))
        g.texture = varied_texture(seed)
        holders.append(g)
    scene = Scene(root)
    save_scene(scene, tmp_path / "s.json")
    again = load_scene(tmp_path / "s.json")
    assert dumps(again) == dumps(scene)
    for t in textures:
        t2 = again.find(t.id)
        assert isinstance(t2, Texture) and texture_fields_equal(t, t2) == []
    for g in holders:
        g2 = again.find(g.id)
        assert g2.texture is not None and texture_fields_equal(g.texture, g2.texture) == []
        assert g2.texture._owner is g2
    assert set(varied_values(0)) == set(fields_of(Texture))  # the helper varies every field


def test_images_are_saved_relative_to_the_scene_and_embedded_on_request(tmp_path):
    scene, shared, filetex, emb, g = _textured_scene(tmp_path / "a")
    save_scene(scene, tmp_path / "a" / "scene.json")
    data = json.loads((tmp_path / "a" / "scene.json").read_text())
    assert data["version"] == 2
    by_id = {n["id"]: n for n in data["nodes"]}
    assert by_id[filetex.id]["image"] == "img/brick.png" and "data" not in by_id[filetex.id]
    assert by_id[emb.id]["image"] == "photo.png"
    assert base64.b64decode(by_id[emb.id]["data"]) == (tmp_path / "a" / "photo.png").read_bytes()
    assert by_id[g.id]["texture"]["image"] == "img/brick.png"
    assert by_id[shared.id]["image"] == "builtin:checkerboard" and "data" not in by_id[shared.id]
    assert by_id[scene.root.children[0].children[0].id].get("texture") is None

    # move the whole folder: references follow the scene file; the embedded image needs no file
    shutil.move(tmp_path / "a", tmp_path / "b")
    (tmp_path / "b" / "photo.png").unlink()
    warnings = []
    again = load_scene(tmp_path / "b" / "scene.json", warnings=warnings)
    assert warnings == []
    assert again.find(filetex.id).image == str(tmp_path / "b" / "img" / "brick.png")
    assert again.find(g.id).texture.image == str(tmp_path / "b" / "img" / "brick.png")
    e2 = again.find(emb.id)
    assert e2.embed and e2.data == png_bytes(4, 2, 3) and e2.error is None
    assert e2.resolve().width == 4 and e2.resolve().height == 2
    assert len(again.find(shared.id).parents) == 2  # a shared texture node stays one node
    save_scene(again, tmp_path / "b" / "again.json")
    assert load_scene(tmp_path / "b" / "again.json").find(emb.id).data == png_bytes(4, 2, 3)


def test_a_missing_or_corrupt_image_loads_with_the_placeholder_and_one_warning_each(tmp_path):
    scene, shared, filetex, emb, g = _textured_scene(tmp_path)
    save_scene(scene, tmp_path / "scene.json")
    (tmp_path / "img" / "brick.png").write_bytes(b"not a png at all")  # filetex and g's own
    text = (tmp_path / "scene.json").read_text()
    warnings = []
    again = load_scene(tmp_path / "scene.json", warnings=warnings)
    assert len(warnings) == 2 and all("\n" not in w for w in warnings)
    assert all(w.startswith(str(tmp_path / "scene.json")) for w in warnings)
    assert any("(brick) texture" in w for w in warnings)
    assert any("(own) own texture" in w for w in warnings)
    for t in (again.find(filetex.id), again.find(g.id).texture):
        assert t.error and t.resolve().pixels.tobytes() == imaging.placeholder().pixels.tobytes()
    assert again.find(emb.id).error is None
    # the file loads (and saves) as it was: the broken reference is kept, not dropped
    assert dumps(again, tmp_path) == dumps(scene, tmp_path)
    (tmp_path / "img" / "brick.png").unlink()
    warnings = []
    load_scene(tmp_path / "scene.json", warnings=warnings)
    assert len(warnings) == 2 and all("does not exist" in w for w in warnings)
    # the missing file is named as the scene file names it, with its folder
    assert all("'img/brick.png'" in w for w in warnings), warnings
    assert load_scene(tmp_path / "scene.json") is not None  # callers without a list still work
    assert (tmp_path / "scene.json").read_text() == text


def test_an_image_that_is_a_fifo_or_not_an_image_is_refused_without_opening_it(tmp_path):
    os.mkfifo(tmp_path / "pipe.png")
    (tmp_path / "notes.txt").write_text("hello")
    nodes = [{"id": "r", "kind": "group", "children": ["a", "b"]},
             {"id": "a", "kind": "texture", "name": "pipe", "image": "pipe.png"},
             {"id": "b", "kind": "texture", "name": "notes", "image": "notes.txt"}]
    warnings = []
    scene = loads(json.dumps({"format": "frustum-scene", "version": 2, "root": "r", "nodes": nodes}),
                  tmp_path, "f.json", warnings=warnings)
    assert len(warnings) == 2
    assert "FIFO" in warnings[0] and "unknown image type .txt" in warnings[1]
    assert scene.find("a").error and scene.find("a").resolve().name == "placeholder"


def test_an_image_inside_a_mesh_file_is_saved_with_its_bytes_even_when_not_embedded(tmp_path):
    t = Texture("glb image", image=str(tmp_path / "model.glb") + "#image0", embed=False)
    t.attach_data(png_bytes(2, 2, 7))
    root = Group("Root")
    root.add_child(t).add_child(Geometry("cube"))
    save_scene(Scene(root), tmp_path / "s.json")
    d = json.loads((tmp_path / "s.json").read_text())["nodes"][1]
    assert d["image"] == "model.glb#image0" and "data" in d
    warnings = []
    t2 = load_scene(tmp_path / "s.json", warnings=warnings).find(t.id)
    assert warnings == [] and not t2.embed and t2.data == png_bytes(2, 2, 7)
    assert t2.image == str(tmp_path / "model.glb") + "#image0" and t2.error is None


def test_a_version_1_file_still_loads(tmp_path):
    text = """{"format": "frustum-scene", "version": 1, "settings": {"clear_color": [0.0, 0.0, 0.0, 1.0]},
"root": "r", "active_camera": null,
"nodes": [
{"id": "r", "kind": "group", "name": "Root", "visible": true, "children": ["m"]},
{"id": "m", "kind": "material", "name": "Brass", "visible": true, "diffuse": [0.7, 0.5, 0.2, 1.0],
 "children": ["g"]},
{"id": "g", "kind": "geometry", "name": "Ball", "visible": true, "color": [1.0, 1.0, 1.0, 1.0],
 "primitive": "sphere", "params": {"radius": 2.0}, "material": null, "children": []}
]}
"""
    (tmp_path / "old.json").write_text(text)
    scene = load_scene(tmp_path / "old.json")
    ball = scene.find("g")
    assert ball.params["radius"] == 2.0 and ball.texture is None and ball.material is None
    assert scene.find("m").diffuse == (0.7, 0.5, 0.2, 1.0)
    assert json.loads(dumps(scene))["version"] == 2
    assert dumps(loads(dumps(scene))) == dumps(scene)


def _one(node, **top):
    d = {"format": "frustum-scene", "version": 2, "root": "r",
         "nodes": [{"id": "r", "kind": "group", "children": ["t"]}, {"id": "t", **node}]}
    d.update(top)
    return json.dumps(d)


_B64 = base64.b64encode(png_bytes()).decode()


@pytest.mark.parametrize("node, message", [
    ({"kind": "texture", "min_filter": "trilinear"}, r"nodes\[1\].*min_filter.*not one of"),
    ({"kind": "texture", "wrap": "repeat"}, r"nodes\[1\].*unknown field 'wrap'"),
    ({"kind": "texture", "image": "builtin:nope"}, r"nodes\[1\].*no built-in image 'nope'"),
    ({"kind": "texture", "image": 7}, r"nodes\[1\].*image.*file path"),
    ({"kind": "texture", "image": "a.png", "data": 12}, r"nodes\[1\].*'data' must be a base64"),
    ({"kind": "texture", "image": "a.png", "data": "@@@@"}, r"nodes\[1\].*not valid base64"),
    ({"kind": "texture", "image": "a.png", "data": ""}, r"nodes\[1\].*'data' is empty"),
    ({"kind": "texture", "data": _B64}, r"nodes\[1\].*built-in image"),
    ({"kind": "texture", "rgb_sources": ["texture"]}, r"nodes\[1\].*rgb_sources.*expected 3"),
    ({"kind": "geometry", "primitive": "cube", "texture": 5}, r"nodes\[1\].*'texture' must be an object"),
    ({"kind": "geometry", "primitive": "cube", "texture": {"rgb_scale": 3}},
     r"nodes\[1\].*texture.*scale must be 1, 2 or 4"),
    ({"kind": "geometry", "primitive": "cube", "texture": {"image": "a.png", "data": "x!"}},
     r"nodes\[1\].*texture.*not valid base64"),
])
def test_bad_texture_entries_are_refused_naming_the_node_and_field(node, message, tmp_path):
    with pytest.raises(SceneFormatError, match=message) as e:
        loads(_one(node), tmp_path, "f.json")
    assert str(e.value).startswith("f.json: ") and "\n" not in str(e.value)


def test_embedded_data_over_the_limit_is_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(texfile, "MAX_EMBEDDED_IMAGE_BYTES", 30)
    big = base64.b64encode(b"x" * 60).decode()
    with pytest.raises(SceneFormatError, match=r"nodes\[1\].*larger than .* embedded image"):
        loads(_one({"kind": "texture", "image": "a.png", "data": big}), tmp_path, "f.json")


def test_a_newer_version_is_refused_and_warnings_only_come_from_a_loaded_file(tmp_path):
    with pytest.raises(SceneFormatError, match="newer Frustum.*reads up to 2"):
        loads(_one({"kind": "texture"}, version=3), tmp_path, "f.json")
    warnings = []
    with pytest.raises(SceneFormatError, match="not a node"):  # refused: no warnings either
        loads(_one({"kind": "texture", "image": "gone.png"}, root="zz"), tmp_path, "f.json",
              warnings=warnings)
    assert warnings == []
    # a texture that nothing in the scene refers to is dropped, and so are its warnings
    d = json.loads(_one({"kind": "texture", "image": "gone.png"}))
    d["nodes"][0]["children"] = []
    loads(json.dumps(d), tmp_path, "f.json", warnings=warnings)
    assert warnings == []


def test_duplicating_a_texture_node_and_an_own_texture_copies_every_field(tmp_path):
    from renderer.scene.copy import clone

    t = varied_texture(21, image=str(_write_png(tmp_path / "c.png", 5)), data=png_bytes(4, 2, 5))
    g = t.add_child(Geometry("cube", "boxed"))
    g.texture = varied_texture(22)
    copy = clone(t)
    assert copy.id != t.id and texture_fields_equal(copy, t) == []
    g2 = copy.children[0]
    assert g2.id != g.id and texture_fields_equal(g2.texture, g.texture) == []
    assert g2.texture is not g.texture and g2.texture._owner is g2
    assert copy.error is None and copy.resolve().width == 4
