"""Picking through the scene BVH and the mesh BVHs equals brute-force Moller-Trumbore over
every triangle of every drawn instance: same instance, same triangle, same distance."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # (--import-mode=importlib adds no test dirs)
from spatial_random import random_scene  # noqa: E402

from renderer import math as fm  # noqa: E402
from renderer.geometry import MeshData  # noqa: E402
from renderer.scene import Geometry, Group, Scene, Transform  # noqa: E402
from renderer.spatial.picking import pick, pick_brute  # noqa: E402


def scene_rays(rng, scene, count):
    cache = scene.cache
    b = scene.bounds()
    centre, size = b.mean(axis=0), float(np.linalg.norm(b[1] - b[0]))
    geo = [i for i, n in enumerate(cache.nodes) if n.kind == "geometry"]
    for k in range(count):
        o = rng.normal(size=3)
        o = centre + o * size / np.linalg.norm(o)
        if k % 2:
            i = geo[int(rng.integers(len(geo)))]
            mesh = cache.nodes[i].mesh
            target = fm.transform_point(cache.world[i], mesh.positions[rng.integers(len(mesh.positions))])
        else:
            target = centre + rng.normal(scale=size / 4, size=3)
        yield o, target - o


def same_hit(a, b):
    if a is None or b is None:
        return a is None and b is None
    return (a.instance == b.instance and a.triangle == b.triangle and a.distance == b.distance
            and a.node is b.node and a.path == b.path and np.array_equal(a.point, b.point))


@pytest.mark.parametrize("seed", range(6))
def test_pick_equals_brute_force_on_random_scenes(seed):
    rng = np.random.default_rng(seed)
    scene, transforms = random_scene(rng, count=16)
    hits = 0
    for _ in range(3):
        for o, d in scene_rays(rng, scene, 25):
            fast, slow = pick(scene, o, d), pick_brute(scene, o, d)
            assert same_hit(fast, slow)
            every = pick(scene, o, d, visible_only=False)
            assert same_hit(every, pick_brute(scene, o, d, visible_only=False))
            if fast is not None:
                hits += 1
                u = np.asarray(d) / np.linalg.norm(d)
                assert np.allclose(fast.point, o + fast.distance * u, atol=1e-6 * (1 + fast.distance))
                n = fast.normal
                assert np.isclose(np.linalg.norm(n), 1) and n @ u <= 0 and not n.flags.writeable
                mesh = fast.node.mesh
                v = fm.transform_points(scene.cache.world[fast.instance],
                                        mesh.positions[mesh.indices[fast.triangle]])
                assert abs(n @ (v[1] - v[0])) < 1e-6 * np.linalg.norm(v[1] - v[0]) + 1e-9
                assert abs(n @ (v[2] - v[0])) < 1e-6 * np.linalg.norm(v[2] - v[0]) + 1e-9
                assert scene.cache.nodes[fast.instance] is fast.node
        for t in transforms[: 3]:  # move some and pick again (the BVH refits)
            t.matrix = fm.translate(*rng.uniform(-3, 3, 3)) @ t.matrix
    assert hits > 15


def test_hidden_and_singular_instances_are_not_pickable():
    root = Group("root")
    ball = Geometry("sphere", "ball", params={"radius": 1})
    front = root.add_child(Transform(fm.translate(0, 0, 3), name="front"))
    front.add_child(ball)
    back = root.add_child(Transform(fm.translate(0, 0, -3), name="back"))
    back.add_child(ball)
    flat = root.add_child(Transform(name="flat"))
    flat.add_child(Geometry("cube", "box"))
    scene = Scene(root)
    scene.transform_batch([flat]).set(fm.translate(0, 0, 6)[None] @ fm.scale(3, 3, 0)[None])
    hit = pick(scene, (0, 0, 10), (0, 0, -1))
    assert hit.path[1] is front and np.isclose(hit.distance, 6, atol=0.05)
    assert np.allclose(hit.normal, (0, 0, 1), atol=0.15)  # facing the eye (a facet of the ball)
    front.visible = False
    hit = pick(scene, (0, 0, 10), (0, 0, -1))
    assert hit.path[1] is back and same_hit(hit, pick_brute(scene, (0, 0, 10), (0, 0, -1)))
    assert pick(scene, (0, 0, 10), (0, 0, -1), visible_only=False).path[1] is front
    hit = pick(scene, (0, 0, -10), (0, 0, 1))  # from behind: the normal turns to that side
    assert np.allclose(hit.normal, (0, 0, -1), atol=0.15)


def test_lines_points_and_empty_meshes_are_skipped():
    root = Group("root")
    pts = np.array([[-1, 0, 0], [1, 0, 0]], np.float32)
    root.add_child(Geometry(mesh=MeshData(pts, [[0, 1]], mode="lines")))
    root.add_child(Geometry(mesh=MeshData(np.zeros((0, 3)), np.zeros((0, 3)))))
    scene = Scene(root)
    assert pick(scene, (0, 0, 5), (0, 0, -1)) is None and pick_brute(scene, (0, 0, 5), (0, 0, -1)) is None


def test_non_unit_direction_and_bad_rays():
    root = Group("root")
    root.add_child(Geometry("cube"))
    scene = Scene(root)
    a, b = pick(scene, (0.1, 0.2, 5), (0, 0, -1)), pick(scene, (0.1, 0.2, 5), (0, 0, -7))
    assert same_hit(a, b) and np.isclose(a.distance, 4.5)
    for d in ((np.nan, 0, -1), (0, 0, 0)):
        with pytest.raises(ValueError, match="direction"):
            pick(scene, (0, 0, 5), d)
        with pytest.raises(ValueError, match="direction"):
            pick_brute(scene, (0, 0, 5), d)
