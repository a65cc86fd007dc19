"""The file fixes of the new-user trial: embedded-image limits that save and load agree on,
image bytes kept when their file is gone, references into sibling folders, one-name messages."""

import json
import os

import pytest
from texture_values import png_bytes

from renderer.scene import (
    FileWriteError,
    Geometry,
    Group,
    Scene,
    SceneFormatError,
    Texture,
    load_scene,
    loads,
    save_scene,
    texfile,
)
from renderer.scene import serialize as ser


def _scene_json(nodes):
    return json.dumps({"format": "frustum-scene", "version": 2, "root": "r", "nodes": nodes})


# image messages name the bare file, whatever the problem --------------------------------------
def test_image_messages_name_the_bare_file_for_a_fifo_as_for_a_corrupt_file(tmp_path):
    img = tmp_path / "img"
    img.mkdir()
    os.mkfifo(img / "fifo.png")
    (img / "corrupt.png").write_bytes(b"\x89PNG\r\n\x1a\n" + b"junk" * 20)
    nodes = [{"id": "r", "kind": "group", "children": ["a", "b"]},
             {"id": "a", "kind": "texture", "name": "pipe", "image": "img/fifo.png"},
             {"id": "b", "kind": "texture", "name": "bad", "image": "img/corrupt.png"}]
    warnings = []
    loads(_scene_json(nodes), tmp_path, "f.json", warnings=warnings)
    assert len(warnings) == 2
    assert "fifo.png" in warnings[0] and "FIFO" in warnings[0]
    assert "corrupt.png" in warnings[1]
    assert all(str(img) not in w for w in warnings), warnings
    # choosing the FIFO in the inspector (Texture.set_image) says it the same way
    t = Texture()
    with pytest.raises(ValueError) as exc:
        t.set_image(str(img / "fifo.png"))
    assert "fifo.png" in str(exc.value) and str(img) not in str(exc.value)


# 1. what saves, loads: the embedded-image limit -----------------------------------------------
def _embedded_scene(folder, data, name="big photo"):
    (folder / "photo.png").write_bytes(data)
    tex = Texture(name, embed=True)
    tex.set_image(str(folder / "photo.png"))
    root = Group("Root")
    root.add_child(tex).add_child(Geometry("cube"))
    return Scene(root), tex


def test_the_embedded_image_limit_is_what_a_scene_file_can_hold():
    from renderer.scene.limits import MAX_SCENE_FILE_BYTES

    n = texfile.MAX_EMBEDDED_IMAGE_BYTES
    assert (n + 2) // 3 * 4 <= MAX_SCENE_FILE_BYTES  # its base64 fits a file the loader reads
    assert n >= 64 * 2**20 * 2  # and an image the trial saved (100 MB) fits it


def test_an_image_at_the_limit_saves_and_loads_and_one_over_is_refused_before_writing(
        tmp_path, monkeypatch):
    data = png_bytes(8, 8, 1)
    scene, tex = _embedded_scene(tmp_path, data)
    monkeypatch.setattr(texfile, "MAX_EMBEDDED_IMAGE_BYTES", len(data))
    out = tmp_path / "s.json"
    save_scene(scene, out)  # exactly at the limit
    (tmp_path / "photo.png").unlink()
    again = load_scene(out).find(tex.id)
    assert again.data == data and again.error is None
    before = out.read_bytes()
    for limit in (len(data) - 1, len(data) - 2, len(data) - 3):  # (base64 pads to 3 bytes)
        monkeypatch.setattr(texfile, "MAX_EMBEDDED_IMAGE_BYTES", limit)
        with pytest.raises(FileWriteError) as exc:
            save_scene(scene, out)
        msg = str(exc.value)
        assert "\n" not in msg and "'big photo'" in msg and "photo.png" in msg
        assert f"{len(data):,} bytes" in msg and f"{limit:,} bytes limit" in msg
        assert out.read_bytes() == before  # the old file is untouched
        assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
        # and a file holding it (written by an older Frustum) is refused on load, not crashed
        with pytest.raises(SceneFormatError, match="larger than"):
            load_scene(out)


def test_a_scene_file_over_the_file_limit_is_refused_before_writing(tmp_path, monkeypatch):
    data = png_bytes(8, 8, 2)
    scene, _ = _embedded_scene(tmp_path, data)
    out = tmp_path / "s.json"
    out.write_text("old")
    monkeypatch.setattr(ser, "MAX_SCENE_FILE_BYTES", 1000)
    with pytest.raises(FileWriteError, match="larger than the .* a scene file may be"):
        save_scene(scene, out)
    assert out.read_text() == "old"


def test_an_over_limit_embedded_image_names_the_node_once_on_load(tmp_path, monkeypatch):
    monkeypatch.setattr(texfile, "MAX_EMBEDDED_IMAGE_BYTES", 30)
    import base64

    big = base64.b64encode(b"x" * 60).decode()
    nodes = [{"id": "r", "kind": "group", "children": ["t", "g"]},
             {"id": "t", "kind": "texture", "name": "glBindTexture", "image": "a.png", "data": big},
             {"id": "g", "kind": "geometry", "name": "cube", "primitive": "cube",
              "texture": {"image": "b.png", "data": big}}]
    with pytest.raises(SceneFormatError) as exc:
        loads(_scene_json(nodes), tmp_path, "f.json")
    assert str(exc.value).count("nodes[1]") == 1 and "larger than the 30 bytes limit" in str(exc.value)
    del nodes[0]["children"][0], nodes[1]
    with pytest.raises(SceneFormatError) as exc:
        loads(_scene_json(nodes), tmp_path, "f.json")
    assert str(exc.value).count("nodes[1]") == 1 and "texture" in str(exc.value)


# 2. unticking embed when the image file is gone keeps the image ----------------------------------
def test_unembedding_an_image_whose_file_is_gone_keeps_its_bytes_with_one_warning(tmp_path):
    data = png_bytes(4, 4, 3)
    scene, tex = _embedded_scene(tmp_path, data, "photo")
    g = scene.root.add_child(Geometry("sphere", "own"))
    own = Texture("own texture", embed=True)
    own.set_image(str(tmp_path / "photo.png"))
    g.texture = own
    out = tmp_path / "s.json"
    save_scene(scene, out)
    (tmp_path / "photo.png").unlink()
    loaded = load_scene(out)
    t, o = loaded.find(tex.id), loaded.find(g.id).texture
    t.set_fields(embed=False)
    o.set_fields(embed=False)
    warnings = []
    save_scene(loaded, out, warnings=warnings)
    assert len(warnings) == 2 and all("\n" not in w for w in warnings)
    assert "'photo'" in warnings[0] and "photo.png" in warnings[0] and "embed" in warnings[0]
    load_warnings = []
    back = load_scene(out, warnings=load_warnings)
    assert load_warnings == []
    for t2 in (back.find(tex.id), back.find(g.id).texture):
        assert not t2.embed and t2.data == data and t2.error is None
        assert t2.resolve().name != "placeholder"


@pytest.mark.parametrize("what", ["folder", "fifo"])
def test_an_image_file_that_is_no_longer_a_regular_file_keeps_the_bytes(tmp_path, what):
    data = png_bytes(4, 4, 5)
    scene, tex = _embedded_scene(tmp_path, data)
    tex.set_fields(embed=False)
    (tmp_path / "photo.png").unlink()
    if what == "folder":
        (tmp_path / "photo.png").mkdir()
    else:
        os.mkfifo(tmp_path / "photo.png")
    warnings = []
    save_scene(scene, tmp_path / "s.json", warnings=warnings)
    assert len(warnings) == 1
    d = json.loads((tmp_path / "s.json").read_text())["nodes"][1]
    assert d["embed"] is False and "data" in d


def test_unembedding_an_image_whose_file_is_there_writes_only_the_reference(tmp_path):
    scene, tex = _embedded_scene(tmp_path, png_bytes(4, 4, 6))
    tex.set_fields(embed=False)
    warnings = []
    save_scene(scene, tmp_path / "s.json", warnings=warnings)
    d = json.loads((tmp_path / "s.json").read_text())["nodes"][1]
    assert warnings == [] and "data" not in d and d["image"] == "photo.png"


# 3. texture images in sibling folders --------------------------------------------------------
_OBJ = "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n"


def _model_tree(root, image_ref="../textures/good.png"):
    (root / "model").mkdir(parents=True)
    (root / "textures").mkdir()
    (root / "textures" / "good.png").write_bytes(png_bytes(4, 4, 11))
    (root / "model" / "box.obj").write_text(_OBJ)
    (root / "model" / "box.mtl").write_text(f"newmtl a\nKd 1 1 1\nmap_Kd {image_ref}\n")
    return root / "model" / "box.obj"


def test_an_obj_whose_map_kd_is_in_a_sibling_folder_imports_textured(tmp_path):
    from renderer.scene.model import load_model

    model = load_model(_model_tree(tmp_path))
    assert model.warnings == ()
    assert model.mesh.triangle_count == 1 and model.texture is not None
    assert model.texture.image == str(tmp_path / "textures" / "good.png")
    assert model.texture.data == png_bytes(4, 4, 11) and model.texture.error is None


@pytest.mark.parametrize("what", ["fifo", "device", "folder"])
def test_a_refused_texture_image_imports_the_mesh_with_one_warning(tmp_path, what):
    from renderer.scene.model import load_model

    obj = _model_tree(tmp_path)
    bad = tmp_path / "textures" / "good.png"
    bad.unlink()
    if what == "fifo":
        os.mkfifo(bad)
    elif what == "device":
        os.symlink("/dev/zero", bad)
    else:
        bad.mkdir()
    model = load_model(obj)  # (a FIFO is never opened: this returns at once)
    assert model.mesh.triangle_count == 1 and model.texture is None
    assert len(model.warnings) == 1 and "good.png" in model.warnings[0]
    assert "\n" not in model.warnings[0]


def test_a_scene_names_meshes_and_images_in_sibling_folders(tmp_path):
    _model_tree(tmp_path)
    (tmp_path / "scenes").mkdir()
    tex = Texture("photo")
    tex.set_image(str(tmp_path / "textures" / "good.png"))
    root = Group("Root")
    root.add_child(tex).add_child(Geometry("cube"))
    scene = Scene(root)
    out = tmp_path / "scenes" / "s.json"
    save_scene(scene, out)
    d = json.loads(out.read_text())
    assert d["nodes"][1]["image"] == "../textures/good.png" and "data" not in d["nodes"][1]
    d["nodes"][0]["children"].append("m")
    d["nodes"].append({"id": "m", "kind": "geometry", "name": "box",
                       "mesh": {"file": "../model/box.obj"}})
    out.write_text(json.dumps(d))
    warnings = []
    back = load_scene(out, warnings=warnings)
    assert warnings == []
    t2 = back.find(tex.id)
    assert t2.data == png_bytes(4, 4, 11) and t2.error is None
    assert back.find("m").mesh.triangle_count == 1
