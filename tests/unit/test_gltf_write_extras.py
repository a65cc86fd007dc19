"""glTF export, continued: every node of the examples named in extras.frustum with its kind,
vertex colours, image files, hidden nodes and animators' fields, a subtree's world placement."""

from __future__ import annotations

import math

import numpy as np
import pytest

from renderer.examples import build_example
from renderer.geometry import MeshData
from renderer.interchange.gltf_write import write_gltf
from renderer.scene import Geometry, Group, Scene, Texture, Transform
from tests.support.gltf_validator import validate
from tests.unit.test_gltf_write import _by_name, _frustum, _glb_json, _load


def _csg_operands(scene) -> set:
    out = set()
    for n in scene.nodes:
        if getattr(n, "file_kind", None) == "csg":
            for c in n.children:
                out |= {d.id for d in c.walk()}
    return out


@pytest.mark.parametrize("key", ["1a", "1j", "3b", "6", "6b", "7", "blend", "csg", "shapes",
                                 "textured-model"])
def test_every_node_is_in_the_file_with_its_id_and_kind(tmp_path, key):
    """extras.frustum names every node of the scene (on a glTF node, or on the glTF mesh of a
    geometry its Transform carries), with its kind: what Frustum's importer rebuilds from."""
    scene = build_example(key)
    path = tmp_path / f"{key}.glb"
    write_gltf(scene, path)
    doc = _glb_json(path)
    seen = {}
    for obj in doc["nodes"] + doc.get("meshes", []):
        fr = obj.get("extras", {}).get("frustum")
        if fr is not None:
            seen.setdefault(fr["id"], set()).add(fr["kind"])
    want = {n.id: getattr(n, "file_kind", n.kind) for n in scene.nodes}
    want = {i: k for i, k in want.items() if i not in _csg_operands(scene)}
    assert set(seen) == set(want)
    assert all(seen[i] == {k} for i, k in want.items())


def test_vertex_colours_where_drawn(tmp_path):
    path = tmp_path / "cc.glb"
    write_gltf(build_example("colorcube"), path)
    doc = _load(path)
    prim = doc.meshes[0].primitives[0]
    assert prim.attributes.COLOR_0 is not None
    assert doc.accessors[prim.attributes.COLOR_0].type == "VEC4"


def test_image_files_are_written_unchanged(tmp_path):
    from PIL import Image

    png = tmp_path / "photo.png"
    Image.new("RGB", (4, 2), (200, 10, 10)).save(png)
    bmp = tmp_path / "old.bmp"
    Image.new("RGB", (2, 2), (10, 200, 10)).save(bmp)
    root = Group("Root")
    quad = MeshData([[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 1, 2]], uvs=[[0, 0], [1, 0], [1, 1]])
    root.add_child(Texture("photo", image=str(png))).add_child(Geometry(mesh=quad, name="a"))
    root.add_child(Texture("old", image=str(bmp))).add_child(Geometry(mesh=quad, name="b"))
    out = tmp_path / "out"
    out.mkdir()
    write_gltf(Scene(root), out / "pics.gltf")
    doc = _load(out / "pics.gltf")
    assert sorted(i.uri for i in doc.images) == ["pics_old.png", "pics_photo.png"]
    assert (out / "pics_photo.png").read_bytes() == png.read_bytes()  # PNG as it was
    with Image.open(out / "pics_old.png") as im:  # BMP has no glTF form: re-encoded as PNG
        assert im.format == "PNG" and im.getpixel((0, 0)) == (10, 200, 10)
    assert validate([out / "pics.gltf"])[str(out / "pics.gltf")]["errors"] == 0


def test_hidden_nodes_and_animators_keep_their_fields(tmp_path):
    from renderer.scene import Spin

    root = Group("Root")
    root.add_child(Geometry("cube", "ghost", visible=False))
    spin = root.add_child(Spin("turn", axis=(0, 0, 1), rate=90.0, phase=90.0))
    spin.add_child(Geometry("sphere", "ball"))
    path = tmp_path / "h.glb"
    write_gltf(Scene(root), path)
    doc = _load(path)
    assert _frustum(_by_name(doc, "ghost"))["fields"] == {"visible": False}
    turn = _by_name(doc, "turn")
    assert _frustum(turn)["kind"] == "spin"
    assert _frustum(turn)["fields"]["rate"] == 90.0 and _frustum(turn)["fields"]["phase"] == 90.0
    assert np.allclose(turn.rotation, [0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4)], atol=1e-8)


def test_subtree_keeps_its_world_placement(tmp_path):
    root = Group("Root")
    up = root.add_child(Transform(name="up", translation=(0.0, 2.0, 0.0)))
    part = up.add_child(Transform(name="part", translation=(3.0, 0.0, 0.0)))
    part.add_child(Geometry("cube", "cube"))
    path = tmp_path / "placed.glb"
    write_gltf(Scene(root), path, node=part)
    doc = _load(path)
    top = doc.nodes[doc.scenes[0].nodes[0]]
    assert top.name == "up (world placement)" and top.translation == [0.0, 2.0, 0.0]
    assert [doc.nodes[c].name for c in top.children] == ["part"]
