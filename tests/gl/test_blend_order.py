"""``renderlist.back_to_front`` against brute force: on random scenes of translucent objects
(several meshes, states and a shared subtree), the runs it gives draw every transparent
instance once, in the order a plain sort of the instances by the eye z of their box centres
gives, farthest first; runs are maximal (a new run only for another group or another flag)."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.gl.renderlist import back_to_front, build_render_list
from renderer.scene import Geometry, Group, RenderState, Scene, Transform

MESHES = [("sphere", {"radius": 0.5}), ("cube", {"size": 0.8}), ("torus", {"inner": 0.1, "outer": 0.4})]


def _random_scene(rng, n=40):
    root = Group("root")
    states = [root.add_child(RenderState(f"glass {k}", blend=True, blend_src="src_alpha",
                                         blend_dst="one_minus_src_alpha")) for k in range(2)]
    root.add_child(Geometry("cube", "opaque"))  # not in the transparent order
    shared = Group("shared")
    for i in range(n):
        t = Transform(translation=tuple(rng.uniform(-5, 5, 3)),
                      rotation=tuple(rng.uniform(-180, 180, 3)), scale=tuple(rng.uniform(0.3, 2, 3)))
        prim, params = MESHES[rng.integers(len(MESHES))]
        t.add_child(Geometry(prim, params=params, color=(*rng.uniform(0, 1, 3), 0.5)))
        (shared if i % 7 == 0 else states[rng.integers(2)]).add_child(t)
    for s in states:  # the shared subtree twice, under both states, moved apart
        s.add_child(Transform(translation=tuple(rng.uniform(-3, 3, 3)))).add_child(shared)
    return Scene(root)


def _brute(scene, view):
    cache = scene.cache
    out = []
    for i, node in enumerate(cache.nodes):
        if node.kind != "geometry" or node.name == "opaque":
            continue
        c = cache.world[i] @ np.append(np.asarray(node.mesh.aabb).mean(axis=0), 1.0)
        out.append(((view @ c)[2], i))
    return [i for _z, i in sorted(out)]


@pytest.mark.parametrize("seed", range(6))
def test_back_to_front_is_the_brute_force_sort(seed):
    rng = np.random.default_rng(seed)
    scene = _random_scene(rng)
    rl = build_render_list(scene)
    assert len(rl.opaque) == 1 and len(rl.transparent) > 3
    eye = rng.normal(size=3) * 12
    view = fm.look_at(tuple(eye), (0, 0, 0), (0, 1, 0))
    flags = [rng.random(len(g.instances)) < 0.3 for g in rl.transparent]
    orders, runs = back_to_front(rl.transparent, scene.cache.world, view, flags=flags)
    drawn, run_flags = [], []
    for gi, first, n, flag in runs:
        g = rl.transparent[gi]
        pos = orders[gi][first:first + n]
        assert np.all(flags[gi][pos] == flag)
        drawn += [g.instances[p] for p in pos]
        run_flags.append((gi, flag))
    assert drawn == _brute(scene, view)
    assert all(a != b for a, b in zip(run_flags, run_flags[1:], strict=False))  # maximal runs
    for g, order in zip(rl.transparent, orders, strict=True):
        assert sorted(order.tolist()) == list(range(len(g.instances)))


def test_no_flags_and_a_group_alone_is_one_run():
    rng = np.random.default_rng(7)
    root = Group("root")
    rs = root.add_child(RenderState("glass", blend=True))
    for _ in range(25):
        rs.add_child(Transform(translation=tuple(rng.uniform(-4, 4, 3)))).add_child(Geometry("sphere"))
    scene = Scene(root)
    rl = build_render_list(scene)
    view = fm.look_at((1, 2, 9), (0, 0, 0), (0, 1, 0))
    orders, runs = back_to_front(rl.transparent, scene.cache.world, view)
    assert runs == [(0, 0, 25, False)]
    assert [rl.transparent[0].instances[p] for p in orders[0]] == _brute(scene, view)
