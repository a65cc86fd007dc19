"""The bounding-volume overlay's geometry: box edges join the volumes' corners, sphere circles
lie at the radius, the frozen frustum's corners are the NDC cube's, and the overlay is rebuilt
only when what it shows changed."""

import itertools

import numpy as np
import pytest

from renderer import math as fm
from renderer.scene import Geometry, Group, Scene, Transform
from renderer.spatial.scenebvh import scene_bvh
from renderer.volume_overlay import (
    BOX_EDGES,
    VolumeOverlay,
    box_corners,
    boxes_mesh,
    contrast_color,
    depth_color,
    frustum_corners,
    frustum_mesh,
    shown_volumes,
    spheres_mesh,
)


def _edge_set(mesh):
    p = mesh.positions.astype(np.float64)
    return {tuple(sorted((tuple(np.round(p[a], 4)), tuple(np.round(p[b], 4))))) for a, b in mesh.indices}


def _brute_box_edges(lo, hi, m=None):
    """Every pair of the 8 corners differing in exactly one coordinate, through ``m``."""
    m = np.eye(4) if m is None else m
    bits = list(itertools.product((0, 1), repeat=3))
    corners = [np.array([(lo, hi)[b][j] for j, b in enumerate(bs)]) for bs in bits]
    out = set()
    for (ba, a), (bb, b) in itertools.combinations(zip(bits, corners, strict=True), 2):
        if sum(x != y for x, y in zip(ba, bb, strict=True)) == 1:
            wa, wb = fm.transform_point(m, a), fm.transform_point(m, b)
            out.add(tuple(sorted((tuple(np.round(wa, 4)), tuple(np.round(wb, 4))))))
    return out


def test_box_edges_are_the_twelve_edges_between_the_corners():
    rng = np.random.default_rng(3)
    lo = rng.uniform(-5, 0, (4, 3))
    hi = lo + rng.uniform(0.1, 3, (4, 3))
    mesh = boxes_mesh(box_corners(lo, hi), depths=[0, 1, 2, 3])
    assert mesh.mode == "lines"
    assert len(mesh.indices) == 4 * 12
    want = set().union(*(_brute_box_edges(lo[k], hi[k]) for k in range(4)))
    assert _edge_set(mesh) == want
    # every vertex is a corner of its box: each coordinate is lo or hi
    p = mesh.positions.reshape(4, 8, 3)
    assert np.all(np.isclose(p, lo[:, None]) | np.isclose(p, hi[:, None]))


def test_oriented_box_corners_go_through_the_matrix():
    m = fm.translate(1, 2, 3) @ fm.rotate(30, 1, 1, 0) @ fm.scale(2, 1, 0.5)
    lo, hi = np.array([[-1.0, -2, -3]]), np.array([[1.0, 0.5, 3]])
    c = box_corners(lo, hi, m[None])
    mesh = boxes_mesh(c)
    assert _edge_set(mesh) == _brute_box_edges(lo[0], hi[0], m)
    # the edges along local x are 2 * (hi - lo).x long (scale 2 along x)
    p = c[0]
    for a, b in BOX_EDGES:
        d = np.flatnonzero(np.abs(np.array([(a >> 2) & 1, (a >> 1) & 1, a & 1])
                                  - np.array([(b >> 2) & 1, (b >> 1) & 1, b & 1])))
        assert len(d) == 1
        length = np.linalg.norm(p[a] - p[b])
        assert length == pytest.approx((hi - lo)[0, d[0]] * (2, 1, 0.5)[d[0]])


def test_box_colours_follow_depth():
    c = box_corners(np.zeros((2, 3)), np.ones((2, 3)))
    mesh = boxes_mesh(c, depths=[1, 4])
    col = mesh.colors.reshape(2, 8, 4)
    assert np.allclose(col[0], depth_color(1)) and np.allclose(col[1], depth_color(4))
    assert not np.allclose(depth_color(1), depth_color(4))
    assert boxes_mesh(np.zeros((0, 8, 3))) is None


def test_sphere_circles_lie_at_the_radius_in_three_planes():
    centers = np.array([[0.0, 0, 0], [3, -1, 2]])
    radii = np.array([1.0, 0.25])
    seg = 32
    mesh = spheres_mesh(centers, radii, depths=[0, 2], segments=seg)
    p = mesh.positions.astype(np.float64).reshape(2, 3, seg, 3)
    for k in range(2):
        d = p[k] - centers[k]
        assert np.allclose(np.linalg.norm(d, axis=-1), radii[k], atol=1e-6)
        # circle 0 in the xy plane (z = centre's z), 1 in yz (x fixed), 2 in zx (y fixed)
        assert np.allclose(d[0, :, 2], 0, atol=1e-6)
        assert np.allclose(d[1, :, 0], 0, atol=1e-6)
        assert np.allclose(d[2, :, 1], 0, atol=1e-6)
    # closed loops: 3 * seg segments a sphere, each vertex in exactly two of them
    assert len(mesh.indices) == 2 * 3 * seg
    assert np.all(np.bincount(mesh.indices.ravel(), minlength=len(mesh.positions)) == 2)


def test_frustum_corners_are_the_ndc_cube():
    view = fm.look_at((3, 2, 5), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(50.0, 1.5, 0.5, 20.0)
    vp = proj @ view
    c = frustum_corners(vp)
    ndc = np.array([fm.transform_point(vp, x) for x in c])
    assert np.allclose(np.abs(ndc), 1.0, atol=1e-9)
    eye, fwd = np.array([3.0, 2, 5]), fm.normalize((-3.0, -2, -5))
    assert np.allclose((c[[0, 2, 4, 6]] - eye) @ fwd, 0.5)  # z = -1: the near plane, 0.5 ahead
    assert np.allclose((c[[1, 3, 5, 7]] - eye) @ fwd, 20.0)  # z = +1: the far plane
    assert len(frustum_mesh(vp).indices) == 12
    with pytest.raises(ValueError, match="viewproj"):
        frustum_corners(np.eye(3))


def _scene():
    """Two levels of transforms over cubes, and a sphere mesh big enough for a mesh BVH."""
    root = Group("root")
    arm = root.add_child(Transform(translation=(2, 0, 0), rotation=(0, 30, 45),
                                   name="arm"))
    arm.add_child(Geometry("cube", "cube a"))
    hand = arm.add_child(Transform(translation=(0, 1.5, 0), scale=(1, 2, 0.5), name="hand"))
    hand.add_child(Geometry("cube", "cube b"))
    root.add_child(Geometry("sphere", "ball", params={"slices": 40, "stacks": 20}))
    return Scene(root)


def _bvh(scene):
    """The scene's SceneBVH, refitted."""
    bvh = scene_bvh(scene)
    bvh.refit()
    return bvh


def _corners_brute(vols):
    """Each box's 8 corners: ``matrix @ (x, y, z, 1)`` for every choice of lo/hi per axis."""
    out = []
    for m, lo, hi in zip(vols.matrix, vols.lo, vols.hi, strict=True):
        out.append([fm.transform_point(m, [(lo, hi)[b][j] for j, b in enumerate(bits)])
                    for bits in itertools.product((0, 1), repeat=3)])
    return np.array(out)


@pytest.mark.parametrize("depth", [0, 1, 2, 3, 5])
def test_overlay_boxes_are_the_scene_bvh_volumes(depth):
    scene = _scene()
    bvh = _bvh(scene)
    ov = VolumeOverlay()
    ov.set_view("box", depth)
    assert ov.update(bvh, key=1)
    vols = bvh.volumes(depth, kind="box")
    assert ov.count == len(vols) > 0
    p = ov.mesh.positions.astype(np.float64).reshape(-1, 8, 3)
    assert np.allclose(p, _corners_brute(vols), atol=1e-5)
    assert len(ov.mesh.indices) == 12 * len(vols)
    assert np.allclose(ov.mesh.colors, depth_color(depth))


@pytest.mark.parametrize("depth", [0, 2, 4])
def test_overlay_spheres_lie_at_the_scene_bvh_radii(depth):
    scene = _scene()
    bvh = _bvh(scene)
    ov = VolumeOverlay()
    ov.set_view("sphere", depth)
    ov.update(bvh, key=1)
    vols = bvh.volumes(depth, kind="sphere")
    assert ov.count == len(vols) > 0
    p = ov.mesh.positions.astype(np.float64).reshape(len(vols), -1, 3)
    dist = np.linalg.norm(p - vols.center[:, None], axis=-1)
    assert np.allclose(dist, vols.radius[:, None], rtol=1e-5, atol=1e-5)


def test_overlay_rebuilds_only_when_what_it_shows_changes():
    scene = _scene()
    bvh = _bvh(scene)
    ov = VolumeOverlay()
    assert ov.update(bvh, key=1) and ov.empty and ov.volumes is None  # off: nothing asked for
    ov.set_view("box", 1)
    assert ov.update(bvh, key=1) and ov.count == len(bvh.volumes(1))
    first = ov.mesh
    assert not ov.update(bvh, key=1) and ov.mesh is first  # the same frame again: no work
    arm = next(n for n in scene.nodes if n.name == "arm")
    arm.translation = (5, 0, 0)
    bvh.refit()
    assert ov.update(bvh, key=2) and ov.mesh is not first  # the scene moved
    assert np.allclose(ov.mesh.positions.reshape(-1, 8, 3), _corners_brute(bvh.volumes(1)), atol=1e-5)
    ov.set_view("sphere", 1)
    assert ov.update(bvh, key=2) and ov.volumes.kind == "sphere"
    vp = fm.perspective(45, 1, 1, 10) @ fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    assert ov.update(bvh, key=2, frozen=vp) and ov.frozen_mesh is not None
    assert not ov.update(bvh, key=2, frozen=vp.copy())
    assert len(ov.scene.root.children) == 2
    ov.set_view("off", 1)
    assert ov.update(bvh, key=2, frozen=None) and ov.empty and not ov.scene.root.children
    with pytest.raises(ValueError, match="kind"):
        ov.set_view("cone", 1)
    with pytest.raises(ValueError, match="depth"):
        ov.set_view("box", -1)


def test_the_frozen_frustum_reads_on_any_background():
    assert contrast_color((1, 1, 1, 1)) == (0.0, 0.0, 0.0, 1.0)
    assert contrast_color((0, 0, 0)) == (1.0, 1.0, 1.0, 1.0)
    assert contrast_color((0.1, 0.2, 0.4, 1)) == (1.0, 1.0, 1.0, 1.0)


def test_a_deep_mesh_level_draws_at_most_the_limit():
    """A mesh BVH's deep levels have many nodes: at most ``limit`` are drawn, spread over all."""
    root = Group("root")
    root.add_child(Geometry("sphere", "ball", params={"slices": 64, "stacks": 32}))
    bvh = _bvh(Scene(root))
    depth = bvh.max_depth()
    vols = bvh.volumes(depth, kind="box")
    assert len(vols) > 50
    ov = VolumeOverlay(limit=50)
    ov.set_view("box", depth)
    ov.update(bvh, key=1)
    assert ov.count == 50 and len(ov.volumes) == len(vols)
    p = ov.mesh.positions.reshape(-1, 8, 3)
    assert np.allclose(p, _corners_brute(vols)[shown_volumes(len(vols), 50)], atol=1e-5)
    assert shown_volumes(len(vols), 50)[[0, -1]].tolist() == [0, len(vols) - 1]
    ov.set_view("sphere", depth)
    ov.update(bvh, key=1)
    assert ov.count == 50


def test_hidden_instances_have_no_volume_drawn():
    """Volumes of what is not drawn (a hidden subtree, a CSG node's operands) used to show."""
    from renderer.scene import Geometry, Group, Scene, Transform

    root = Group("Root")
    s = Scene(root)
    for i in range(3):
        t = root.add_child(Transform(fm.translate(3.0 * i, 0, 0), name=f"T{i}"))
        t.add_child(Geometry("cube", f"Cube{i}"))
    hidden = root.children[1]
    hidden.visible = False
    bvh = _bvh(s)
    ov = VolumeOverlay()
    ov.set_view("box", 2)
    ov.update(bvh, key=1)
    shown = {s.cache.nodes[i].name for i in ov.volumes.instance}
    assert "Cube1" not in shown and {"Cube0", "Cube2"} <= shown
