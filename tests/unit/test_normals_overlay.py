"""The normals overlay's lines: from each vertex (or face centroid) along its world normal, the
inverse transpose for non-uniform scale, limited to the selection, and rebuilt only on change."""

import math

import numpy as np
import pytest

from renderer.geometry import MeshData, build
from renderer.normals_overlay import NormalsOverlay, lines_mesh, normal_lines
from renderer.scene import Geometry, Group, Scene, Switch, Transform


def test_vertex_normals_start_at_the_vertices_and_are_length_long():
    cube = build("cube", size=2.0)
    lines = normal_lines(cube, np.eye(4), "vertex", 0.5)
    assert lines.shape == (24, 2, 3)
    assert np.allclose(lines[:, 0], cube.positions)
    assert np.allclose(lines[:, 1] - lines[:, 0], 0.5 * cube.normals)


def test_face_normals_start_at_the_centroids_on_the_front_side():
    tri = MeshData([(0, 0, 0), (3, 0, 0), (0, 3, 0)], [(0, 1, 2)])  # no normals of its own
    assert len(normal_lines(tri, np.eye(4), "vertex", 1.0)) == 0
    (foot, tip), = normal_lines(tri, np.eye(4), "face", 2.0)
    assert np.allclose(foot, (1, 1, 0)) and np.allclose(tip, (1, 1, 2))


def test_normals_go_through_the_inverse_transpose_of_the_world_matrix():
    # a 45-degree slope z = x, squashed to half its height in z: its normal is no longer at
    # 45 degrees but along (-1, 0, 2) / sqrt(5) (the inverse transpose), not (-1, 0, 0.5)
    slope = MeshData([(0, 0, 0), (1, 0, 1), (0, 1, 0)], [(0, 1, 2)])
    m = np.diag([1.0, 1.0, 0.5, 1.0])
    m[:3, 3] = (5, 0, 0)
    (foot, tip), = normal_lines(slope, m, "face", 1.0)
    assert np.allclose(foot, (5 + 1 / 3, 1 / 3, 1 / 6))
    assert np.allclose(tip - foot, np.array((-1, 0, 2)) / math.sqrt(5))


def test_bad_kind_or_length_is_refused():
    cube = build("cube")
    with pytest.raises(ValueError, match="kind 'edge'"):
        normal_lines(cube, np.eye(4), "edge", 1.0)
    with pytest.raises(ValueError, match="length"):
        normal_lines(cube, np.eye(4), "vertex", 0.0)
    with pytest.raises(ValueError, match="kind"):
        NormalsOverlay().set_view("all")


def test_lines_mesh_is_darker_at_the_foot():
    m = lines_mesh(np.array([[(0, 0, 0), (0, 0, 1)]], float), "vertex")
    assert m.mode == "lines" and m.indices.tolist() == [[0, 1]]
    assert (m.colors[0, :3] < m.colors[1, :3]).all()
    assert lines_mesh(np.zeros((0, 2, 3)), "face") is None


def _scene():
    root = Group("root")
    a = root.add_child(Transform(translation=(2, 0, 0))).add_child(Geometry("cube", name="a"))
    sw = root.add_child(Switch("sw", active=0))
    b = sw.add_child(Geometry("cube", name="b"))
    sw.add_child(Geometry("sphere", name="hidden by the switch"))
    return Scene(root), a, b


def test_the_overlay_draws_every_drawn_geometry_or_only_the_selected():
    scene, a, b = _scene()
    ov = NormalsOverlay()
    ov.set_view("vertex", 0.3)
    assert ov.update(scene)
    assert ov.count == 48  # two cubes' 24 vertices; not the sphere the switch does not draw
    assert ov.update(scene, only={a.id}) and ov.count == 24
    feet = ov.mesh.positions[::2]
    assert np.allclose(feet.mean(axis=0), (2, 0, 0), atol=1e-6)  # a's world position
    ov.set_view("face")
    ov.update(scene, only={a.id})
    assert ov.count == 12
    ov.set_view("off")
    ov.update(scene)
    assert ov.empty and not ov.scene.root.children


def test_the_overlay_rebuilds_only_when_something_shown_changed():
    scene, a, b = _scene()
    ov = NormalsOverlay()
    ov.set_view("vertex", 0.3)
    ov.update(scene)
    assert not ov.update(scene)
    a.set_fields(flip_normals=True)  # the mesh drawn changed
    assert ov.update(scene)
    feet, tips = ov.mesh.positions[::2], ov.mesh.positions[1::2]
    out = np.einsum("ij,ij->i", tips - feet, feet - np.where(np.arange(48)[:, None] < 24, (2, 0, 0), 0))
    assert (out[:24] < 0).all() and (out[24:] > 0).all()  # a's (drawn first) point inwards now
    next(n for n in scene.nodes if n.kind == "transform").translation = (3, 0, 0)
    assert ov.update(scene)
    ov.set_view("vertex", 0.6)
    assert ov.update(scene)


def test_the_overlay_draws_at_most_its_limit_spread_evenly():
    root = Group("root")
    root.add_child(Geometry("sphere", params={"slices": 64, "stacks": 64}))
    ov = NormalsOverlay(limit=1000)
    ov.set_view("vertex", 0.1)
    ov.update(Scene(root))
    assert ov.total == 65 * 65 and ov.count == 1000
