"""The refit's escapes when many instances move at once (bench.animation's spinning cubes): one
parent with many escaping children, many parents with one each, and a mix, grow every parent
exactly to its children's union (box) and past every child's sphere; a spinning scene kept up
frame by frame culls as a brute-force test of its boxes does; the rigid-matrix test the
renderer uses to leave normal matrices out agrees with its definition."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # (--import-mode=importlib adds no test dirs)
from spatial_random import random_matrix  # noqa: E402
from test_culling_refit_frames import brute_kept, camera  # noqa: E402

from renderer import math as fm  # noqa: E402
from renderer.gl.renderlist import rigid_3x3  # noqa: E402
from renderer.scene import Geometry, Group, Scene, Transform  # noqa: E402
from renderer.spatial.culling import cull, frustum_planes  # noqa: E402
from renderer.spatial.scenebvh import SceneBVH  # noqa: E402

TOL = 1e-9


def assert_nested(scene, bvh):
    """Every instance's box and sphere lie inside its parent's."""
    cache = scene.cache
    lo, hi, c, r = bvh.lo, bvh.hi, bvh.center, bvh.radius
    for i in range(1, len(cache.nodes)):
        p = int(cache.parent[i])
        if lo[i, 0] <= hi[i, 0]:
            assert (lo[i] >= lo[p] - TOL).all() and (hi[i] <= hi[p] + TOL).all(), (i, p)
        if r[i] > -np.inf:
            assert np.linalg.norm(c[i] - c[p]) + r[i] <= r[p] + 1e-7, (i, p)


def arms(groups: int, per: int):
    """root > ``groups`` Transforms > ``per`` Transforms each > a cube."""
    root = Group("root")
    leaves = []
    for g in range(groups):
        arm = root.add_child(Transform(fm.translate(4.0 * g, 0, 0), name=f"arm{g}"))
        for k in range(per):
            t = arm.add_child(Transform(fm.translate(0, 1.5 * k, 0), name=f"t{g}.{k}"))
            t.add_child(Geometry("cube", f"cube{g}.{k}"))
            leaves.append(t)
    return Scene(root), leaves


@pytest.mark.parametrize("groups,per,moving", [(1, 6, "all"), (5, 1, "all"), (4, 5, "some")])
def test_escapes_grow_each_parent_to_hold_every_escaping_child(groups, per, moving):
    rng = np.random.default_rng(groups * 10 + per)
    scene, leaves = arms(groups, per)
    bvh = SceneBVH(scene)
    bvh.refit()
    cache = scene.cache
    for step in range(3):
        chosen = leaves if moving == "all" else [t for t in leaves if rng.uniform() < 0.5]
        for t in chosen:  # far out of their arm's box, several siblings at once
            t.matrix = fm.translate(*rng.uniform(-30, 30, 3)) @ fm.rotate(rng.uniform(0, 360), 1, 2, 3)
        st = bvh.refit()
        assert st.escaped >= 1 and not st.full, step
        assert_nested(scene, bvh)  # (reads the spheres: their climb too)
        for g in range(groups):  # each arm (not moved itself) grew just to what it holds
            i = cache.instances(scene.root.children[g])[0]
            kids = np.flatnonzero(cache.parent == i)
            tight = np.minimum(bvh.lo[kids].min(axis=0), bvh.lo[i])
            assert np.array_equal(bvh.lo[i], tight), (step, g)


def test_spinning_scene_culls_as_brute_force_every_frame():
    """Transform(place) > Transform(spin) > cube, every spin moving each frame, as
    bench.animation: the kept level rows, the grown boxes and the camera kept between frames
    decide as a brute-force test does, for two cameras taken in turn."""
    rng = np.random.default_rng(7)
    root = Group("root")
    spins, axes = [], rng.normal(size=(60, 3))
    for k in range(60):
        t = root.add_child(Transform(fm.translate(*rng.uniform(-10, 10, 3)), name=f"place{k}"))
        s = t.add_child(Transform(name=f"spin{k}"))
        s.add_child(Geometry("cube", f"cube{k}"))
        spins.append(s)
    scene = Scene(root)
    bvh = SceneBVH(scene)
    cams = [camera(rng, spread=12.0), camera(rng, spread=12.0)]
    geo = None
    for frame in range(12):
        for k, s in enumerate(spins):
            s.matrix = fm.rotate(17.0 * frame * (1 + k % 5), *axes[k])
        vp = cams[frame % 2]
        res = cull(bvh, vp)
        geo = bvh.geometry
        kept = brute_kept(bvh.lo, bvh.hi, frustum_planes(vp))
        assert np.array_equal(res.drawn[geo], kept[geo]), frame
        assert_nested(scene, bvh)
    assert 0 < int(res.drawn[geo].sum()) < 60  # (the cameras see some cubes, not all)


def rigid_by_definition(m):
    a = m[:, :3, :3]
    g = a @ a.transpose(0, 2, 1)
    s = np.trace(g, axis1=1, axis2=2) / 3.0
    return bool(np.allclose(g, s[:, None, None] * np.eye(3), rtol=0, atol=1e-9 * max(1.0, float(s.max())))
                and (np.linalg.det(a) > 0).all())


def test_rigid_3x3_matches_its_definition():
    rng = np.random.default_rng(3)
    base = np.array([fm.translate(*rng.normal(size=3)) @ fm.rotate(rng.uniform(0, 360), *rng.normal(size=3))
                     @ fm.scale(2.5, 2.5, 2.5) for _ in range(50)])
    def changed(index, factor=1.0, add=0.0):
        m = base.copy()
        m[index] = m[index] * factor + add
        return m

    cases = {
        "rigid": (base, True), "empty": (base[:0], True),
        "one axis scaled": (changed((4, slice(0, 3), 0), 1.01), False),
        "mirrored": (changed((9, slice(0, 3), slice(0, 3)), -1.0), False),
        "sheared": (changed((2, 0, 1), add=1e-5), False),
        "nan": (changed((2, 1, 1), add=np.nan), False),
        "random scales": (np.array([random_matrix(rng) for _ in range(20)]), False),
    }
    for name, (mats, want) in cases.items():
        assert rigid_3x3(mats) is want, name
        if len(mats):
            assert rigid_by_definition(mats) is want, name
