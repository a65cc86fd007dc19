"""glTF import of bad files: one line naming the file and the glTF object, nothing returned.

Each case breaks one thing in a small valid file; ``read_gltf`` must raise ``ValueError`` with
exactly that message (so nothing is returned and nothing half-built escapes)."""

import base64
import json

import numpy as np
import pygltflib
import pytest
from gltf_assets import QUAD, QUAD_TRIS, GltfBuilder

from renderer.interchange import gltf_source
from renderer.interchange.gltf_read import read_gltf


def _valid():
    b = GltfBuilder()
    m = b.mesh(QUAD, QUAD_TRIS)
    b.scene(b.node(name="a", mesh=m, children=[b.node(name="b")]))
    return b


def _broken(tmp_path, edit, name="bad.gltf"):
    b = _valid()
    tree = b.json_tree("bad.bin" if name.endswith(".gltf") else None)
    edit(tree)
    return b.save(tmp_path / name, tree=tree)


def _fails(path, message):
    with pytest.raises(ValueError) as info:
        read_gltf(path)
    assert str(info.value) == message
    assert "\n" not in str(info.value)


def test_the_valid_file_imports(tmp_path):
    assert read_gltf(_broken(tmp_path, lambda t: None)).summary.triangles == 2


@pytest.mark.parametrize(("edit", "message"), [
    (lambda t: t["nodes"][0].update(mesh=9), "bad.gltf: nodes[0].mesh: 9 is out of range"),
    (lambda t: t["nodes"][0].update(children=[5]), "bad.gltf: nodes[0].children[0]: 5 is out of range"),
    (lambda t: t["nodes"][0].update(children=[1]), "bad.gltf: nodes[0]: cycle through nodes[1]"),
    (lambda t: t["nodes"][1].update(children=[1]), "bad.gltf: nodes[1]: cycle through nodes[1]"),
    (lambda t: t["nodes"][0].update(camera=0), "bad.gltf: nodes[0].camera: 0 is out of range"),
    (lambda t: t.update(scene=3), "bad.gltf: scene: 3 is out of range"),
    (lambda t: t["scenes"][0].update(nodes=[7]), "bad.gltf: scenes[0].nodes[0]: 7 is out of range"),
    (lambda t: t["accessors"][0].update(count=1000),
     "bad.gltf: accessors[0]: count 1000 at byteOffset 0 needs 12000 bytes, bufferView 0 has 48"),
    (lambda t: t["accessors"][0].update(byteOffset=40),
     "bad.gltf: accessors[0]: count 4 at byteOffset 40 needs 88 bytes, bufferView 0 has 48"),
    (lambda t: t["accessors"][0].update(componentType=5130),
     "bad.gltf: accessors[0].componentType: 5130 is not a glTF component type"),
    (lambda t: t["accessors"][0].update(type="VEC7"),
     "bad.gltf: accessors[0].type: 'VEC7' is not a glTF accessor type"),
    (lambda t: t["bufferViews"][0].update(byteStride=4),
     "bad.gltf: bufferViews[0].byteStride: 4 is not between the element size 12 and 252"),
    (lambda t: t["bufferViews"][1].update(byteLength=4000),
     "bad.gltf: bufferViews[1]: byteOffset 48 + byteLength 4000 is past the end of buffers[0] (60 bytes)"),
    (lambda t: t["meshes"][0]["primitives"][0]["attributes"].update(POSITION=7),
     "bad.gltf: meshes[0].primitives[0].attributes.POSITION: 7 is out of range"),
    (lambda t: t["meshes"][0]["primitives"][0].update(mode=9),
     "bad.gltf: meshes[0].primitives[0].mode: 9 is not a glTF primitive mode (0 to 6)"),
    (lambda t: t["meshes"][0]["primitives"][0].update(material=2),
     "bad.gltf: meshes[0].primitives[0].material: 2 is out of range"),
    (lambda t: t["meshes"][0]["primitives"][0]["attributes"].update(NORMAL=1),
     "bad.gltf: meshes[0].primitives[0].attributes.NORMAL: has 1 components, expected 3"),
    (lambda t: t["buffers"][0].update(byteLength=6000),
     "bad.gltf: buffers[0]: byteLength 6000 but the data has 60 bytes"),
    (lambda t: t.update(extensionsRequired=["KHR_draco_mesh_compression"]),
     "bad.gltf: extensionsRequired: KHR_draco_mesh_compression is not supported"),
    (lambda t: t["asset"].update(version="1.0"), "bad.gltf: asset.version: '1.0' is not glTF 2.x"),
    (lambda t: t["buffers"][0].update(uri="missing.bin"),
     "bad.gltf: buffers[0].uri: buffer file 'missing.bin' does not exist"),
    (lambda t: t["buffers"][0].update(uri="../outside.bin"),
     None),  # (the message names the folder: checked below)
    (lambda t: t["buffers"][0].update(uri="https://example.com/x.bin"),
     "bad.gltf: buffers[0].uri: buffer file 'https://example.com/x.bin' is a URL; only file names are read"),
    (lambda t: t["buffers"][0].update(uri="data:application/octet-stream,abc"),
     "bad.gltf: buffers[0].uri: a data URI that is not base64"),
])
def test_bad_gltf_files_fail_with_one_line(tmp_path, edit, message):
    path = _broken(tmp_path, edit)
    if message is None:
        message = (f"bad.gltf: buffers[0].uri: buffer file '../outside.bin' is outside the folder "
                   f"{str(tmp_path)!r}")
    _fails(path, message)


def test_an_index_out_of_range_for_the_vertices(tmp_path):
    b = GltfBuilder()
    b.scene(b.node(mesh=b.mesh(QUAD, [0, 1, 9])))
    _fails(b.save(tmp_path / "i.glb"),
           "i.glb: meshes[0].primitives[0].indices: index 9 is out of range for 4 vertices")


def test_a_sparse_index_out_of_range(tmp_path):
    b = GltfBuilder()
    acc = b.accessor(QUAD)
    where = b.view(np.array([8], np.uint32).tobytes())
    b.gltf.accessors[acc].sparse = pygltflib.Sparse(
        count=1, indices=pygltflib.AccessorSparseIndices(bufferView=where, componentType=5125),
        values=pygltflib.AccessorSparseValues(bufferView=b.view(np.zeros(3, np.float32).tobytes())))
    b.gltf.meshes.append(pygltflib.Mesh(primitives=[pygltflib.Primitive(
        attributes=pygltflib.Attributes(POSITION=acc), mode=0)]))
    b.scene(b.node(mesh=0))
    _fails(b.save(tmp_path / "s.glb"),
           "s.glb: accessors[0].sparse.indices: index 8 is out of range for count 4")


def test_a_data_uri_bomb_is_refused_before_it_is_decoded(tmp_path, monkeypatch):
    # a real 3.2 GB URI cannot be in a file under the 512 MB file limit; the same check with a
    # small limit shows the size is computed from the URI's length, before decoding
    monkeypatch.setattr(gltf_source, "MAX_DATA_URI_BYTES", 1024)
    uri = "data:application/octet-stream;base64," + base64.b64encode(b"\0" * 4096).decode()
    _fails(_broken(tmp_path, lambda t: t["buffers"][0].update(uri=uri)),
           "bad.gltf: buffers[0].uri: data URI of 4 KB exceeds the 1 KB limit")
    assert gltf_source.size_text(int(3.2 * 1024 ** 3)) == "3.2 GB"


def test_files_that_are_not_gltf(tmp_path):
    (tmp_path / "x.gltf").write_text("{not json")
    with pytest.raises(ValueError, match=r"^x\.gltf: not a valid glTF file \("):
        read_gltf(tmp_path / "x.gltf")
    (tmp_path / "y.glb").write_bytes(b"PK\3\4 not a glb at all")
    _fails(tmp_path / "y.glb", "y.glb: not a GLB file (no 'glTF' header)")
    (tmp_path / "z.gltf").write_text(json.dumps({"asset": {"version": "2.0"}, "nodes": "many"}))
    _fails(tmp_path / "z.gltf", "z.gltf: nodes: is not a list")
    (tmp_path / "w.gltf").write_text(json.dumps({"asset": {"version": "2.0"}, "nodes": [{}, 3]}))
    _fails(tmp_path / "w.gltf", "w.gltf: nodes[1]: is not an object")
    (tmp_path / "v.gltf").write_text(json.dumps({"nodes": []}))
    _fails(tmp_path / "v.gltf", "v.gltf: asset: is missing")
    (tmp_path / "u.gltf").write_text(json.dumps({"asset": {"version": "2.0"}, "nodes": [{"mesh": "0"}]}))
    _fails(tmp_path / "u.gltf", "u.gltf: nodes[0].mesh: '0' is not an index into meshes")
    _fails(tmp_path / "none.glb", f"mesh file {str(tmp_path / 'none.glb')!r} does not exist")


def test_buffers_that_together_pass_the_limit_are_refused_before_they_are_read(tmp_path, monkeypatch):
    monkeypatch.setattr(gltf_source, "MAX_DECOMPRESSED_BYTES", 100)
    (tmp_path / "one.bin").write_bytes(b"\0" * 60)
    (tmp_path / "two.bin").write_bytes(b"\0" * 60)

    def two_files(t):
        t["buffers"] = [{"uri": "one.bin", "byteLength": 60}, {"uri": "two.bin", "byteLength": 60}]

    _fails(_broken(tmp_path, two_files),
           "bad.gltf: buffers[1]: the buffers come to more than the 100 bytes limit")

    def one_file_twice(t):  # one file named twice is read (and counted) once
        t["buffers"] = [{"uri": "one.bin", "byteLength": 60}, {"uri": "one.bin", "byteLength": 60}]
        t["bufferViews"] = [{"buffer": 1, "byteOffset": 0, "byteLength": 48},
                            {"buffer": 0, "byteOffset": 48, "byteLength": 12}]

    assert read_gltf(_broken(tmp_path, one_file_twice)).summary.triangles == 2


def test_a_truncated_glb_says_so_in_plain_words(tmp_path):
    whole = _valid().save(tmp_path / "whole.glb").read_bytes()
    (tmp_path / "truncated.glb").write_bytes(whole[: len(whole) // 2])
    _fails(tmp_path / "truncated.glb", f"truncated.glb is truncated: its header says "
                                       f"{len(whole)} bytes, the file has {len(whole) // 2}")


def test_a_scene_without_nodes_over_meshes_warns_that_nothing_shows(tmp_path):
    def no_nodes(t):
        t["scenes"] = [{"nodes": []}]
        t["meshes"].append(dict(t["meshes"][0]))

    r = read_gltf(_broken(tmp_path, no_nodes))
    assert list(r.root.children) == []
    assert "bad.gltf: no scene node uses its 2 meshes: nothing to show" in r.warnings

    def mesh_less_nodes(t):
        for n in t["nodes"]:
            n.pop("mesh", None)

    r = read_gltf(_broken(tmp_path, mesh_less_nodes))
    assert "bad.gltf: no scene node uses its 1 mesh" in r.warnings
    assert not [w for w in read_gltf(_broken(tmp_path, lambda t: None)).warnings if "uses its" in w]
