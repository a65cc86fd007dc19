"""The JSON scene format: round trips, DAG sharing, and files that must be rejected."""

import json

import numpy as np
import pytest

from renderer import math as fm
from renderer.scene import (
    Camera,
    Geometry,
    Group,
    Light,
    Material,
    RenderState,
    Scene,
    SceneFormatError,
    Switch,
    Transform,
    dumps,
    load_scene,
    loads,
    save_scene,
)


def _rich_scene():
    root = Group("Root")
    root.add_child(Light("sun", position=(1, 2, 3, 0)))
    mat = root.add_child(Material.preset("brass"))
    t = mat.add_child(Transform(translation=(2, 0, 0), rotation=(10, 20, 30), shear=(0.1, 0, 0)))
    wheel = Geometry("torus", "wheel", params={"inner": 0.2, "outer": 1.0})
    wheel.get_material().diffuse = (0.89, 0.25, 0.14, 1.0)
    t.add_child(wheel)
    raw = root.add_child(Transform(fm.rotate(30, 1, 1, 0) @ fm.translate(0, 1, 0), name="raw"))
    raw.add_child(wheel)  # shared
    sw = root.add_child(Switch("sw", active=1))
    sw.add_child(Geometry("cube"))
    sw.add_child(Geometry("icosahedron", color=(1, 0, 0, 1)))
    root.add_child(RenderState("wire", polygon_mode="line", fog_mode="exp2"))
    cam = root.add_child(Camera("cam", projection="frustum", left=-2, right=2, near=0.5))
    cam2 = root.add_child(Camera("posed", pose=fm.translate(0, 0, 9)))
    scene = Scene(root)
    scene.settings.clear_color = (1, 1, 1, 1)
    scene.active_camera = cam
    return scene, wheel, cam2


def test_round_trip_is_exact_and_keeps_sharing(tmp_path):
    scene, wheel, cam2 = _rich_scene()
    path = tmp_path / "scene.json"
    save_scene(scene, path)
    again = load_scene(path)
    assert dumps(again) == dumps(scene)
    w2 = again.find(wheel.id)
    assert len(w2.parents) == 2 and w2.material.diffuse == (0.89, 0.25, 0.14, 1.0)
    assert np.allclose(again.world_matrices(w2), scene.world_matrices(wheel))
    assert again.active_camera.id == scene.active_camera.id
    assert np.allclose(again.find(cam2.id).pose, fm.translate(0, 0, 9))
    assert again.settings.clear_color == (1, 1, 1, 1)
    assert not list(tmp_path.glob("*.tmp"))  # the atomic save cleaned up


def test_inline_and_file_meshes(tmp_path):
    import trimesh

    trimesh.creation.box((1, 1, 1)).export(tmp_path / "box.obj")
    from renderer.geometry.load import load_mesh

    root = Group("Root")
    root.add_child(Geometry(mesh=load_mesh(tmp_path / "box.obj"), source=str(tmp_path / "box.obj")))
    root.add_child(Geometry(mesh=trimesh.creation.icosphere(1)))
    scene = Scene(root)
    save_scene(scene, tmp_path / "s.json")
    data = json.loads((tmp_path / "s.json").read_text())
    assert data["nodes"][1]["mesh"] == {"file": "box.obj"}  # relative to the scene file
    again = load_scene(tmp_path / "s.json")
    assert again.root.children[0].mesh.triangle_count == 12
    assert again.root.children[1].mesh.triangle_count == 80


def _minimal(**over):
    d = {"format": "frustum-scene", "version": 1, "root": "r",
         "nodes": [{"id": "r", "kind": "group", "name": "Root", "children": []}]}
    d.update(over)
    return d


@pytest.mark.parametrize(
    "text, message",
    [
        ("{not json", "not valid JSON"),
        ("[1, 2]", "top level must be a JSON object"),
        (json.dumps({"format": "other"}), "not a Frustum scene"),
        (json.dumps(_minimal(version=99)), "newer Frustum"),
        (json.dumps(_minimal(version="1")), "'version' must be"),
        (json.dumps(_minimal(nodes=[])), "'nodes' must be a non-empty list"),
        (json.dumps(_minimal(root="x")), "'root' 'x' is not a node"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "teapot"}])), "unknown node kind"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "group", "children": ["zz"]}])),
         "child id 'zz'"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "group", "children": ["r"]}])), "cycle"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "group"}, {"id": "r", "kind": "group"}])),
         "duplicate id"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "material", "shininess": 500}])),
         r"nodes\[0\].*shininess.*outside"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "transform", "mode": "matrix",
                                     "matrix": [1, 2]}])), "16 numbers"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "geometry", "primitive": "sphere",
                                     "params": {"radius": -1}}])), "radius must be a positive"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "geometry", "mesh": {"file": "gone.obj"}}])),
         "does not exist"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "light", "colour": [1, 1, 1]}])),
         "unknown field 'colour'"),
        (json.dumps(_minimal(nodes=[{"id": "r", "kind": "camera", "near": 0}])), "near must be > 0"),
        (json.dumps(_minimal(settings={"shading": "toon"})), "settings.*not one of"),
        (json.dumps(_minimal(active_camera="r")), "not a camera"),
        ('{"format": "frustum-scene", "version": 1, "x": NaN}', "NaN is not allowed"),
    ],
)
def test_bad_files_are_rejected_with_a_message_naming_the_problem(text, message, tmp_path):
    with pytest.raises(SceneFormatError, match=message):
        loads(text, tmp_path, "f.json")
    with pytest.raises(ValueError):  # a SceneFormatError is a ValueError
        loads(text, tmp_path)


def test_unreadable_and_binary_files(tmp_path):
    with pytest.raises(SceneFormatError, match="does not exist"):
        load_scene(tmp_path / "missing.json")
    (tmp_path / "bin.json").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(SceneFormatError, match="not a text file"):
        load_scene(tmp_path / "bin.json")


def test_failed_save_leaves_the_old_file(tmp_path, monkeypatch):
    scene, *_ = _rich_scene()
    path = tmp_path / "s.json"
    save_scene(scene, path)
    before = path.read_text()
    import renderer.scene.serialize as ser

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(ser.os, "replace", boom)
    scene.root.name = "changed"
    with pytest.raises(ser.FileWriteError, match="cannot save"):
        save_scene(scene, path)
    assert path.read_text() == before
    assert not list(tmp_path.glob(".s.json*"))
