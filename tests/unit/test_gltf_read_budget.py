"""glTF import budget: every primitive's vertices and indices, of any mode, count against one
per-file limit, and accessors without a bufferView (zeros, free in the file) are bounded by
their total size; both are refused before anything is decoded, in one line naming the file and
the glTF object."""

import base64
import json

import numpy as np
import pytest

from renderer.geometry import limits
from renderer.interchange import gltf_accessors, gltf_primitives
from renderer.interchange.gltf_read import read_gltf

_TRI = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32).tobytes()


def _tree(accessors, primitives):
    uri = "data:application/octet-stream;base64," + base64.b64encode(_TRI).decode()
    return {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0}], "buffers": [{"uri": uri, "byteLength": 36}],
            "bufferViews": [{"buffer": 0, "byteLength": 36}], "accessors": accessors,
            "meshes": [{"primitives": primitives}]}


def _unbacked(count):
    return {"componentType": 5126, "count": count, "type": "VEC3",
            "min": [0, 0, 0], "max": [0, 0, 0]}


def _save(tmp_path, tree, name="bomb.gltf"):
    path = tmp_path / name
    path.write_text(json.dumps(tree))
    return path


def _fails(path, message):
    with pytest.raises(ValueError) as info:
        read_gltf(path)
    assert str(info.value) == message


def test_the_reviews_points_bomb_is_refused_before_it_is_decoded(tmp_path, monkeypatch):
    # 10 point primitives of 5 M zero vertices each: 1.7 kB of JSON that made 762 MB
    tree = _tree([_unbacked(5_000_000) for _ in range(10)],
                 [{"attributes": {"POSITION": i}, "mode": 0} for i in range(10)])
    path = _save(tmp_path, tree)
    assert path.stat().st_size < 2_000
    decoded = []
    monkeypatch.setattr(gltf_accessors.Accessors, "_decode",
                        lambda self, i, normalize: decoded.append(i))
    _fails(path, "bomb.gltf: accessors[4]: the accessors without a bufferView come to more "
                 "than the 256 MB limit")
    assert decoded == []


@pytest.mark.parametrize("mode", [0, 1, 3, 4])
def test_vertices_and_indices_of_every_mode_count_against_one_budget(tmp_path, monkeypatch, mode):
    # four primitives over one 3-vertex accessor, each with 3 indices: 6 elements each
    monkeypatch.setattr(gltf_primitives, "MAX_MESH_ELEMENTS", 20)
    acc = [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0]},
           {"componentType": 5121, "count": 3, "type": "SCALAR"}]
    prims = [{"attributes": {"POSITION": 0}, "indices": 1, "mode": mode} for _ in range(4)]
    _fails(_save(tmp_path, _tree(acc, prims)),
           "bomb.gltf: meshes[0].primitives[3]: the primitives declare more than the limit of "
           "20 vertices and indices")
    ok = _save(tmp_path, _tree(acc, prims[:3]), "ok.gltf")
    assert read_gltf(ok).summary is not None


def test_unbacked_accessors_count_once_however_many_primitives_use_them(tmp_path, monkeypatch):
    monkeypatch.setattr(gltf_accessors, "MAX_UNBACKED_BYTES", 100)
    acc = [_unbacked(8)]  # 96 bytes
    prims = [{"attributes": {"POSITION": 0}, "mode": 0} for _ in range(3)]
    assert read_gltf(_save(tmp_path, _tree(acc, prims))).summary is not None
    acc = [_unbacked(8), {"componentType": 5126, "count": 8, "type": "VEC2"}]
    prims = [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "mode": 0}]
    _fails(_save(tmp_path, _tree(acc, prims), "uv.gltf"),
           "uv.gltf: accessors[1]: the accessors without a bufferView come to more than the "
           "100 bytes limit")


def test_the_limits_are_documented():
    doc = limits.__doc__
    assert "MAX_MESH_ELEMENTS" in doc and "MAX_UNBACKED_BYTES" in doc
    assert limits.MAX_MESH_ELEMENTS >= 3 * limits.MAX_MESH_TRIANGLES
