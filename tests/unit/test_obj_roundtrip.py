"""Issue 12 item 3: OBJ export -> import keeps geometry and materials.  Each drawn geometry
comes back as one object of the same name, its triangles at the same world positions, with
the material in scope that drew it (colours and shininess as the MTL can carry them)."""

import numpy as np
import pytest

from renderer.examples import build_example
from renderer.interchange.export import export_file
from renderer.interchange.mesh_export import drawn_instances
from renderer.interchange.obj_read import read_obj
from renderer.scene import Geometry, Group, Material, Scene, Transform


def _scene():
    root = Group("Root")
    s = Scene(root)
    red = root.add_child(Material("red paint", ambient=(0.2, 0.0, 0.0, 1.0), diffuse=(0.8, 0.1, 0.1, 1.0),
                                  specular=(0.5, 0.5, 0.5, 1.0), shininess=64.0))
    t = red.add_child(Transform(translation=(1.0, 2.0, 0.0), rotation=(0.0, 30.0, 0.0)))
    t.add_child(Geometry("cube", "crate", params={"size": 1.0}))
    blue = root.add_child(Material("blue", diffuse=(0.1, 0.2, 0.9, 1.0), specular=(0, 0, 0, 1),
                                   shininess=0.0))
    t2 = blue.add_child(Transform(translation=(-2.0, 0.0, 0.5), scale=(1.0, 2.0, 1.0)))
    t2.add_child(Geometry("sphere", "ball", params={"radius": 0.5, "slices": 12, "stacks": 8}))
    return s


def _world_triangles(scene):
    """name -> (world positions of every triangle corner, material) of what is drawn."""
    out = {}
    for geometry, w, mat, _tex, _state in drawn_instances(scene):
        m = geometry.mesh
        p = np.c_[m.positions, np.ones(len(m.positions))] @ w.T
        out[geometry.name] = (p[:, :3][m.indices.reshape(-1)], mat)
    return out


def _imported(tmp_path, scene):
    path = tmp_path / "out.obj"
    export_file(scene, path)
    imported = read_obj(path)
    back = Scene(Group("root", children=list(imported.root.children)))
    return _world_triangles(back)


def test_obj_export_then_import_keeps_geometry_and_materials(tmp_path):
    scene = _scene()
    want = _world_triangles(scene)
    got = _imported(tmp_path, scene)
    assert set(got) == set(want) == {"crate", "ball"}
    for name, (corners, mat) in want.items():
        back, back_mat = got[name]
        assert back.shape == corners.shape
        assert np.allclose(np.sort(back, axis=0), np.sort(corners, axis=0), atol=1e-5), name
        for k in ("ambient", "diffuse", "specular"):
            assert np.allclose(getattr(back_mat, k)[:3], getattr(mat, k)[:3], atol=1e-5), (name, k)
        assert back_mat.shininess == pytest.approx(mat.shininess, abs=1e-3)


@pytest.mark.parametrize("key", ["6", "colorcube", "csg"])
def test_examples_come_back_from_obj_with_the_same_triangles(key, tmp_path):
    scene = build_example(key)
    want = _world_triangles(scene)
    got = _imported(tmp_path, scene)
    total = lambda d: sum(len(c) for c, _ in d.values())  # noqa: E731
    assert total(got) == total(want)
    a = np.sort(np.concatenate([c for c, _ in want.values()]), axis=0)
    b = np.sort(np.concatenate([c for c, _ in got.values()]), axis=0)
    assert np.allclose(a, b, atol=1e-4)
