"""renderer.spatial.bsp: Build_BSP_Tree (the course's 2.5.1) checked against brute force.

Every fragment lies on the correct side of every ancestor's plane, the fragments cover their
input polygons exactly (area, plane, linearly interpolated attributes), the strategies keep
their promises, and bad input is refused with a ValueError (or gives the documented empty tree).
"""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # the brute-force helpers next to this file
from bsp_support import ancestor_violation, cyclic_bars, random_triangles, separate_triangles  # noqa: E402

from renderer.spatial.bsp import STRATEGIES, build_bsp
from renderer.spatial.polygons import PolygonSoup


def _soups():
    rng = np.random.default_rng(7)
    return {
        "intersecting": PolygonSoup.from_polygons(random_triangles(rng, 150)),
        "separate": PolygonSoup.from_polygons(separate_triangles(rng, 4)),
        "figure_2_12": PolygonSoup.from_polygons(cyclic_bars()),
    }


SOUPS = _soups()


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("name", sorted(SOUPS))
def test_fragments_lie_on_their_side_of_every_ancestor(name, strategy):
    tree = build_bsp(SOUPS[name], strategy)
    assert ancestor_violation(tree) <= 1e-9 * 10
    # coincident polygons lie on their node's plane
    pl = tree.plane[tree.fragment_node]
    cp = np.repeat(np.arange(tree.polygons.polygon_count), np.diff(tree.polygons.offsets))
    s = np.einsum("ij,ij->i", tree.polygons.positions[tree.polygons.indices], pl[cp, :3])
    assert np.abs(s + pl[cp, 3]).max() <= 1e-6


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("name", sorted(SOUPS))
def test_fragments_cover_the_input_exactly(name, strategy):
    soup = SOUPS[name]
    tree = build_bsp(soup, strategy)
    frag = tree.polygons
    area = np.bincount(frag.origin, frag.areas(), minlength=soup.polygon_count)
    np.testing.assert_allclose(area, soup.areas(), rtol=1e-9, atol=1e-12)
    # every fragment lies in its input polygon's plane, facing the same way
    np.testing.assert_allclose(frag.plane, soup.plane[frag.origin])
    own, _ = (frag.plane, None)
    newell = PolygonSoup.from_arrays(frag.positions, frag.offsets, frag.indices).plane
    assert np.all(np.einsum("ij,ij->i", newell[:, :3], own[:, :3]) > 0.999)
    assert tree.stats["polygons_out"] == frag.polygon_count
    assert tree.stats["polygons_out"] == soup.polygon_count + tree.stats["splits"]
    np.testing.assert_array_equal(frag.owner, soup.owner[frag.origin])


def test_split_attributes_are_the_barycentric_values():
    rng = np.random.default_rng(3)
    tris = random_triangles(rng, 120)
    attrs = [rng.uniform(-1, 1, (3, 5)) for _ in tris]
    soup = PolygonSoup.from_polygons(tris, attributes=attrs)
    tree = build_bsp(soup, "first")
    assert tree.stats["splits"] > 50
    frag = tree.polygons
    corner_frag = np.repeat(np.arange(frag.polygon_count), np.diff(frag.offsets))
    o = frag.origin[corner_frag]
    tri = np.array(tris)[o]  # (C, 3, 3) the input triangle of each fragment corner
    p = frag.positions[frag.indices]
    # barycentric coordinates of every fragment corner in its input triangle
    e1, e2, w = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0], p - tri[:, 0]
    d11, d12, d22 = (np.einsum("ij,ij->i", a, b) for a, b in ((e1, e1), (e1, e2), (e2, e2)))
    dw1, dw2 = np.einsum("ij,ij->i", w, e1), np.einsum("ij,ij->i", w, e2)
    den = d11 * d22 - d12 * d12
    b1, b2 = (d22 * dw1 - d12 * dw2) / den, (d11 * dw2 - d12 * dw1) / den
    bary = np.stack([1 - b1 - b2, b1, b2], 1)
    assert bary.min() >= -1e-9  # inside the triangle
    expect = np.einsum("ck,ckj->cj", bary, np.array(attrs)[o])
    np.testing.assert_allclose(frag.attributes[frag.indices], expect, atol=1e-9)


def test_the_course_first_polygon_is_the_root():
    soup = SOUPS["separate"]
    tree = build_bsp(soup, "first")
    np.testing.assert_allclose(tree.plane[0], soup.plane[0])
    assert 0 in tree.polygons.origin[tree.node_info(0)["polygons"]]
    # the figure 2.12 bars: each bar's plane cuts the others, so the tree has to split
    bars = build_bsp(SOUPS["figure_2_12"], "first")
    assert bars.stats["splits"] >= 1


def test_coincident_polygons_stay_at_the_node_either_facing():
    sq = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    polys = [sq, (sq + [2, 0, 0])[::-1], sq + [0, 0, 1], sq + [0, 0, -1]]
    tree = build_bsp(PolygonSoup.from_polygons(polys), "first")
    root = tree.node_info(0)
    assert sorted(tree.polygons.origin[root["polygons"]]) == [0, 1]  # same plane, both facings
    assert tree.stats["nodes"] == 3 and tree.stats["splits"] == 0
    assert tree.front[0] >= 0 and tree.back[0] >= 0


def test_near_coplanar_points_count_as_on_the_plane():
    sq = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    touching = np.array([[0.5, 0.5, 1e-12], [0.5, 0.5, 1.0], [0.5, 0.9, 1.0]])
    tree = build_bsp(PolygonSoup.from_polygons([sq, touching]), "first")
    assert tree.stats["splits"] == 0  # its corner 1e-12 below the plane is on it
    assert tree.front[0] >= 0 and tree.back[0] == -1


def _mean(strategy, key, seeds=range(4), n=120):
    vals = []
    for s in seeds:
        rng = np.random.default_rng(100 + s)
        soup = PolygonSoup.from_polygons(random_triangles(rng, n, size=0.2))
        vals.append(build_bsp(soup, strategy).stats[key])
    return float(np.mean(vals))


def test_least_splits_splits_less_than_first():
    assert _mean("least_splits", "splits") < _mean("first", "splits")
    assert _mean("mixed", "splits") < _mean("first", "splits")


def test_balanced_depth_is_near_log2():
    rng = np.random.default_rng(5)
    soup = PolygonSoup.from_polygons(separate_triangles(rng, 8))  # 512 disjoint triangles
    bal = build_bsp(soup, "balanced")
    first = build_bsp(soup, "first")
    n = bal.stats["polygons_out"]
    assert bal.stats["depth"] <= 1.5 * np.log2(n) + 2
    assert bal.stats["depth"] < first.stats["depth"]


def test_axis_planes_are_axis_aligned_at_the_top():
    rng = np.random.default_rng(2)
    soup = PolygonSoup.from_polygons(separate_triangles(rng, 4, spread=0.3))  # gaps between
    tree = build_bsp(soup, "axis")
    assert tree.stats["splits"] < build_bsp(soup, "first").stats["splits"]  # cuts in the gaps
    top = tree.plane[tree.depth < 3]
    assert np.all(np.sort(np.abs(top[:, :3]), axis=1)[:, :2] == 0)  # one non-zero component
    assert tree.stats["strategy"] == "axis"


def test_stats_keys():
    tree = build_bsp(SOUPS["intersecting"], "mixed", weight=0.7, candidates=8)
    s = tree.stats
    assert {"nodes", "depth", "polygons_in", "polygons_out", "splits", "strategy",
            "seconds"} <= set(s)
    assert s["nodes"] == tree.node_count and s["depth"] == int(tree.depth.max()) + 1
    assert s["polygons_in"] == SOUPS["intersecting"].polygon_count


def test_node_arrays_are_a_preorder_tree():
    tree = build_bsp(SOUPS["intersecting"], "first")
    n = tree.node_count
    for i in range(n):
        f, b = tree.children(i)
        for c in (f, b):
            if c >= 0:
                assert tree.parent[c] == i and tree.depth[c] == tree.depth[i] + 1
        if f >= 0:
            assert f == i + 1
        if b >= 0:
            assert b == (tree.end[f] if f >= 0 else i + 1)
    info = tree.node_info(0)
    assert info["subtree_polygons"] == tree.polygons.polygon_count and "node 0" in info["label"]
    with pytest.raises(ValueError, match="node"):
        tree.node_info(n)


def test_bad_input():
    sq = [[0, 0, 0], [1, 0, 0], [1, 1, 0]]
    with pytest.raises(ValueError, match="not finite"):
        PolygonSoup.from_polygons([sq, [[0, 0, 0], [np.nan, 0, 0], [0, 1, 0]]])
    with pytest.raises(ValueError, match="zero area"):
        PolygonSoup.from_polygons([sq, [[0, 0, 0], [1, 1, 1], [2, 2, 2]]])
    with pytest.raises(ValueError, match="corners"):
        PolygonSoup.from_polygons([[[0, 0, 0], [1, 0, 0]]])
    soup = PolygonSoup.from_polygons([sq])
    with pytest.raises(ValueError, match="strategy"):
        build_bsp(soup, "random")
    with pytest.raises(ValueError, match="weight"):
        build_bsp(soup, "mixed", weight=2)
    with pytest.raises(ValueError, match="PolygonSoup"):
        build_bsp([sq])
    tree = build_bsp(soup)
    with pytest.raises(ValueError, match="eye"):
        tree.back_to_front([0, np.nan, 0])


def test_a_build_that_splits_past_the_limit_is_refused():
    soup = SOUPS["intersecting"]
    with pytest.raises(ValueError, match="first.*passed 200 fragments"):
        build_bsp(soup, "first", max_polygons=200)
    assert build_bsp(soup, "first", max_polygons=10_000).stats["polygons_out"] <= 10_000


def test_empty_soup_gives_an_empty_tree():
    tree = build_bsp(PolygonSoup.empty())
    assert tree.node_count == 0 and tree.stats["nodes"] == 0 and tree.stats["depth"] == 0
    assert tree.back_to_front((0, 0, 1)).shape == (0,)
    assert tree.front_to_back((0, 0, 1)).shape == (0,)
    assert tree.object_order((0, 0, 1)).shape == (0,)
    assert tree.nearest_object((0, 0, 1)) is None
    assert tree.ray((0, 0, 1), (0, 0, -1)) is None
    assert tree.partition_planes((-1, -1, -1), (1, 1, 1)) == []
    tris, tp = tree.triangulate()
    assert tris.shape == (0, 3) and tp.shape == (0,)
