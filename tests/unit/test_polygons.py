"""renderer.spatial.polygons: the world-space polygon soup of a scene and the painter's depth
sort, against the meshes' own triangles (areas, planes, attributes) and brute-force distances."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.geometry.mesh import MeshData
from renderer.scene import Geometry, Group, Scene, Transform
from renderer.spatial.polygons import SCENE_LAYOUT, PolygonSoup, depth_sort, soup_from_scene


def _tri_areas(mesh, world):
    p = mesh.positions.astype(float) @ world[:3, :3].T + world[:3, 3]
    t = mesh.indices
    return np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]), axis=1) / 2


def test_a_cube_gives_six_outward_quads():
    root = Group("root")
    root.add_child(Transform(translation=(2, 0, 0), rotation=(30, 20, 0))).add_child(
        Geometry("cube"))
    scene = Scene(root)
    soup = soup_from_scene(scene)
    assert soup.polygon_count == 6
    assert np.all(np.diff(soup.offsets) == 4)
    np.testing.assert_allclose(soup.areas(), 1.0)
    centre = np.array([2.0, 0, 0])
    # the winding gives the outside: the centre is behind every face
    assert np.all(soup.plane[:, :3] @ centre + soup.plane[:, 3] == pytest.approx(-0.5))
    # world normals (attribute columns 0:3) equal the face normals for a flat-shaded cube
    nrm = soup.attributes[:, slice(*SCENE_LAYOUT["normal"])]
    np.testing.assert_allclose(nrm, np.repeat(soup.plane[:, :3], 4, axis=0), atol=1e-6)
    cube_instance = next(i for i, n in enumerate(scene.cache.nodes) if n.kind == "geometry")
    assert set(soup.owner.tolist()) == {cube_instance}
    unmerged = soup_from_scene(scene, merge_coplanar=False)
    assert unmerged.polygon_count == 12 and np.all(np.diff(unmerged.offsets) == 3)


def test_a_mirrored_instance_keeps_its_faces_outward():
    root = Group("root")
    root.add_child(Transform(scale=(-1, 1, 1), translation=(0, 3, 0))).add_child(
        Geometry("color_cube"))
    soup = soup_from_scene(Scene(root))
    assert soup.polygon_count == 6
    assert np.all(soup.plane[:, :3] @ [0, 3, 0] + soup.plane[:, 3] < 0)
    nrm = soup.attributes[:, 0:3].reshape(6, 4, 3)[:, 0]
    assert np.all(np.einsum("ij,ij->i", nrm, soup.plane[:, :3]) > 0.99)


def test_uvs_and_colours_are_the_meshes_and_interpolate_affinely():
    root = Group("root")
    g = root.add_child(Geometry("color_cube"))
    plain = root.add_child(Geometry("cube"))
    plain.color = (0.2, 0.4, 0.6, 1.0)
    soup = soup_from_scene(Scene(root))
    own = soup.owner == soup.owner.min()
    mesh = g.mesh
    corner = np.repeat(np.arange(soup.polygon_count), np.diff(soup.offsets))
    col = soup.attributes[:, 5:9]
    # the colour cube's colour is (z, x, y) + 0.5 (the course's R = z, G = x, B = y): exactly
    # affine in the world position here
    pts = soup.positions[soup.indices]
    sel = own[corner]
    np.testing.assert_allclose(col[soup.indices][sel][:, :3], pts[sel][:, [2, 0, 1]] + 0.5, atol=1e-6)
    np.testing.assert_allclose(col[soup.indices][~sel], np.tile([0.2, 0.4, 0.6, 1.0],
                                                                ((~sel).sum(), 1)))
    uv = soup.attributes[:, 3:5]
    assert set(map(tuple, np.round(uv, 6))) <= set(map(tuple, np.round(mesh.uvs, 6)))


def test_the_grid_plane_merges_and_keeps_its_area():
    root = Group("root")
    root.add_child(Transform(scale=(2, 1, 1))).add_child(Geometry("plane"))
    scene = Scene(root)
    soup = soup_from_scene(scene)
    node = next(n for n in scene.cache.nodes if n.kind == "geometry")
    assert soup.polygon_count < node.mesh.triangle_count
    assert soup.areas().sum() == pytest.approx(_tri_areas(node.mesh, np.diag([2, 1, 1, 1.0])).sum())


def test_smooth_meshes_keep_their_triangles_and_area():
    root = Group("root")
    root.add_child(Transform(translation=(0, 0, 4), scale=(1, 2, 1))).add_child(
        Geometry("sphere"))
    scene = Scene(root)
    soup = soup_from_scene(scene)
    node = next(n for n in scene.cache.nodes if n.kind == "geometry")
    w = scene.cache.world[scene.cache.instances(node)[0]]
    area = _tri_areas(node.mesh, w)
    assert soup.polygon_count == int((area > 1e-12).sum())  # normals vary: nothing merges
    assert soup.areas().sum() == pytest.approx(area.sum())
    tris, tp = soup.triangulate()
    np.testing.assert_allclose(np.sort(soup.areas()), np.sort(area[area > 1e-12]), rtol=1e-6)
    assert len(tris) == soup.polygon_count and np.array_equal(tp, np.arange(len(tp)))
    # world normals go through the normal matrix: unit length, and outward
    n = soup.attributes[:, 0:3]
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0)
    assert np.all(np.einsum("ij,ij->i", n, soup.positions - [0, 0, 4]) > 0)


def test_hidden_nodes_root_and_lines_are_left_out():
    root = Group("root")
    a = root.add_child(Transform(translation=(0, 0, 0)))
    a.add_child(Geometry("cube"))
    b = root.add_child(Transform(translation=(5, 0, 0)))
    b.add_child(Geometry("cube"))
    hidden = root.add_child(Transform(translation=(9, 0, 0)))
    hidden.add_child(Geometry("cube"))
    hidden.visible = False
    lines = MeshData([[0, 0, 0], [1, 0, 0]], [[0, 1]], mode="lines")
    root.add_child(Geometry(mesh=lines))
    scene = Scene(root)
    assert soup_from_scene(scene).polygon_count == 12
    assert soup_from_scene(scene, visible_only=False).polygon_count == 18
    sub = soup_from_scene(scene, root=b)
    assert sub.polygon_count == 6 and np.allclose(sub.centroids().mean(axis=0), [5, 0, 0])
    assert soup_from_scene(Scene(Group("empty"))).polygon_count == 0


def test_depth_sort_orders_far_to_near():
    sq = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    zs = [0.0, -3.0, 2.0, -1.0]
    soup = PolygonSoup.from_polygons([sq + [0, 0, z] for z in zs])
    view = fm.look_at((0, 0, 10), (0, 0, 0), (0, 1, 0))
    assert depth_sort(soup, view).tolist() == [1, 3, 0, 2]
    assert depth_sort(soup, view, "farthest").tolist() == [1, 3, 0, 2]
    tilted = PolygonSoup.from_polygons([
        [[-1, 0, 0], [1, 0, 0], [1, 1, -6]],  # centroid z -2, farthest corner z -6
        [[-1, 0, -3], [1, 0, -3], [0, 1, -3]],  # all at z -3
    ])
    assert depth_sort(tilted, view, "centroid").tolist() == [1, 0]
    assert depth_sort(tilted, view, "farthest").tolist() == [0, 1]
    with pytest.raises(ValueError, match="key"):
        depth_sort(soup, view, "nearest")
    with pytest.raises(ValueError, match="4x4"):
        depth_sort(soup, np.eye(3))
    assert depth_sort(PolygonSoup.empty(), view).shape == (0,)


def test_soup_arrays_are_read_only():
    soup = PolygonSoup.from_polygons([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    for a in (soup.positions, soup.attributes, soup.offsets, soup.indices, soup.plane,
              soup.owner, soup.source, soup.origin):
        assert not a.flags.writeable
    with pytest.raises(ValueError, match="attributes"):
        PolygonSoup.from_arrays([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [0, 3], [0, 1, 2],
                                attributes=np.zeros((2, 3)))


def test_scene_key_says_when_a_soup_is_stale():
    from renderer.spatial.polygons import scene_key_of

    root = Group("root")
    t = root.add_child(Transform(translation=(0, 0, 0)))
    t.add_child(Geometry("cube"))
    scene = Scene(root)
    soup = soup_from_scene(scene)
    assert soup.scene_key == scene_key_of(scene)
    t.translation = (1, 0, 0)
    assert soup.scene_key != scene_key_of(scene)
    moved = soup_from_scene(scene)
    assert moved.scene_key == scene_key_of(scene)
    assert np.allclose(moved.centroids().mean(axis=0), [1, 0, 0])


def _convex(corners, normal):
    k = len(corners)
    for j in range(k):
        e0 = corners[j] - corners[j - 1]
        e1 = corners[(j + 1) % k] - corners[j]
        if np.cross(e0, e1) @ normal < -1e-9:
            return False
    return True


def test_merged_polygons_are_convex_and_keep_their_attributes_affine():
    # an L of three unit squares (its union is not convex) and a grid plane with uvs
    pts = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0],
                    [0, 2, 0], [1, 2, 0]], float)
    quads = [(0, 1, 4, 3), (1, 2, 5, 4), (3, 4, 7, 6)]
    tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    colours = np.c_[np.random.default_rng(0).uniform(0, 1, (8, 3)), np.ones(8)]
    ell = MeshData(pts, tris, colors=colours)
    root = Group("root")
    root.add_child(Geometry(mesh=ell))
    root.add_child(Transform(translation=(0, 0, 5))).add_child(Geometry("plane"))
    soup = soup_from_scene(Scene(root))
    ell_polys = soup.owner == soup.owner.min()
    # random colours are not affine over two squares: each square stays (or splits) alone
    assert ell_polys.sum() >= 3 and soup.areas()[ell_polys].sum() == pytest.approx(3.0)
    for p in range(soup.polygon_count):
        c = soup.corners(p)
        assert _convex(c, soup.plane[p, :3])
        ix = soup.indices[soup.offsets[p]:soup.offsets[p + 1]]
        m = np.c_[c, np.ones(len(c))]
        fit = np.linalg.lstsq(m, soup.attributes[ix], rcond=None)[0]
        np.testing.assert_allclose(m @ fit, soup.attributes[ix], atol=1e-5)
    same = MeshData(pts, tris)  # no attributes: the L merges into convex pieces only
    s2 = soup_from_scene(Scene(Group("r", children=[Geometry(mesh=same)])))
    assert 2 <= s2.polygon_count < 6 and s2.areas().sum() == pytest.approx(3.0)
    assert all(_convex(s2.corners(p), s2.plane[p, :3]) for p in range(s2.polygon_count))


def test_object_coordinates_map_to_the_world_positions():
    root = Group("root")
    t = root.add_child(Transform(translation=(1, 2, 3), rotation=(10, 40, 0), scale=(2, 1, 1)))
    t.add_child(Geometry("icosahedron"))
    m = root.add_child(Transform(scale=(1, -1, 1)))
    m.add_child(Geometry("color_cube"))
    scene = Scene(root)
    soup = soup_from_scene(scene)
    assert soup.attributes.shape[1] == 12
    obj = soup.attributes[:, slice(*SCENE_LAYOUT["object"])]
    vert_owner = np.repeat(soup.owner, np.diff(soup.offsets))[np.argsort(soup.indices)]
    for inst in set(soup.owner.tolist()):
        w = scene.cache.world[inst]
        sel = vert_owner == inst
        np.testing.assert_allclose(obj[sel] @ w[:3, :3].T + w[:3, 3], soup.positions[sel],
                                   atol=1e-9)


def test_polygons_come_in_the_scene_preorder():
    root = Group("root")
    for k in range(4):  # two meshes, interleaved in the scene
        root.add_child(Transform(translation=(3 * k, 0, 0))).add_child(
            Geometry("cube" if k % 2 else "icosahedron"))
    soup = soup_from_scene(Scene(root))
    assert np.all(np.diff(soup.owner) >= 0)
    for p in range(soup.polygon_count):  # planes still belong to their polygons
        c = soup.corners(p)
        assert np.abs(c @ soup.plane[p, :3] + soup.plane[p, 3]).max() < 1e-9
