"""Transforms whose matrix is not translation * rotation * scale, exported to glTF.

glTF nodes are TRS (or a matrix that must decompose to one), so a sheared, a rotate-after-
non-uniform-scale, a mirrored non-TRS and a projective Transform are each written as two nested
nodes from the SVD of the matrix (the projective row left out, with a note).  Each file passes
the Khronos validator with no errors, every mesh node's composed glTF world matrix is Frustum's
world matrix, and Frustum's reader folds the two nodes back into the one Transform, with the
same matrix and fields."""

from __future__ import annotations

import json

import numpy as np
import pygltflib
import pytest

from renderer import math as fm
from renderer.interchange.gltf_read import read_gltf
from renderer.interchange.gltf_write import write_gltf
from renderer.scene import Geometry, Group, Scene, Transform
from renderer.scene.serialize import _field_values
from tests.support.gltf_validator import validate


def _matrix_transform(m, name):
    t = Transform(name=name)
    t.mode = "matrix"
    t.matrix = np.asarray(m, dtype=np.float64)
    return t


def _shear():
    # (the Khronos validator checks NODE_MATRIX_NON_TRS only on matrices without a translation)
    return Transform(name="sheared", shear=(0.5, 0.0, 0.0))


def _shear_rotated():
    return Transform(name="sheared and turned", translation=(1.0, 2.0, 3.0),
                     rotation=(10.0, 20.0, 30.0), rotation_order="ZYX", shear=(0.5, 0.25, -0.3))


def _other_order():
    """Rotation applied after a non-uniform scale in the other order (S first: ``TSR``)."""
    return Transform(name="other order", translation=(0.5, 0.0, -1.0), rotation=(0.0, 0.0, 40.0),
                     scale=(1.0, 3.0, 0.5), order="TSR")


def _mirrored():
    m = fm.rotate(30.0, 0.0, 0.0, 1.0) @ fm.scale(-1.0, 2.0, 1.0) @ fm.rotate(50.0, 1.0, 1.0, 0.0)
    return _matrix_transform(m, "mirrored")


def _projective():
    m = np.eye(4)
    m[0, 1] = 0.3  # (a shear too, so the affine part is split)
    m[3, 1] = -0.5  # a planar-shadow-like bottom row
    return _matrix_transform(m, "shadow")


CASES = {"shear": _shear, "shear_rotated": _shear_rotated, "other_order": _other_order, "mirrored": _mirrored,
         "projective": _projective}


def _scene(t):
    root = Group("root")
    root.add_child(t)
    t.add_child(Geometry("cube", "cube"))
    return Scene(root)


def _local(n) -> np.ndarray:
    if n.matrix is not None:
        return np.array(n.matrix, dtype=np.float64).reshape(4, 4).T
    m = np.eye(4)
    if n.rotation is not None:
        x, y, z, w = n.rotation
        m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    if n.scale is not None:
        m[:3, :3] = m[:3, :3] * np.asarray(n.scale)
    if n.translation is not None:
        m[:3, 3] = n.translation
    return m


def _mesh_worlds(path) -> list[np.ndarray]:
    """The composed world matrices of the glTF's mesh nodes, as another reader composes them."""
    doc = pygltflib.GLTF2().load(str(path))
    out = []
    stack = [(i, np.eye(4)) for i in doc.scenes[doc.scene].nodes]
    while stack:
        i, parent = stack.pop()
        n = doc.nodes[i]
        w = parent @ _local(n)
        if n.mesh is not None:
            out.append(w)
        stack.extend((c, w) for c in n.children or [])
    return out


def _affine(m):
    m = np.array(m, dtype=np.float64)
    m[3] = (0.0, 0.0, 0.0, 1.0)
    return m


def _one_transform(imported, name):
    found = [n for n in imported.root.walk() if isinstance(n, Transform) and n.name == name]
    assert len(found) == 1, [n.name for n in imported.root.walk()]
    return found[0]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("shear")
    out = {}
    for key, make in CASES.items():
        t = make()
        scene = _scene(t)
        path = folder / f"{key}.glb"
        notes = write_gltf(scene, path)
        out[key] = (scene, t, path, notes)
    # a subtree under a sheared parent: the world-placement node is not a TRS either
    root = Group("root")
    parent = root.add_child(_shear())
    part = parent.add_child(Transform(name="part", translation=(0.0, 1.0, 0.0), scale=(2.0, 1.0, 1.0)))
    part.add_child(Geometry("sphere", "ball"))
    scene = Scene(root)
    path = folder / "subtree.gltf"
    out["subtree"] = (scene, part, path, write_gltf(scene, path, node=part))
    return out


@pytest.fixture(scope="module")
def reports(files):
    found = validate([f[2] for f in files.values()])
    return {k: found[str(f[2])] for k, f in files.items()}


@pytest.mark.parametrize("key", [*CASES, "subtree"])
def test_passes_the_validator(reports, key):
    r = reports[key]
    assert r["errors"] == 0, r["messages"]


@pytest.mark.parametrize("key", [*CASES, "subtree"])
def test_mesh_worlds_are_frustums(files, key):
    scene, t, path, _notes = files[key]
    geo = t.children[0]
    want = scene.world_matrix(geo)
    if key == "projective":
        want = _affine(want)  # (glTF has no projective node: the affine part is written)
    got = _mesh_worlds(path)
    assert len(got) == 1
    np.testing.assert_allclose(got[0], want, atol=1e-12)


@pytest.mark.parametrize("key", [*CASES, "subtree"])
def test_frustum_round_trip_gives_one_transform(files, key):
    _scene_, t, path, _notes = files[key]
    back = _one_transform(read_gltf(path), t.name)
    assert back.id == t.id
    assert _field_values(back) == _field_values(t)
    np.testing.assert_allclose(back.local_matrix, t.local_matrix, atol=1e-12)
    assert [c.name for c in back.children] == [c.name for c in t.children]


def test_the_split_nodes_compose_to_the_matrix(files):
    """Two nodes (an outer TRS, an inner rotation marked ``split``), the inner one carrying
    the mesh; a mirror's sign is in the outer scale."""
    for key in ("shear", "shear_rotated", "other_order", "mirrored"):
        _s, t, path, _n = files[key]
        doc = pygltflib.GLTF2().load(str(path))
        outer = next(n for n in doc.nodes if n.name == t.name)
        assert outer.matrix is None and outer.mesh is None and len(outer.children) == 1
        inner = doc.nodes[outer.children[0]]
        assert inner.extras["frustum"] == {"kind": "split", "of": t.id}
        assert inner.translation is None and inner.scale is None and inner.mesh is not None
        np.testing.assert_allclose(_local(outer) @ _local(inner), t.local_matrix, atol=1e-14)
    _s, t, path, _n = files["mirrored"]
    outer = next(n for n in pygltflib.GLTF2().load(str(path)).nodes if n.name == t.name)
    assert sum(v < 0 for v in outer.scale) == 1


def test_projective_part_is_noted(files):
    notes = files["projective"][3]
    assert any("'shadow'" in n and "projective" in n for n in notes), notes
    assert not any("projective" in n for n in files["shear"][3])


def test_general_import_sees_two_transforms(files, tmp_path):
    """Another tool's reading (a file without Frustum's generator) keeps the placement."""
    _s, t, path, _n = files["shear"]
    doc = pygltflib.GLTF2().load(str(path))
    other = tmp_path / "other.glb"
    doc.save(str(other))  # (pygltflib writes its own asset.generator)
    assert not pygltflib.GLTF2().load(str(other)).asset.generator.startswith("Frustum")
    imported = read_gltf(other)
    outer = next(n for n in imported.root.walk() if n.name == t.name)
    inner = outer.children[0]
    assert isinstance(inner, Transform)
    np.testing.assert_allclose(outer.local_matrix @ inner.local_matrix, t.local_matrix, atol=1e-12)


def test_shared_sheared_transform_comes_back_shared(tmp_path):
    """A sheared Transform under two groups: written (split) once per path, one node again."""
    root = Group("root")
    left, right = root.add_child(Group("left")), root.add_child(Group("right"))
    t = _shear()
    left.add_child(t)
    right.add_child(t)
    t.add_child(Geometry("cube", "cube"))
    path = tmp_path / "shared.glb"
    write_gltf(Scene(root), path)
    assert validate([path])[str(path)]["errors"] == 0
    assert len(_mesh_worlds(path)) == 2
    back = _one_transform(read_gltf(path), t.name)
    assert len(back.parents) == 2 and _field_values(back) == _field_values(t)
    assert [c.name for c in back.children] == ["cube"]


def test_split_with_broken_extras_falls_back_to_two_transforms(tmp_path):
    """The outer node's extras cannot be used: the general rules nest two Transforms, which
    still place the mesh where it was."""
    _s = _scene(t := _shear())
    path = tmp_path / "s.gltf"
    write_gltf(_s, path)
    doc = json.loads(path.read_text())
    outer = next(n for n in doc["nodes"] if n["name"] == t.name)
    outer["extras"]["frustum"]["fields"] = {"shear": "much"}
    path.write_text(json.dumps(doc))
    imported = read_gltf(path)
    assert any("imported as glTF" in w for w in imported.warnings), imported.warnings
    got = next(n for n in imported.root.walk() if n.name == t.name)
    inner = got.children[0]
    assert isinstance(inner, Transform) and inner.name == f"{t.name} (rotation)"
    np.testing.assert_allclose(got.local_matrix @ inner.local_matrix, t.local_matrix, atol=1e-12)
