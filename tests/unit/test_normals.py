"""Vertex normals (renderer.geometry.normals): the course's equation 1.80, area and angle
weighting, face normals, the crease angle and flipping, against hand-worked results and against
trimesh where trimesh computes the same thing; and a Geometry's normals fields, saved and loaded."""

import math

import numpy as np
import pytest
import trimesh

from renderer.geometry import MeshData, build
from renderer.geometry.normals import (
    corner_normals,
    face_normals,
    flip,
    recompute,
    shown,
    vertex_normals,
    weld,
)
from renderer.scene import Geometry, Group, Scene
from renderer.scene.serialize import dumps, loads

# Two triangles folded at a right angle along the y axis, each with its own copies of the shared
# vertices (as a mesh with a seam has): A lies in z = 0 (normal +z, area 1), B in x = 0 (normal
# +x, area 0.5).
FOLD_POS = [(0, 0, 0), (2, 0, 0), (0, 1, 0), (0, 0, 0), (0, 1, 0), (0, 0, 1)]
FOLD_TRIS = [(0, 1, 2), (3, 4, 5)]


def _unit(*v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def test_face_normals_are_counter_clockwise_cross_products():
    n = face_normals(FOLD_POS, FOLD_TRIS)
    assert np.allclose(n, [(0, 0, 1), (1, 0, 0)])
    raw = face_normals(FOLD_POS, FOLD_TRIS, unit=False)
    assert np.allclose(np.linalg.norm(raw, axis=1) / 2, [1.0, 0.5])  # twice the areas


def test_weld_joins_equal_positions_only():
    w = weld(FOLD_POS)
    assert w[0] == w[3] and w[2] == w[4]
    assert len(set(w.tolist())) == 4


def test_equation_1_80_averages_the_faces_at_a_vertex():
    cn = corner_normals(FOLD_POS, FOLD_TRIS, "average")
    fold = _unit(1, 0, 1)  # (n1 + n2) / |n1 + n2|
    for f, k in ((0, 0), (0, 2), (1, 0), (1, 1)):  # the corners on the fold
        assert np.allclose(cn[f, k], fold)
    assert np.allclose(cn[0, 1], (0, 0, 1)) and np.allclose(cn[1, 2], (1, 0, 0))


def test_area_weighting_counts_the_bigger_face_more():
    cn = corner_normals(FOLD_POS, FOLD_TRIS, "area")
    assert np.allclose(cn[0, 0], _unit(0.5, 0, 1.0))  # 1 * (0, 0, 1) + 0.5 * (1, 0, 0)
    assert np.allclose(cn[1, 1], _unit(0.5, 0, 1.0))


def test_angle_weighting_uses_the_corner_angles():
    cn = corner_normals(FOLD_POS, FOLD_TRIS, "angle")
    assert np.allclose(cn[0, 0], _unit(1, 0, 1))  # 90 degrees in both faces at the origin
    a = math.atan2(2, 1)  # A's angle at (0, 1, 0): between (0, -1, 0) and (2, -1, 0)
    b = math.pi / 4  # B's angle there: between (0, -1, 0) and (0, -1, 1)
    assert np.allclose(cn[0, 2], _unit(b, 0, a))
    assert np.allclose(cn[1, 1], _unit(b, 0, a))


def test_face_normals_split_every_vertex():
    m = recompute(MeshData(FOLD_POS, FOLD_TRIS), "face")
    assert m.vertex_count == 6
    assert np.allclose(m.normals[m.indices[0]], (0, 0, 1))
    assert np.allclose(m.normals[m.indices[1]], (1, 0, 0))


@pytest.mark.parametrize("crease, creased", [(80.0, True), (89.0, True), (91.0, False), (180.0, False)])
def test_a_crease_angle_keeps_the_fold_sharp_below_the_fold_angle(crease, creased):
    cn = corner_normals(FOLD_POS, FOLD_TRIS, "average", crease)
    want = (0, 0, 1) if creased else _unit(1, 0, 1)
    assert np.allclose(cn[0, 0], want)


def _welded_cube():
    m = build("cube", size=2.0)
    w = weld(m.positions)
    _, first = np.unique(w, return_index=True)
    return m.positions[first], w[m.indices]


def test_a_cube_corner_is_the_diagonal_by_angle_and_by_equation_1_80():
    pos, tris = _welded_cube()
    assert len(pos) == 8
    for method in ("average", "angle"):
        n = vertex_normals(pos, tris, method)
        assert np.allclose(n, pos / np.linalg.norm(pos, axis=1, keepdims=True)), method
    # by area, a face whose both triangles touch the corner counts twice as much as one whose
    # single triangle does: not the diagonal
    n = vertex_normals(pos, tris, "area")
    assert not np.allclose(n, pos / np.linalg.norm(pos, axis=1, keepdims=True))


def test_a_cube_keeps_its_faces_at_a_30_degree_crease_and_rounds_at_180():
    cube = build("cube")
    sharp = recompute(cube, "angle", 30.0)
    assert sharp.vertex_count == 24
    assert np.allclose(sharp.normals[sharp.indices].sum(axis=1) / 3,
                       cube.normals[cube.indices].sum(axis=1) / 3, atol=1e-6)
    round_ = recompute(cube, "angle", 180.0)
    assert np.allclose(np.abs(round_.normals), 1 / math.sqrt(3), atol=1e-6)


def test_equation_1_80_on_the_course_sphere_is_the_mean_of_the_four_quads():
    m = build("course_sphere", radius=1.0, step=30.0)
    r = recompute(m, "average")
    # a vertex inside the strips: the four quads around it (two triangles each, one plane)
    p = m.positions.astype(np.float64)
    v = int(np.flatnonzero(np.isclose(p[:, 2], math.sin(math.radians(10))) & (p[:, 0] > 0.5))[0])
    around = [f for f in range(len(m.indices)) if v in m.indices[f]]
    planes = {tuple(np.round(n, 5)) for n in face_normals(p, m.indices[around])}
    assert len(planes) == 4
    want = _unit(*np.sum([np.array(q) for q in planes], axis=0))
    assert np.allclose(r.normals[v], want, atol=1e-5)


def test_angle_weighting_agrees_with_trimesh():
    rng = np.random.default_rng(3)
    tm = trimesh.creation.icosphere(subdivisions=2)
    tm.vertices = tm.vertices * rng.uniform(0.8, 1.2, (len(tm.vertices), 1))  # uneven angles
    ours = vertex_normals(tm.vertices, tm.faces, "angle")
    assert np.allclose(ours, tm.vertex_normals, atol=1e-6)


def test_equation_1_80_agrees_with_trimesh_mean_where_no_two_triangles_share_a_plane():
    rng = np.random.default_rng(4)
    tm = trimesh.creation.icosphere(subdivisions=2)
    tm.vertices = tm.vertices * rng.uniform(0.8, 1.2, (len(tm.vertices), 1))
    mean = trimesh.geometry.mean_vertex_normals(len(tm.vertices), tm.faces, tm.face_normals)
    assert np.allclose(vertex_normals(tm.vertices, tm.faces, "average"), mean, atol=1e-6)


def test_face_normals_agree_with_trimesh():
    tm = trimesh.creation.box()
    assert np.allclose(face_normals(tm.vertices, tm.faces), tm.face_normals)


def test_recompute_keeps_uvs_colours_unused_vertices_and_edges():
    pos = FOLD_POS + [(5, 5, 5)]  # vertex 6 in no triangle
    uv = [(i / 10, i / 20) for i in range(7)]
    col = [(i / 7, 0, 0, 1) for i in range(7)]
    m = MeshData(pos, FOLD_TRIS, uvs=uv, colors=col, edges=[(0, 1), (5, 6)])
    r = recompute(m, "face")
    assert r.vertex_count == 7
    # each new vertex has its original's position, uv and colour
    for i in range(r.vertex_count):
        j = [k for k in range(7) if np.allclose(pos[k], r.positions[i]) and np.allclose(uv[k], r.uvs[i])]
        assert j and np.allclose(col[j[0]], r.colors[i])
    assert np.allclose(r.positions[r.edges], np.asarray(pos, np.float32)[[[0, 1], [5, 6]]])


def test_recompute_leaves_line_meshes_alone_and_refuses_bad_settings():
    lines = MeshData([(0, 0, 0), (1, 0, 0)], [(0, 1)], mode="lines")
    assert recompute(lines, "average") is lines
    with pytest.raises(ValueError, match="method 'smooth'"):
        recompute(build("cube"), "smooth")
    with pytest.raises(ValueError, match="crease angle 200"):
        recompute(build("cube"), "angle", 200)


def test_flip_reverses_winding_and_normals_and_twice_is_the_original():
    cube = build("cube")
    f = flip(cube)
    assert np.array_equal(f.indices, cube.indices[:, ::-1])
    assert np.array_equal(f.normals, -cube.normals)
    # the face normals of the flipped winding point inwards, with the normals
    fn = face_normals(f.positions, f.indices)
    assert (np.einsum("ij,ij->i", fn, f.normals[f.indices[:, 0]]) > 0.99).all()
    ff = flip(f)
    assert np.array_equal(ff.indices, cube.indices) and np.array_equal(ff.normals, cube.normals)


def test_shown_is_shared_between_equal_requests():
    cube = build("cube")
    a = shown(cube, "angle", 180.0)
    assert shown(cube, "angle", 180.0) is a
    assert shown(cube, None) is cube
    assert shown(cube, "angle", 30.0) is not a


# --- Geometry's fields --------------------------------------------------------------------------
def test_the_course_sphere_defaults_to_equation_1_80_and_others_keep_their_normals():
    s = Geometry("course_sphere")
    assert s.normals == "auto" and s.normals_method == "average"
    assert np.allclose(s.mesh.normals, recompute(s.base_mesh, "average").normals)
    assert not np.allclose(s.mesh.normals, s.base_mesh.normals)  # (not the analytic normals)
    c = Geometry("cube")
    assert c.mesh is c.base_mesh
    s.normals = "as built"
    assert s.mesh is s.base_mesh


def test_geometry_normals_fields_validate_and_change_the_mesh():
    g = Geometry("cube")
    before = g.mesh
    with pytest.raises(ValueError, match="normals"):
        g.normals = "smooth"
    with pytest.raises(ValueError, match="crease_angle"):
        g.crease_angle = -1
    assert g.mesh is before
    v = g.version
    g.set_fields(normals="angle", crease_angle=180.0)
    assert g.version > v and g.mesh is not before
    assert np.allclose(np.abs(g.mesh.normals), 1 / math.sqrt(3), atol=1e-6)
    g.flip_normals = True
    assert np.array_equal(g.mesh.indices, g.base_mesh.indices[:, ::-1])
    assert np.allclose(g.mesh.normals, -np.sign(g.base_mesh.positions) / math.sqrt(3), atol=1e-6)


def _round_trip(scene):
    return loads(dumps(scene))


def test_normals_settings_are_saved_and_loaded_for_primitives_and_inline_meshes():
    root = Group("root")
    a = root.add_child(Geometry("torus", name="t", normals="face", flip_normals=True))
    mesh = MeshData(FOLD_POS, FOLD_TRIS, normals=[(0, 0, 1)] * 6)
    b = root.add_child(Geometry(mesh=mesh, name="fold", normals="area", crease_angle=45.0))
    c = root.add_child(Geometry("cube", name="plain"))
    back = _round_trip(Scene(root))
    a2, b2, c2 = (back.find(n.id) for n in (a, b, c))
    assert (a2.normals, a2.flip_normals, a2.crease_angle) == ("face", True, 180.0)
    assert (b2.normals, b2.crease_angle) == ("area", 45.0)
    # the file holds the mesh as it was given, not the recomputed one (no double application)
    assert np.allclose(b2.base_mesh.normals, mesh.normals)
    assert np.allclose(b2.mesh.normals, b.mesh.normals) and np.allclose(a2.mesh.normals, a.mesh.normals)
    assert c2.normals == "auto"
    assert '"normals"' not in dumps(Scene(Group("r", children=[Geometry("cube")])))


def test_a_copy_of_a_flipped_mesh_geometry_draws_the_same_mesh():
    from renderer.scene.copy import clone

    g = Geometry(mesh=MeshData(FOLD_POS, FOLD_TRIS, normals=[(0, 0, 1)] * 6), name="fold",
                 flip_normals=True, normals="face")
    c = clone(g)
    assert c.flip_normals and c.normals == "face"
    assert c.base_mesh is g.base_mesh  # (flipped once, not twice)
    assert np.array_equal(c.mesh.indices, g.mesh.indices) and np.allclose(c.mesh.normals, g.mesh.normals)
