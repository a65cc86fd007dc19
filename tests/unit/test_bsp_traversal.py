"""BSP traversals from the eye (the course's Draw_BSP_Tree, figure 2.13) against brute force:
along random rays from the eye the polygons hit (Moller-Trumbore on every fragment) appear in
the back-to-front order in decreasing distance; the depth sort gets figure 2.12 wrong and the
BSP order gets it right; ``ray`` equals the brute-force nearest hit; the object order and the
nearest object agree with the distances of separate objects."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # the brute-force helpers next to this file
from bsp_support import (  # noqa: E402
    cyclic_bars,
    hits,
    order_violations,
    random_triangles,
    rays_at,
    separate_triangles,
)

from renderer import math as fm  # noqa: E402
from renderer.scene import Geometry, Group, Scene, Transform  # noqa: E402
from renderer.spatial.bsp import STRATEGIES, build_bsp  # noqa: E402
from renderer.spatial.polygons import PolygonSoup, depth_sort, soup_from_scene  # noqa: E402


def _cases():
    rng = np.random.default_rng(11)
    return {
        "intersecting": (PolygonSoup.from_polygons(random_triangles(rng, 120)), 1.6),
        "separate": (PolygonSoup.from_polygons(separate_triangles(rng, 4)), 5.0),
        "figure_2_12": (PolygonSoup.from_polygons(cyclic_bars()), 2.0),
    }


CASES = _cases()


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("name", sorted(CASES))
def test_back_to_front_order_is_correct_along_every_ray(name, strategy):
    soup, r = CASES[name]
    tree = build_bsp(soup, strategy)
    rng = np.random.default_rng(hash((name, strategy)) % 2**32)
    for _ in range(3):
        eye = rng.uniform(-r, r, 3) + (2.0 if name == "separate" else 0.0)
        order = tree.back_to_front(eye)
        assert sorted(order) == list(range(tree.polygons.polygon_count))  # each fragment once
        dirs = rays_at(tree.polygons, eye, 60, rng)
        assert order_violations(tree.polygons, order, eye, dirs) == []
        f2b = tree.front_to_back(eye)
        np.testing.assert_array_equal(f2b, order[::-1])
        assert order_violations(tree.polygons, f2b, eye, dirs, far_to_near=False) == []


def test_the_depth_sort_is_wrong_on_figure_2_12_and_the_bsp_is_right():
    soup = CASES["figure_2_12"][0]
    eye = np.array([0.03, -0.02, 6.0])
    view = fm.look_at(eye, (0, 0, 0), (0, 1, 0))
    rng = np.random.default_rng(0)
    dirs = rays_at(soup, eye, 300, rng)
    for key in ("centroid", "farthest"):
        wrong = order_violations(soup, depth_sort(soup, view, key), eye, dirs)
        assert wrong, "the depth sort cannot order three cyclically overlapping polygons"
        d, a, b = wrong[0]  # a ray along which polygon a is farther than b but drawn after it
        t = hits(soup, eye, d)
        order = list(depth_sort(soup, view, key))
        assert t[a] > t[b] and order.index(a) > order.index(b)
    tree = build_bsp(soup)
    assert tree.stats["splits"] >= 1  # BSP removes the cycle by splitting
    bsp_dirs = rays_at(tree.polygons, eye, 300, rng)
    assert order_violations(tree.polygons, tree.back_to_front(eye), eye, bsp_dirs) == []


def test_eye_on_a_plane_draws_front_then_back_without_the_node_polygons():
    sq = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    polys = [sq, sq + [0, 0, 1], sq + [0, 0, -1]]
    tree = build_bsp(PolygonSoup.from_polygons(polys), "first")
    order = tree.back_to_front((5.0, 0.0, 0.0))  # on the root's plane z = 0
    assert list(tree.polygons.origin[order]) == [1, 2]  # front subtree, back subtree
    assert list(tree.polygons.origin[tree.back_to_front((0, 0, 5))]) == [2, 0, 1]
    assert list(tree.polygons.origin[tree.back_to_front((0, 0, -5))]) == [1, 0, 2]


@pytest.mark.parametrize("strategy", ["first", "mixed", "axis"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_ray_equals_the_brute_force_nearest_hit(name, strategy):
    soup, r = CASES[name]
    tree = build_bsp(soup, strategy)
    rng = np.random.default_rng(5)
    for _ in range(3):
        eye = rng.uniform(-r, r, 3) + (2.0 if name == "separate" else 0.0)
        dirs = np.concatenate([rays_at(tree.polygons, eye, 40, rng), rng.normal(size=(20, 3))])
        for d in dirs:
            t = hits(tree.polygons, eye, d)
            k = int(np.argmin(t))
            got = tree.ray(eye, d)
            if not np.isfinite(t[k]):
                assert got is None
                continue
            assert got is not None
            assert got[0] == pytest.approx(t[k], rel=1e-9, abs=1e-12)
            assert t[got[1]] == pytest.approx(t[k], rel=1e-9, abs=1e-12)
            assert got[2] == tree.polygons.owner[got[1]]


def _row_of_cubes():
    root = Group("root")
    for k in range(5):
        t = root.add_child(Transform(translation=(3.0 * k, 0.2 * k, 0.0), rotation=(0, 10 * k, 0)))
        t.add_child(Geometry("cube"))
    return Scene(root)


def test_object_order_and_nearest_object_of_separate_objects():
    scene = _row_of_cubes()
    soup = soup_from_scene(scene)
    cache = scene.cache
    cubes = [i for i, n in enumerate(cache.nodes) if n.kind == "geometry"]
    for strategy in ("first", "balanced", "axis"):
        tree = build_bsp(soup, strategy)
        for eye, expect in (((-5.0, 0.3, 0.4), cubes), ((20.0, 1.0, -0.5), cubes[::-1])):
            eye = np.array(eye)
            # brute force: the cubes by the distance of their centres from the eye
            assert list(tree.object_order(eye, unique=True)) == expect
            assert tree.nearest_object(eye) == expect[0]
            runs = tree.object_order(eye)
            assert list(dict.fromkeys(runs.tolist())) == expect


def test_object_order_follows_every_ray_from_the_eye():
    rng = np.random.default_rng(9)
    soup = PolygonSoup.from_polygons(separate_triangles(rng, 3))
    soup = PolygonSoup.from_arrays(soup.positions, soup.offsets, soup.indices,
                                   owner=np.arange(soup.polygon_count) // 3)  # 3 per object
    tree = build_bsp(soup, "first")
    eye = np.array([-1.5, 1.2, 0.7])
    seq = tree.object_order(eye).tolist()
    for d in rays_at(tree.polygons, eye, 80, rng):
        t = hits(tree.polygons, eye, d)
        hit = np.flatnonzero(np.isfinite(t))
        owners = tree.polygons.owner[hit[np.argsort(t[hit])]].tolist()
        it = iter(seq)  # the owners hit, nearest first, are a subsequence of the order
        assert all(any(o == x for x in it) for o in owners)


def test_a_split_object_is_listed_once_per_piece():
    c = np.array([[0, -1, -1], [0, 1, -1], [0, 1, 1], [0, -1, 1]], float)  # C: plane x = 0
    e = np.array([[-3, 2, -1], [3, 2, -1], [3, 2, 1], [-3, 2, 1]], float)  # E spans it
    soup = PolygonSoup.from_arrays(np.concatenate([c, e]), [0, 4, 8], np.arange(8),
                                   owner=[3, 5])
    tree = build_bsp(soup, "first")
    assert tree.stats["splits"] == 1
    eye = np.array([5.0, 0.0, 0.0])
    assert tree.object_order(eye).tolist() == [5, 3, 5]  # E*, C, E*
    assert tree.object_order(eye, unique=True).tolist() == [5, 3]
    assert tree.object_order((0.0, -3.0, 0.0)).tolist() == [5, 5]  # on C's plane: E*, E*


def test_triangle_order_draws_the_fragments_in_order():
    tree = build_bsp(CASES["intersecting"][0], "first")
    tris, tp = tree.triangulate()
    order = tree.back_to_front((0.5, 2.0, -1.0))
    t_order = tree.triangle_order(order)
    drawn = tp[t_order]
    assert len(t_order) == len(tris)
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    assert np.all(np.diff(rank[drawn]) >= 0) and set(drawn) == set(order)
    # the fans cover each fragment: their areas add up
    a = np.linalg.norm(np.cross(*(tree.polygons.positions[tris[:, k]]
                                  - tree.polygons.positions[tris[:, 0]] for k in (1, 2))), axis=1)
    np.testing.assert_allclose(np.bincount(tp, a / 2), tree.polygons.areas(), rtol=1e-9)


def test_partition_planes_lie_in_their_node_cell_and_the_box():
    soup = CASES["intersecting"][0]
    tree = build_bsp(soup, "first")
    lo, hi = np.full(3, -1.2), np.full(3, 1.2)
    planes = tree.partition_planes(lo, hi)
    assert planes and len({nd for _, _, nd in planes}) == len(planes)
    for corners, depth, node in planes:
        assert depth == tree.depth[node] and len(corners) >= 3
        assert np.all(corners >= lo - 1e-9) and np.all(corners <= hi + 1e-9)
        pl = tree.plane[node]
        assert np.abs(corners @ pl[:3] + pl[3]).max() < 1e-9  # on the node's plane
        cur = node
        while tree.parent[cur] >= 0:
            p = tree.parent[cur]
            s = corners @ tree.plane[p, :3] + tree.plane[p, 3]
            assert (s >= -1e-7).all() if tree.front[p] == cur else (s <= 1e-7).all()
            cur = p
    # the root's plane clipped to the box alone: every node polygon's corner is inside it
    root = [c for c, _, nd in planes if nd == 0][0]
    assert len(root) >= 3


def test_draw_batches_are_runs_of_one_owner_in_painter_order():
    scene = _row_of_cubes()
    tree = build_bsp(soup_from_scene(scene), "mixed")
    eye = np.array([-5.0, 0.3, 0.4])
    tris, owner, offsets = tree.draw_batches(eye)
    order = tree.back_to_front(eye)
    rows = tree.triangle_order(order)
    np.testing.assert_array_equal(tris, tree.triangulate()[0][rows])
    tp = tree.triangulate()[1][rows]
    assert offsets[0] == 0 and offsets[-1] == len(tris)
    for b in range(len(owner)):
        assert set(tree.polygons.owner[tp[offsets[b]:offsets[b + 1]]]) == {owner[b]}
    assert np.all(owner[1:] != owner[:-1])
    # far to near: the cubes come farthest first, one batch each
    cubes = [i for i, n in enumerate(scene.cache.nodes) if n.kind == "geometry"]
    assert owner.tolist() == cubes[::-1]


def test_partition_planes_to_a_depth():
    tree = build_bsp(CASES["separate"][0], "balanced")
    lo, hi = np.zeros(3), np.full(3, 4.0)
    full = {nd: (c, d) for c, d, nd in tree.partition_planes(lo, hi)}
    top = tree.partition_planes(lo, hi, max_depth=2)
    assert top and all(d <= 2 for _, d, _ in top)
    assert {nd for _, _, nd in top} == {nd for nd, (_, d) in full.items() if d <= 2}
    for c, _, nd in top:
        np.testing.assert_allclose(c, full[nd][0])
    some = [nd for nd in list(full)[::7]]
    picked = tree.partition_planes(lo, hi, nodes=some)
    assert [nd for _, _, nd in picked] == sorted(some)
    for c, _, nd in picked:
        np.testing.assert_allclose(c, full[nd][0])
    with pytest.raises(ValueError, match="node ids"):
        tree.partition_planes(lo, hi, nodes=[tree.node_count])


@pytest.mark.parametrize("name", sorted(CASES))
def test_nothing_lies_in_front_of_the_nearest_object(name):
    soup, r = CASES[name]
    owned = PolygonSoup.from_arrays(soup.positions, soup.offsets, soup.indices,
                                    owner=np.arange(soup.polygon_count) + 100)
    tree = build_bsp(owned, "first")
    rng = np.random.default_rng(21)
    for _ in range(4):
        eye = rng.uniform(-r, r, 3) + (2.0 if name == "separate" else 0.0)
        first = int(tree.front_to_back(eye)[0])
        assert tree.nearest_object(eye) == tree.polygons.owner[first]
        # rays from the eye to points of that first fragment hit nothing before it
        tris, tp = tree.triangulate()
        mine = tris[tp == first]
        w = rng.dirichlet((1, 1, 1), 30)
        k = rng.integers(0, len(mine), 30)
        pts = np.einsum("ki,kij->kj", w, tree.polygons.positions[mine[k]])
        for p in pts:
            d = (p - eye) / np.linalg.norm(p - eye)
            t = hits(tree.polygons, eye, d)
            assert t.min() >= np.linalg.norm(p - eye) - 1e-9


def test_eye_path_follows_the_eye_down_the_tree():
    tree = build_bsp(CASES["intersecting"][0], "balanced")
    eye = np.array([0.3, -0.2, 0.9])
    path = tree.eye_path(eye)
    assert path[0][0] == 0
    for (node, side), (nxt, _) in zip(path[:-1], path[1:], strict=True):
        s = tree.plane[node, :3] @ eye + tree.plane[node, 3]
        assert np.sign(s) == side
        assert nxt == (tree.front[node] if side >= 0 else tree.back[node])
    last, side = path[-1]
    assert (tree.front[last] if side >= 0 else tree.back[last]) == -1
    assert tree.eye_path(eye) and build_bsp(PolygonSoup.empty()).eye_path(eye) == []


@pytest.mark.parametrize("strategy", ["first", "mixed", "axis"])
def test_a_scene_of_interpenetrating_cubes(strategy):
    rng = np.random.default_rng(4)
    root = Group("root")
    for k in range(18):  # cubes 0.8 apart: neighbours cut into one another
        t = root.add_child(Transform(translation=tuple(rng.uniform(0, 2.4, 3)),
                                     rotation=tuple(rng.uniform(-40, 40, 3))))
        t.add_child(Geometry("color_cube" if k % 2 else "cube"))
    scene = Scene(root)
    soup = soup_from_scene(scene)
    assert soup.polygon_count == 18 * 6
    tree = build_bsp(soup, strategy)
    assert tree.stats["splits"] > 0
    for eye in ([-3.0, 1.0, 0.5], [5.0, 4.0, -2.0], [1.2, 1.1, 1.3]):  # the last is inside
        eye = np.array(eye)
        order = tree.back_to_front(eye)
        dirs = rays_at(tree.polygons, eye, 80, rng)
        assert order_violations(tree.polygons, order, eye, dirs) == []
    # fragments keep their mesh's attributes, interpolated: a colour cube's colour is its
    # object position (z, x, y: the course's R = z, G = x, B = y) + 0.5 at every fragment
    # corner, split or not
    frag = tree.polygons
    corner_owner = np.repeat(frag.owner, np.diff(frag.offsets))
    cc = np.array([scene.cache.nodes[o].primitive == "color_cube" for o in corner_owner])
    colour, obj = frag.attributes[frag.indices, 5:8], frag.attributes[frag.indices, 9:12]
    assert cc.any()
    np.testing.assert_allclose(colour[cc], obj[cc][:, [2, 0, 1]] + 0.5, atol=1e-9)
