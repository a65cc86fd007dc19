"""Frustum culling through the scene BVH: Gribb-Hartmann planes, and a cull that never drops
a visible object (brute force per-instance box test, and any vertex inside the frustum)."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # (--import-mode=importlib adds no test dirs)
from spatial_random import random_scene, world_vertices  # noqa: E402

from renderer import math as fm  # noqa: E402
from renderer.scene import Geometry, Group, Scene, Transform  # noqa: E402
from renderer.spatial.culling import cull, frustum_planes  # noqa: E402
from renderer.spatial.scenebvh import scene_bvh  # noqa: E402


def cameras(rng, count):
    for k in range(count):
        eye = rng.normal(size=3)
        eye *= rng.uniform(3, 14) / np.linalg.norm(eye)
        view = fm.look_at(eye, rng.normal(scale=2.0, size=3), (0, 0, 1) if abs(eye[2]) < 10 else (0, 1, 0))
        if k % 3 == 2:
            s = rng.uniform(1, 6)
            proj = fm.ortho(-s, s, -s * 0.7, s * 0.7, rng.uniform(0.1, 4), rng.uniform(6, 20))
        else:
            proj = fm.perspective(rng.uniform(15, 80), rng.uniform(0.5, 2), rng.uniform(0.05, 3),
                                  rng.uniform(5, 30))
        yield proj @ view


def inside_points(vp, pts):
    clip = pts @ vp[:3, :3].T + vp[:3, 3]
    w = pts @ vp[3, :3] + vp[3, 3]
    return (w > 0) & (np.abs(clip) <= w[:, None]).all(axis=1)


def test_planes_match_clip_space():
    rng = np.random.default_rng(0)
    for vp in cameras(rng, 12):
        planes = frustum_planes(vp)
        assert planes.shape == (6, 4) and np.allclose(np.linalg.norm(planes[:, :3], axis=1), 1)
        pts = rng.normal(scale=10, size=(4000, 3))
        inside = inside_points(vp, pts)
        by_planes = (pts @ planes[:, :3].T + planes[:, 3] >= 0).all(axis=1)
        margin = np.abs(pts @ planes[:, :3].T + planes[:, 3]).min(axis=1) > 1e-9
        assert np.array_equal(inside[margin], by_planes[margin])
        # a point a distance 1 inside the near plane is 1 along its normal
        p = pts[inside][0] if inside.any() else None
        if p is not None:
            assert np.isclose(planes[4, :3] @ (p + planes[4, :3]) + planes[4, 3],
                              planes[4, :3] @ p + planes[4, 3] + 1)


def test_bad_matrices_raise():
    with pytest.raises(ValueError, match="4x4"):
        frustum_planes(np.eye(3))
    with pytest.raises(ValueError, match="NaN"):
        frustum_planes(np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="degenerate"):
        frustum_planes(np.zeros((4, 4)))
    scene = Scene(Group("root"))
    with pytest.raises(ValueError, match="kind"):
        cull(scene, np.eye(4), kind="cone")


def brute_kept(bvh, planes):
    """Per instance, with no hierarchy: is its own box not wholly behind one plane?"""
    lo, hi = bvh.lo, bvh.hi
    empty = ~(lo <= hi).all(axis=1)
    lo, hi = np.where(empty[:, None], 0, lo), np.where(empty[:, None], 0, hi)
    c, e = (lo + hi) / 2, (hi - lo) / 2
    s = c @ planes[:, :3].T + planes[:, 3]
    r = e @ np.abs(planes[:, :3]).T
    return ~empty & (s + r >= -1e-9).all(axis=1)


@pytest.mark.parametrize("seed", range(6))
def test_cull_never_drops_a_visible_object(seed):
    rng = np.random.default_rng(seed)
    scene, _ = random_scene(rng, count=18)
    bvh = scene_bvh(scene)
    with np.errstate(all="raise"):
        bvh.refit()
    cache = scene.cache
    geo = np.flatnonzero(bvh.geometry)
    vis = bvh.visible()
    culled_some = 0
    for vp in cameras(rng, 15):
        planes = frustum_planes(vp)
        with np.errstate(all="raise"):  # no NaN or inf arithmetic, even for empty subtrees
            box = cull(bvh, vp)
            sph = cull(bvh, vp, kind="sphere")
            shown = cull(bvh, vp, visible=vis)
        kept = brute_kept(bvh, planes)
        # boxes through the hierarchy decide exactly as each box alone would
        assert np.array_equal(box.drawn[geo], kept[geo])
        for i in geo:
            v = world_vertices(scene, i)
            if inside_points(vp, v).any():
                assert box.drawn[i] and sph.drawn[i], i
        assert (shown.drawn <= vis).all() and np.array_equal(shown.drawn, box.drawn & vis)
        # stats
        assert box.culled_geometry + box.drawn_geometry == len(geo)
        assert box.culled_triangles == bvh.triangles[geo][~box.drawn[geo]].sum()
        bounded = bvh.lo[:, 0] <= bvh.hi[:, 0]  # (cameras, lights, empty groups are not culled)
        assert box.culled_nodes == (~box.drawn & bounded).sum()
        assert shown.culled_nodes == (vis & ~shown.drawn & bounded).sum() and shown.tested <= box.tested
        assert not box.drawn.flags.writeable
        culled_some += box.culled_geometry
    assert culled_some > 0
    assert len(cache.nodes) == len(box.drawn)


def test_whole_subtrees_are_skipped_and_inside_needs_no_tests():
    root = Group("root")
    far = root.add_child(Transform(fm.translate(100, 0, 0), name="far"))
    near = root.add_child(Transform(name="near"))
    for k in range(10):
        far.add_child(Transform(fm.translate(0, k, 0))).add_child(Geometry("cube"))
        near.add_child(Transform(fm.translate(0, k * 0.1, 0))).add_child(Geometry("cube"))
    scene = Scene(root)
    vp = fm.perspective(60, 1, 0.1, 50) @ fm.look_at((0, 0, 10), (0, 0, 0), (0, 1, 0))
    r = cull(scene, vp)
    # root straddles; far is outside (its 20 descendants untested), near is wholly inside
    assert r.culled_subtrees == 1 and r.inside_subtrees == 1 and r.tested == 3
    assert r.culled_nodes == 21 and r.culled_geometry == 10 and r.culled_triangles == 120
    assert r.drawn_geometry == 10
    ortho = fm.ortho(-3, 3, -12, 12, 0.1, 50) @ fm.look_at((100, 0, 10), (100, 0, 0), (0, 1, 0))
    r = cull(scene, ortho, kind="sphere")
    assert r.drawn_geometry == 10 and r.culled_geometry == 10


def test_moved_objects_are_culled_where_they_are_now():
    root = Group("root")
    t = root.add_child(Transform(name="t"))
    t.add_child(Geometry("cube"))
    root.add_child(Transform(fm.translate(0, 0, -3))).add_child(Geometry("cube"))
    scene = Scene(root)
    vp = fm.perspective(40, 1, 0.1, 50) @ fm.look_at((0, 0, 10), (0, 0, 0), (0, 1, 0))
    i = scene.cache.instances(t.children[0])[0]
    assert cull(scene, vp).drawn[i]
    t.matrix = fm.translate(0, 40, 0)
    assert not cull(scene, vp).drawn[i]
    t.matrix = fm.translate(0, 0.5, 0)
    kept = cull(scene, vp)
    assert kept.drawn[i] and kept.flattening == scene.cache.rebuilds
    root.add_child(Geometry("cube"))
    assert cull(scene, vp).flattening != kept.flattening  # a frozen result would be stale


def test_cameras_lights_and_empty_groups_are_not_counted_as_culled():
    """The Spatial dock said "culled nodes 1" with nothing culled: the camera (no bounds)."""
    from renderer import math as fm
    from renderer.scene import Camera, Geometry, Group, Light, Scene
    from renderer.spatial.culling import cull
    from renderer.spatial.scenebvh import scene_bvh

    root = Group("Root")
    s = Scene(root)
    root.add_child(Camera("Camera"))
    root.add_child(Light("Light"))
    root.add_child(Group("Empty"))
    root.add_child(Geometry("cube", "Cube"))
    s.cache.update()
    vp = fm.perspective(45.0, 1.0, 1.0, 20.0) @ fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    r = cull(scene_bvh(s), vp)
    assert r.culled_geometry == 0 and r.culled_nodes == 0
    away = fm.perspective(45.0, 1.0, 1.0, 20.0) @ fm.look_at((0, 0, 5), (0, 0, 10), (0, 1, 0))
    r = cull(scene_bvh(s), away)
    assert r.culled_geometry == 1 and r.culled_nodes == 2  # the root and the cube, not the others
