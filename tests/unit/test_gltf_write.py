"""glTF export read back with pygltflib: shared meshes written once, names, hierarchy, TRS (two
nodes where a matrix is not one), materials in scope per primitive, samplers, images, alpha and
cull state, lights, cameras, draw modes, extras.frustum, and bad targets refused in one line."""

from __future__ import annotations

import json
import math
import struct

import numpy as np
import pygltflib
import pytest

from bench.gltf_export import shared_s1
from renderer.examples import build_example
from renderer.geometry import MeshData
from renderer.interchange.gltf_write import write_gltf
from renderer.scene import (
    Camera,
    Geometry,
    Group,
    Light,
    Material,
    RenderState,
    Scene,
    Texture,
    Transform,
)
from tests.support.gltf_validator import validate


def _load(path) -> pygltflib.GLTF2:
    return pygltflib.GLTF2.load(str(path))


def _glb_json(path) -> dict:
    """The JSON chunk of a .glb (pygltflib's loader takes 20 s over 10,000 nodes)."""
    data = path.read_bytes()
    (n,) = struct.unpack_from("<I", data, 12)
    return json.loads(data[20:20 + n])


def _by_name(doc, name):
    found = [n for n in doc.nodes if n.name == name]
    assert len(found) == 1, [n.name for n in doc.nodes]
    return found[0]


def _frustum(obj) -> dict:
    return obj.extras["frustum"]


def test_s1_like_shared_mesh_is_written_once(tmp_path):
    """10,000 transforms over one cube: one mesh, 10,000 nodes referencing it, under 2 MB."""
    path = tmp_path / "s1.glb"
    write_gltf(shared_s1(), path)
    doc = _glb_json(path)
    assert len(doc["meshes"]) == 1
    assert len(doc["accessors"]) == 4  # positions, normals, uvs, indices: once
    users = [n for n in doc["nodes"] if "mesh" in n]
    assert len(users) == 10_000 and {n["mesh"] for n in users} == {0}
    assert len({n["extras"]["frustum"]["id"] for n in users}) == 10_000
    assert path.stat().st_size < 2 * 1024 * 1024
    assert validate([path])[str(path)]["errors"] == 0


def _dag_scene():
    root = Group("Root")
    wheel = Geometry("sphere", "wheel", params={"radius": 0.5})
    car = root.add_child(Group("car"))
    for i, x in enumerate((-1.0, 1.0)):
        t = car.add_child(Transform(name=f"axle {i}", translation=(x, 0.0, 0.0)))
        t.add_child(wheel)
    loose = root.add_child(Group("loose"))
    loose.add_child(wheel)  # a third path, under a group: a glTF node of its own
    return Scene(root), wheel


def test_a_node_with_several_parents_is_one_mesh_and_one_id(tmp_path):
    scene, wheel = _dag_scene()
    path = tmp_path / "dag.gltf"
    write_gltf(scene, path)
    doc = _load(path)
    assert len(doc.meshes) == 1 and _frustum(doc.meshes[0])["id"] == wheel.id
    users = [n for n in doc.nodes if n.mesh == 0]
    assert len(users) == 3
    # two transforms carry the mesh themselves; the group's path has a geometry node of its own
    axles = [n for n in users if n.name.startswith("axle")]
    assert len(axles) == 2 and sorted(n.translation for n in axles) == [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    geo = _by_name(doc, "wheel")
    assert _frustum(geo)["id"] == wheel.id and _frustum(geo)["kind"] == "geometry"
    assert _frustum(geo)["primitive"] == "sphere" and _frustum(geo)["params"]["radius"] == 0.5


def test_hierarchy_names_and_kinds(tmp_path):
    scene, _ = _dag_scene()
    path = tmp_path / "h.glb"
    write_gltf(scene, path)
    doc = _load(path)
    root = doc.nodes[doc.scenes[doc.scene].nodes[0]]
    assert root.name == "Root" and _frustum(root)["kind"] == "group"
    assert [doc.nodes[c].name for c in root.children] == ["car", "loose"]
    car = _by_name(doc, "car")
    assert [doc.nodes[c].name for c in car.children] == ["axle 0", "axle 1"]
    assert [_frustum(doc.nodes[c])["kind"] for c in car.children] == ["transform", "transform"]
    assert doc.asset.generator.startswith("Frustum")
    assert _frustum(doc.scenes[0])["root"] == scene.root.id


def test_trs_where_exact_else_split(tmp_path):
    root = Group("Root")
    trs = root.add_child(Transform(name="trs", translation=(1, 2, 3), rotation=(0, 90, 0),
                                   scale=(2, 2, 2)))
    sheared = root.add_child(Transform(name="sheared", shear=(0.5, 0, 0)))
    moved = root.add_child(Transform(name="moved", translation=(0.1, 0.2, 0.3)))
    for t in (trs, sheared, moved):
        t.add_child(Geometry("cube", f"cube in {t.name}"))
    path = tmp_path / "t.gltf"
    write_gltf(Scene(root), path)
    doc = _load(path)
    n = _by_name(doc, "trs")
    assert n.translation == [1.0, 2.0, 3.0] and n.scale == [2.0, 2.0, 2.0] and n.matrix is None
    assert np.allclose(n.rotation, [0.0, math.sin(math.pi / 4), 0.0, math.cos(math.pi / 4)], atol=1e-8)
    assert _frustum(n)["fields"] == {"rotation": [0.0, 90.0, 0.0]}  # the Euler angles, exactly
    s = _by_name(doc, "sheared")  # (no TRS: two nodes, see test_gltf_write_shear)
    assert s.translation is None and s.matrix is None and s.mesh is None
    inner = doc.nodes[s.children[0]]
    assert _frustum(inner) == {"kind": "split", "of": sheared.id} and inner.mesh is not None
    mv = _by_name(doc, "moved")
    assert mv.translation == [0.1, 0.2, 0.3] and "fields" not in _frustum(mv)


def test_material_in_scope_is_resolved_per_primitive(tmp_path):
    root = Group("Root")
    cube = Geometry("cube", "cube")
    red = root.add_child(Material("red", diffuse=(0.8, 0.1, 0.1, 1.0), ambient=(0.8, 0.1, 0.1, 1.0)))
    blue = root.add_child(Material("blue", diffuse=(0.1, 0.1, 0.8, 1.0), ambient=(0.1, 0.1, 0.8, 1.0)))
    red.add_child(Transform(name="left", translation=(-1, 0, 0))).add_child(cube)
    blue.add_child(Transform(name="right", translation=(1, 0, 0))).add_child(cube)
    root.add_child(Geometry("sphere", "own", material=Material("green", diffuse=(0, 1, 0, 1))))
    path = tmp_path / "m.glb"
    write_gltf(Scene(root), path)
    doc = _load(path)

    def colour(node_name):
        mesh = doc.meshes[_by_name(doc, node_name).mesh]
        mat = doc.materials[mesh.primitives[0].material]
        return mat.name, mat.pbrMetallicRoughness.baseColorFactor, _frustum(mat)

    name, base, fr = colour("left")
    assert name == "red" and np.allclose(base, (0.8, 0.1, 0.1, 1.0)) and fr["id"] == red.id
    assert fr["material"]["diffuse"] == [0.8, 0.1, 0.1, 1.0]
    name, base, _ = colour("right")
    assert name == "blue" and np.allclose(base, (0.1, 0.1, 0.8, 1.0))
    # one cube, two materials in scope: two glTF meshes over the same accessors
    left, right = (doc.meshes[_by_name(doc, n).mesh].primitives[0] for n in ("left", "right"))
    assert left.attributes.POSITION == right.attributes.POSITION and left.indices == right.indices
    assert colour("own")[0] == "green"
    assert _frustum(_by_name(doc, "own"))["material"]["diffuse"] == [0, 1, 0, 1]


def test_alpha_and_cull_state(tmp_path):
    root = Group("Root")
    glass = root.add_child(RenderState("glass", blend=True, blend_src="src_alpha",
                                       blend_dst="one_minus_src_alpha", depth_write=False))
    glass.add_child(Geometry("cube", "glass cube"))
    cut = root.add_child(RenderState("cutout", alpha_test="gequal", alpha_ref=0.3, cull="back"))
    cut.add_child(Geometry("cube", "cut cube"))
    root.add_child(Geometry("cube", "plain cube"))
    path = tmp_path / "a.glb"
    write_gltf(Scene(root), path)
    doc = _load(path)

    def mat(name):
        return doc.materials[doc.meshes[_by_name(doc, name).mesh].primitives[0].material]

    assert mat("glass cube").alphaMode == "BLEND" and mat("glass cube").doubleSided is True
    m = mat("cut cube")
    assert m.alphaMode == "MASK" and m.alphaCutoff == pytest.approx(0.3) and m.doubleSided is False
    assert mat("plain cube").alphaMode == "OPAQUE"
    fields = _frustum(_by_name(doc, "glass"))["fields"]
    assert fields == {"blend": True, "blend_src": "src_alpha", "blend_dst": "one_minus_src_alpha",
                      "depth_write": False}


def test_samplers_images_and_texture_transform(tmp_path):
    root = Group("Root")
    tex = root.add_child(Texture("bricks", image="builtin:bricks", wrap_s="mirrored_repeat",
                                 wrap_t="clamp_to_edge", mag_filter="nearest", min_filter="linear",
                                 offset=(0.25, 0.0)))
    quad = MeshData([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 3]],
                    normals=[[0, 0, 1]] * 4, uvs=[[0, 0], [1, 0], [1, 1], [0, 1]], name="quad")
    tex.add_child(Geometry(mesh=quad, name="quad"))
    scene = Scene(root)
    for suffix in (".glb", ".gltf"):
        path = tmp_path / f"tex{suffix}"
        write_gltf(scene, path)
        doc = _load(path)
        assert len(doc.samplers) == 1
        s = doc.samplers[0]
        assert (s.wrapS, s.wrapT, s.magFilter, s.minFilter) == (33648, 33071, 9728, 9729)
        assert len(doc.textures) == 1 and doc.textures[0].sampler == 0 and doc.textures[0].source == 0
        image = doc.images[0]
        if suffix == ".glb":
            assert image.mimeType == "image/png" and image.bufferView is not None
        else:
            assert image.uri == "tex_bricks.png" and (tmp_path / image.uri).read_bytes()[:4] == b"\x89PNG"
        prim = doc.meshes[0].primitives[0]
        info = doc.materials[prim.material].pbrMetallicRoughness.baseColorTexture
        assert info.index == 0
        ext = info.extensions["KHR_texture_transform"]
        assert np.allclose(ext["offset"], [0.25, 0.0]) and "KHR_texture_transform" in doc.extensionsUsed
        # glTF's v runs down the image: TEXCOORD_0 is (s, 1 - t)
        acc = doc.accessors[prim.attributes.TEXCOORD_0]
        view = doc.bufferViews[acc.bufferView]
        blob = doc.binary_blob() if suffix == ".glb" else (tmp_path / "tex.bin").read_bytes()
        uv = np.frombuffer(blob[view.byteOffset:view.byteOffset + view.byteLength], np.float32).reshape(-1, 2)
        assert np.allclose(uv, [[0, 1], [1, 1], [1, 0], [0, 0]])
        assert _frustum(_by_name(doc, "bricks"))["texture"] == 0
        assert validate([path])[str(path)]["errors"] == 0


def test_buffers_are_aligned_and_positions_bounded(tmp_path):
    path = tmp_path / "six.glb"
    write_gltf(build_example("6"), path)
    doc = _load(path)
    for view in doc.bufferViews:
        assert view.byteOffset % 4 == 0 and view.byteStride is None
    for mesh in doc.meshes:
        acc = doc.accessors[mesh.primitives[0].attributes.POSITION]
        view = doc.bufferViews[acc.bufferView]
        p = np.frombuffer(doc.binary_blob()[view.byteOffset:view.byteOffset + view.byteLength],
                          np.float32).reshape(-1, 3)
        assert acc.min == p.min(axis=0).tolist() and acc.max == p.max(axis=0).tolist()
        assert doc.bufferViews[doc.accessors[mesh.primitives[0].indices].bufferView].target == 34963


def test_draw_modes_points_lines_triangles(tmp_path):
    root = Group("Root")
    pos = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    root.add_child(Geometry(mesh=MeshData(pos, [[0], [1], [2]], mode="points"), name="points"))
    root.add_child(Geometry(mesh=MeshData(pos, [[0, 1], [1, 2]], mode="lines"), name="lines"))
    root.add_child(Geometry(mesh=MeshData(pos, [[0, 1, 2]]), name="tri"))
    path = tmp_path / "modes.glb"
    write_gltf(Scene(root), path)
    doc = _load(path)
    modes = {doc.meshes[_by_name(doc, n).mesh].primitives[0].mode for n in ("points", "lines", "tri")}
    assert [doc.meshes[_by_name(doc, n).mesh].primitives[0].mode for n in ("points", "lines", "tri")] \
        == [0, 1, 4] and modes == {0, 1, 4}
    assert validate([path])[str(path)]["errors"] == 0


def test_lights_and_cameras(tmp_path):
    root = Group("Root")
    cam = root.add_child(Camera("eye", fovy=50.0, near=0.5, far=40.0, eye=(0, 0, 5)))
    cam.add_child(Light("head-light", position=(0, 0, 0, 1), quadratic_attenuation=0.25))
    root.add_child(Light("sun", position=(0, 1, 0, 0)))
    root.add_child(Light("off", enabled=False))
    root.add_child(Geometry("cube", "cube"))
    scene = Scene(root)
    scene.active_camera = cam
    path = tmp_path / "lc.gltf"
    notes = write_gltf(scene, path)
    doc = _load(path)
    c = _by_name(doc, "eye")
    gc = doc.cameras[c.camera]
    assert gc.type == "perspective" and gc.perspective.yfov == pytest.approx(math.radians(50.0))
    assert gc.perspective.znear == 0.5 and gc.perspective.zfar == 40.0
    assert c.translation == [0.0, 0.0, 5.0]
    lights = doc.extensions["KHR_lights_punctual"]["lights"]
    head = _by_name(doc, "head-light")
    assert head.extensions["KHR_lights_punctual"]["light"] is not None
    assert lights[head.extensions["KHR_lights_punctual"]["light"]]["type"] == "point"
    assert _by_name(doc, "head-light") in [doc.nodes[i] for i in c.children]  # moves with the camera
    sun = _by_name(doc, "sun")
    assert lights[sun.extensions["KHR_lights_punctual"]["light"]]["type"] == "directional"
    off = _by_name(doc, "off")
    assert not off.extensions and _frustum(off)["fields"] == {"enabled": False}
    assert any("'off'" in n and "disabled" in n for n in notes)
    assert _frustum(doc.scenes[0])["active_camera"] == cam.id
    assert validate([path])[str(path)]["errors"] == 0


def test_lighting_off_is_unlit_with_the_geometry_colour(tmp_path):
    root = Group("Root")
    flat = root.add_child(RenderState("flat", lighting=False))
    flat.add_child(Geometry("cube", "cube", color=(0.2, 0.4, 0.6, 1.0)))
    path = tmp_path / "u.glb"
    write_gltf(Scene(root), path)
    doc = _load(path)
    mat = doc.materials[doc.meshes[0].primitives[0].material]
    assert "KHR_materials_unlit" in mat.extensions and "KHR_materials_unlit" in doc.extensionsUsed
    assert np.allclose(mat.pbrMetallicRoughness.baseColorFactor, (0.2, 0.4, 0.6, 1.0))


def test_subtree_export_keeps_the_state_above_it(tmp_path):
    root = Group("Root")
    red = root.add_child(Material("red", diffuse=(1, 0, 0, 1)))
    part = red.add_child(Transform(name="part", translation=(3, 0, 0)))
    part.add_child(Geometry("cube", "cube"))
    root.add_child(Geometry("sphere", "elsewhere"))
    scene = Scene(root)
    path = tmp_path / "part.glb"
    write_gltf(scene, path, node=part)
    doc = _load(path)
    assert [n.name for n in doc.nodes] == ["part"] and doc.nodes[0].translation == [3.0, 0.0, 0.0]
    assert doc.materials[doc.meshes[0].primitives[0].material].name == "red"


def test_bad_targets_are_one_line_and_write_nothing(tmp_path):
    scene = build_example("6")
    with pytest.raises(ValueError, match=r"\.glb or \.gltf"):
        write_gltf(scene, tmp_path / "x.fbx")
    with pytest.raises(ValueError, match="does not exist") as exc:
        write_gltf(scene, tmp_path / "missing" / "x.gltf")
    assert "\n" not in str(exc.value)
    (tmp_path / "folder.glb").mkdir()
    with pytest.raises(ValueError):
        write_gltf(scene, tmp_path / "folder.glb")
    with pytest.raises(ValueError, match="not in the scene"):
        write_gltf(scene, tmp_path / "y.glb", node=Group("stray"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder.glb"]

