"""Per-frame refit and cull as the renderer does them (the course's 2.4 and 2.6): spheres fitted
only when read still hold everything after several box-only refits; a cull whose level rows
were kept from earlier frames decides exactly as a brute-force test of every box; levels of
thousands of volumes (tested in blocks) and of a few (tested in plain floats) agree with it;
an only child whose box is its parent's is never tested."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # (--import-mode=importlib adds no test dirs)
from spatial_random import random_matrix, random_scene, world_vertices  # noqa: E402

from renderer import math as fm  # noqa: E402
from renderer.scene import Geometry, Group, Scene, Transform  # noqa: E402
from renderer.spatial.culling import cull, frustum_planes  # noqa: E402
from renderer.spatial.scenebvh import SceneBVH, scene_bvh  # noqa: E402

TOL = 1e-9


def brute_kept(lo, hi, planes):
    """Per instance, no hierarchy: is its box not wholly behind one plane?"""
    empty = ~(lo <= hi).all(axis=1)
    lo, hi = np.where(empty[:, None], 0, lo), np.where(empty[:, None], 0, hi)
    c, e = (lo + hi) / 2, (hi - lo) / 2
    s = c @ planes[:, :3].T + planes[:, 3]
    r = e @ np.abs(planes[:, :3]).T
    return ~empty & (s + r >= -1e-9).all(axis=1)


def camera(rng, target=(0, 0, 0), spread=14.0):
    eye = rng.normal(size=3)
    eye *= rng.uniform(0.3, 1.0) * spread / np.linalg.norm(eye)
    view = fm.look_at(eye, np.asarray(target) + rng.normal(scale=2.0, size=3), (0, 0, 1))
    return fm.perspective(rng.uniform(25, 70), rng.uniform(0.7, 1.8), 0.1, 3 * spread) @ view


@pytest.mark.parametrize("seed", range(4))
def test_spheres_fitted_late_hold_everything_after_several_refits(seed):
    rng = np.random.default_rng(40 + seed)
    scene, transforms = random_scene(rng, count=16)
    bvh = SceneBVH(scene)
    bvh.refit()
    for _ in range(4):  # several box refits, the spheres never read in between
        for t in rng.choice(transforms, size=min(5, len(transforms)), replace=False):
            t.matrix = random_matrix(rng, spread=float(rng.choice([0.5, 9.0])))
        bvh.refit()
    cache = scene.cache
    c, r = bvh.center, bvh.radius
    for i in range(len(cache.nodes)):
        v = world_vertices(scene, i)
        if len(v):
            assert np.linalg.norm(v - c[i], axis=1).max() <= r[i] + TOL, i
        p = int(cache.parent[i])
        if p >= 0 and r[i] > -np.inf:
            assert np.linalg.norm(c[i] - c[p]) + r[i] <= r[p] + TOL, i
    tight = SceneBVH(scene)
    geo = bvh.geometry
    assert np.allclose(r[geo], tight.radius[geo]) and np.allclose(c[geo], tight.center[geo])


def cubes(n, side):
    """``n`` cubes, each under its own Transform (an only child), in groups of 50."""
    root = Group("root")
    ts = []
    group = None
    for i in range(n):
        if i % 50 == 0:
            group = root.add_child(Group(f"g{i // 50}"))
        x, y = i % side, i // side
        t = group.add_child(Transform(fm.translate(1.5 * x - 0.75 * side, 1.5 * y - 0.75 * side, 0)))
        t.add_child(Geometry("cube"))
        ts.append(t)
    return Scene(root), ts


@pytest.mark.parametrize("n", [120, 3000])
def test_moving_frames_cull_exactly_as_brute_force(n):
    rng = np.random.default_rng(n)
    scene, ts = cubes(n, int(np.sqrt(n)) + 1)
    bvh = scene_bvh(scene)
    batch = scene.transform_batch(ts)
    base = np.array([t.matrix for t in ts])
    geo = np.flatnonzero(bvh.geometry)
    cam = camera(rng, spread=1.2 * np.sqrt(n))
    for frame in range(6):
        m = base.copy()
        m[:, :3, 3] += rng.normal(scale=0.4 if frame % 2 else 6.0, size=(n, 3))
        batch.set(m)
        if frame % 3 == 2:
            cam = camera(rng, spread=1.2 * np.sqrt(n))
        res = cull(bvh, cam)
        kept = brute_kept(bvh.lo, bvh.hi, frustum_planes(cam))
        assert np.array_equal(res.drawn[geo], kept[geo]), frame
        # every cube's box is its Transform's: no cube is ever tested on its own
        assert res.tested <= 1 + -(-n // 50) + n  # root, groups, transforms
        assert res.culled_geometry + res.drawn_geometry == n
        # tight boxes agree (the refit only ever loosens ancestors)
        tight = SceneBVH(scene)
        assert np.allclose(bvh.lo[geo], tight.lo[geo]) and np.allclose(bvh.hi[geo], tight.hi[geo])
    assert 0 < res.drawn_geometry


def test_kept_rows_follow_a_still_scene_and_a_moved_one():
    scene, ts = cubes(200, 15)
    bvh = scene_bvh(scene)
    rng = np.random.default_rng(7)
    geo = np.flatnonzero(bvh.geometry)
    for k in range(8):
        vp = camera(rng, spread=18.0)
        if k == 4:  # one cube far away: its group's box grows (an escape), its row changes
            ts[3].matrix = fm.translate(0, 0, 60)
        res = cull(bvh, vp)
        assert np.array_equal(res.drawn[geo], brute_kept(bvh.lo, bvh.hi, frustum_planes(vp))[geo]), k
    i = scene.cache.instances(ts[3].children[0])[0]
    top = fm.ortho(-1, 1, -1, 1, 0.1, 10) @ fm.look_at((0, 0, 65), (0, 0, 0), (0, 1, 0))
    assert cull(bvh, top).drawn[i] and cull(bvh, top).drawn_geometry == 1


@pytest.mark.parametrize("seed", range(3))
def test_sphere_culling_after_box_refits_keeps_what_it_sees(seed):
    rng = np.random.default_rng(70 + seed)
    scene, transforms = random_scene(rng, count=18, hide=False)
    bvh = scene_bvh(scene)
    geo = np.flatnonzero(bvh.geometry)
    for _ in range(3):
        for t in rng.choice(transforms, size=min(4, len(transforms)), replace=False):
            t.matrix = random_matrix(rng, spread=6.0)
        vp = camera(rng, spread=12.0)
        box = cull(bvh, vp)  # (box culling: the spheres stay stale)
        sph = cull(bvh, vp, kind="sphere")
        for i in geo:
            v = world_vertices(scene, i)
            clip = v @ vp[:3, :3].T + vp[:3, 3]
            w = v @ vp[3, :3] + vp[3, 3]
            if ((w > 0) & (np.abs(clip) <= w[:, None]).all(axis=1)).any():
                assert box.drawn[i] and sph.drawn[i], i
