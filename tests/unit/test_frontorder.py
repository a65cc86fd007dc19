"""Nearest-first order of big opaque groups (renderer.gl.frontorder): the rows come nearest
first by their centres' eye depth, inside the rows culling kept and inside each part of a
selection; equal depths keep the tree order; small, blended, line-mode and depth-test-off
groups are left in their order."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.gl.frontorder import MIN_INSTANCES, eligible, front_to_back
from renderer.gl.renderlist import build_render_list
from renderer.scene import Geometry, Group, RenderState, Scene, Transform


def grid(n, state=None, twins=False):
    """``n`` cubes along -z and x in a shuffled tree order (``twins``: pairs at one place)."""
    rng = np.random.default_rng(n)
    root = Group("root")
    parent = root.add_child(RenderState("s", **state)) if state else root
    places = rng.uniform(-20, 0, (n, 3))
    if twins:
        places[1::2] = places[0::2]
    for k, p in enumerate(places):
        t = parent.add_child(Transform(fm.translate(*p), name=f"t{k}"))
        t.add_child(Geometry("cube", f"c{k}"))
    scene = Scene(root)
    return scene, build_render_list(scene, {})


VIEW = fm.look_at((0, 0, 10), (0, 0, 0), (0, 1, 0))


def eye_z(g, scene, rows):
    return (scene.cache.world[np.asarray(g.instances)[rows]][:, :3, 3] @ VIEW[2, :3]) + VIEW[2, 3]


def test_rows_come_nearest_first_and_ties_keep_the_tree_order():
    scene, rl = grid(100, twins=True)
    (g,) = rl.opaque
    rows, k = front_to_back(rl.opaque, scene.cache.world, 1, VIEW, {})[id(g)]
    assert k == 0 and sorted(rows.tolist()) == list(range(100))
    z = eye_z(g, scene, rows)
    assert (np.diff(z) <= 0).all()  # nearest (largest eye z) first
    pos = np.argsort(rows)  # each twin pair (2j, 2j + 1) at one depth: 2j first, as in the tree
    assert (pos[0::2] < pos[1::2]).all()


def test_culled_rows_and_selection_parts_are_sorted_apart():
    scene, rl = grid(100)
    (g,) = rl.opaque
    kept = np.arange(0, 100, 3)
    selected = kept[:5]
    marks = {id(g): (np.concatenate([selected, kept[5:]]), len(selected))}
    rows, k = front_to_back(rl.opaque, scene.cache.world, 1, VIEW, marks)[id(g)]
    assert k == 5 and set(rows[:5].tolist()) == set(selected.tolist())
    assert sorted(rows[5:].tolist()) == sorted(kept[5:].tolist())
    for part in (rows[:5], rows[5:]):
        assert (np.diff(eye_z(g, scene, part)) <= 0).all()
    every = {id(g): (None, 100)}  # all selected: one part
    rows, k = front_to_back(rl.opaque, scene.cache.world, 1, VIEW, every)[id(g)]
    assert k == 100 and (np.diff(eye_z(g, scene, rows)) <= 0).all()


@pytest.mark.parametrize("state", [{"blend": True}, {"polygon_mode": "line"}, {"depth_test": False},
                                   {"depth_write": False}])
def test_groups_whose_picture_depends_on_order_are_left_alone(state):
    scene, rl = grid(100, state)
    (g,) = rl.groups
    assert not eligible(g)
    assert front_to_back(rl.groups, scene.cache.world, 1, VIEW, {}) == {}


def test_small_groups_keep_their_order():
    scene, rl = grid(MIN_INSTANCES - 1)
    assert front_to_back(rl.opaque, scene.cache.world, 1, VIEW, {}) == {}
    scene, rl = grid(MIN_INSTANCES)
    assert len(front_to_back(rl.opaque, scene.cache.world, 1, VIEW, {})) == 1


def test_instance_data_of_some_rows_is_those_rows_of_all():
    scene, rl = grid(80)
    (g,) = rl.opaque
    world = scene.cache.world
    rows = np.array([5, 3, 79, 0, 41], np.int64)
    for normals in (True, False):
        some = g.instance_data(world, normals, rows=rows)
        assert np.array_equal(some, g.instance_data(world, normals)[rows])
    assert g.instance_data(world, False, rows=rows[:0]).shape == (0, 20)
