"""The course's primitives: shapes, normals, winding, texture coordinates, parameters."""

import numpy as np
import pytest

from renderer.geometry import PRIMITIVES, MeshData, build
from renderer.geometry.load import load_mesh


def _face_normals(m):
    p = m.positions[m.indices].astype(np.float64)
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


@pytest.mark.parametrize("name", [n for n in PRIMITIVES if n != "rgb_triangle"])
def test_primitives_wind_counter_clockwise_outwards_with_unit_normals(name):
    m = build(name)
    vn = m.normals[m.indices].sum(axis=1)
    assert (np.einsum("ij,ij->i", _face_normals(m), vn) > 0).all()
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1, atol=1e-5)
    assert m.uvs is not None and m.uvs.shape == (m.vertex_count, 2)
    assert not m.positions.flags.writeable


def test_course_sphere_is_quad_strips_from_minus_80_to_80_closed_by_fans():
    m = build("course_sphere", radius=0.75, step=10)
    r = np.linalg.norm(m.positions, axis=1)
    assert np.allclose(r, 0.75, atol=1e-6)
    lat = np.degrees(np.arcsin(np.clip(m.positions[:, 2] / 0.75, -1, 1)))
    strip_lats = np.unique(np.round(lat[np.abs(lat) < 89]))
    assert strip_lats.min() == -80 and strip_lats.max() == 80
    assert np.isclose(m.positions[:, 2].max(), 0.75) and np.isclose(m.positions[:, 2].min(), -0.75)
    # 16 strips of 36 quads = 1152 triangles, plus two fans of 36
    assert m.triangle_count == 16 * 36 * 2 + 2 * 36
    # wireframe edges are the quad outlines, not the triangle diagonals
    assert len(m.edges) < 3 * m.triangle_count / 2


def test_icosahedron_has_the_red_book_face_normals():
    m = build("icosahedron")
    assert m.triangle_count == 20 and m.vertex_count == 60
    n = m.normals.reshape(20, 3, 3)
    assert np.allclose(n[:, 0], n[:, 1]) and np.allclose(n[:, 1], n[:, 2])  # one per face
    fn = _face_normals(m)
    assert np.allclose(n[:, 0], fn / np.linalg.norm(fn, axis=1, keepdims=True), atol=1e-6)


def test_color_cube_and_rgb_triangle_colours():
    c = build("color_cube", size=2)
    corner = np.argmax(c.positions.sum(axis=1))
    assert np.allclose(c.colors[corner], (1, 1, 1, 1))
    assert np.allclose(c.colors[np.argmin(c.positions.sum(axis=1))], (0, 0, 0, 1))
    t = build("rgb_triangle")
    assert np.allclose(t.positions[0], (0, 1, 0)) and np.allclose(t.colors[0], (1, 0, 0, 1))


@pytest.mark.parametrize("params, where", [
    (dict(slices=float("inf")), "slices"), (dict(stacks=float("nan")), "stacks"),
    (dict(slices=-float("inf")), "slices"), (dict(radius=[1]), "radius"), (dict(radius={}), "radius"),
    (dict(slices=[8]), "slices"), (dict(stacks=2 ** 70), "stacks"),
])
def test_infinite_or_unconvertible_parameters_are_a_value_error_naming_the_parameter(params, where):
    # found by the undo soak: set_params(slices=inf) raised OverflowError out of the editor
    from renderer.scene import Geometry

    g = Geometry("sphere")
    with pytest.raises(ValueError, match=f"^sphere: {where} must be"):
        g.set_params(**params)
    assert g.params == {"radius": 1.0, "slices": 16, "stacks": 16}


def test_primitive_parameters_are_validated():
    with pytest.raises(ValueError, match="radius must be a positive"):
        build("sphere", radius=-1)
    with pytest.raises(ValueError, match="slices"):
        build("sphere", slices=2)
    with pytest.raises(ValueError, match="whole number"):
        build("torus", sides=3.5)
    with pytest.raises(ValueError, match="unknown primitive"):
        build("teapot")


def test_mesh_data_validation():
    with pytest.raises(ValueError, match="index 5"):
        MeshData([[0, 0, 0]] * 3, [[0, 1, 5]])
    with pytest.raises(ValueError, match="NaN"):
        MeshData([[np.nan, 0, 0]] * 3, [[0, 1, 2]])
    with pytest.raises(ValueError, match="rows for"):
        MeshData([[0, 0, 0]] * 3, [[0, 1, 2]], normals=[[0, 0, 1]])


def test_mesh_import_through_trimesh(tmp_path):
    import trimesh

    box = trimesh.creation.box((1, 2, 3))
    path = tmp_path / "box.stl"
    box.export(path)
    m = load_mesh(path)
    assert m.triangle_count == 12 and np.allclose(m.aabb, [[-0.5, -1, -1.5], [0.5, 1, 1.5]])
    bad = tmp_path / "broken.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n")
    with pytest.raises(ValueError, match="broken.ply"):
        load_mesh(bad)
    with pytest.raises(ValueError, match="does not exist"):
        load_mesh(tmp_path / "nope.obj")
