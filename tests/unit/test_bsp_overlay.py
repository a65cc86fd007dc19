"""The BSP panel's overlay geometry (renderer.bsp_overlay): partition-plane outlines lie on
their planes, inside the box and inside their node's cell; a node's highlight is exactly its
polygons; one node's cell clipped on its own equals the engine's clip of every plane; the
panel's visibility runs are the tree's object order with the split pieces (E*) marked."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.bsp_overlay import (
    BSPOverlay,
    cell_polygon,
    clip_convex,
    depth_colours,
    node_highlight,
    node_text,
    plane_outlines,
    scene_soup,
    tree_box,
    visibility_runs,
)
from renderer.examples import build_example
from renderer.scene import Geometry, Group, Scene, Transform
from renderer.spatial.bsp import STRATEGIES, build_bsp
from renderer.spatial.polygons import PolygonSoup, soup_from_scene


def _random_soup(seed, n=40):
    rng = np.random.default_rng(seed)
    polys = []
    for _ in range(n):
        c = rng.uniform(-3, 3, 3)
        u, v = rng.normal(size=3), rng.normal(size=3)
        polys.append(np.array([c, c + u, c + u + v, c + v]) if rng.random() < 0.5
                     else np.array([c, c + u, c + v]))
    return PolygonSoup.from_polygons(polys, owner=rng.integers(0, 5, n))


def _cells_hold(tree, node, corners, tol):
    """Every corner on the node's side of each ancestor's plane."""
    child, parent = node, int(tree.parent[node])
    while parent >= 0:
        sign = 1.0 if tree.front[parent] == child else -1.0
        s = sign * (corners @ tree.plane[parent, :3] + tree.plane[parent, 3])
        assert (s >= -tol).all(), (node, parent, s.min())
        child, parent = parent, int(tree.parent[parent])


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_plane_outlines_lie_on_their_planes_inside_box_and_cell(strategy):
    tree = build_bsp(_random_soup(1), strategy=strategy)
    lo, hi = tree_box(tree)
    pos = tree.polygons.positions
    assert (lo < pos.min(axis=0)).all() and (hi > pos.max(axis=0)).all()
    planes = plane_outlines(tree, lo, hi)
    assert len(planes) > 0
    tol = 1e-7 * float(np.linalg.norm(hi - lo))
    for corners, depth, node in planes:
        assert depth == tree.depth[node]
        assert len(corners) >= 3
        on = corners @ tree.plane[node, :3] + tree.plane[node, 3]
        assert np.abs(on).max() < tol
        assert (corners >= lo - tol).all() and (corners <= hi + tol).all()
        _cells_hold(tree, node, corners, tol)
    # the depth limit keeps exactly the shallow ones
    shallow = plane_outlines(tree, lo, hi, max_depth=1)
    assert {n for _c, _d, n in shallow} == {n for _c, d, n in planes if d <= 1}


def test_one_cell_equals_the_engines_clip_of_every_plane():
    tree = build_bsp(_random_soup(2), strategy="first")
    lo, hi = tree_box(tree)
    full = {node: corners for corners, _d, node in tree.partition_planes(lo, hi)}
    for node in range(tree.node_count):
        mine = cell_polygon(tree, node, lo, hi)
        if node not in full:
            assert len(mine) == 0 or _area(mine) < 1e-9
            continue
        assert len(mine) >= 3
        assert _area(mine) == pytest.approx(_area(full[node]), rel=1e-6, abs=1e-9)
        # the same region (corners may differ by collinear extras): same area and centroid
        np.testing.assert_allclose(_centroid(mine), _centroid(full[node]), atol=1e-6)


def _area(p):
    p = np.asarray(p)
    return 0.5 * np.linalg.norm(sum(np.cross(p[i], p[(i + 1) % len(p)]) for i in range(len(p))))


def _centroid(p):
    """Area centroid of a planar convex polygon (independent of repeated corners)."""
    p = np.asarray(p)
    tri = [(p[0], p[i], p[i + 1]) for i in range(1, len(p) - 1)]
    w = np.array([0.5 * np.linalg.norm(np.cross(b - a, c - a)) for a, b, c in tri])
    c = np.array([(a + b + c) / 3 for a, b, c in tri])
    return (w[:, None] * c).sum(axis=0) / w.sum()


@pytest.mark.parametrize("example", ["cyclic-overlap", "6"])
def test_highlight_is_exactly_the_nodes_polygons(example):
    scene = build_example(example)
    tree = build_bsp(soup_from_scene(scene), strategy="least_splits")
    lo, hi = tree_box(tree)
    ov = BSPOverlay()
    ov.set_tree(tree)
    for node in range(0, tree.node_count, max(1, tree.node_count // 7)):
        ov.set_highlight(node)
        h = ov.highlight_shown
        frags = range(tree.node_offsets[node], tree.node_offsets[node + 1])
        assert len(h["polygons"]) == len(frags)
        for got, f in zip(h["polygons"], frags, strict=True):
            np.testing.assert_array_equal(got, tree.polygons.corners(f))
        # the drawn mesh: those polygons' outlines (and the cell's), one edge per corner
        mesh = ov.highlight_group.children[0].mesh
        loops = list(h["polygons"]) + ([h["cell"]] if len(h["cell"]) else [])
        np.testing.assert_allclose(mesh.positions, np.concatenate(loops), rtol=1e-6, atol=1e-6)
        assert len(mesh.indices) == sum(len(lp) for lp in loops)
        # the fill: fans over exactly those polygons (same area), or nothing for none
        if h["polygons"]:
            fill = ov.fill_group.children[0].mesh
            p = fill.positions.astype(np.float64)[fill.indices]
            tri_area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]),
                                            axis=1).sum()
            assert tri_area == pytest.approx(sum(_area(q) for q in h["polygons"]), rel=1e-5)
            assert ov.fill_or_none() is ov.fill_scene
        else:
            assert ov.fill_or_none() is None
        # the arrow points into the front half-space
        start, tip = h["arrow"]
        pl = tree.plane[node]
        assert tip @ pl[:3] + pl[3] > start @ pl[:3] + pl[3]
        assert ov.highlight_or_none() is ov.highlight_scene
    ov.set_highlight(None)
    assert ov.highlight_or_none() is None
    assert node_highlight(tree, 0, lo, hi)["cell"].shape[1] == 3


def test_overlay_planes_toggle_and_colours():
    tree = build_bsp(_random_soup(3), strategy="balanced")
    ov = BSPOverlay()
    ov.set_tree(tree)
    assert ov.planes_or_none() is None
    ov.set_planes(True, 2)
    assert ov.planes_or_none() is ov.planes_scene
    assert all(d <= 2 for _c, d, _n in ov.planes_shown)
    mesh = ov.planes_group.children[0].mesh
    assert len(mesh.indices) == sum(len(c) for c, _d, _n in ov.planes_shown)
    cols = depth_colours([0, 1, 2], 2)
    np.testing.assert_allclose(cols[0], [1, 0, 0, 1])  # root red
    np.testing.assert_allclose(cols[2], [0, 0, 1, 1])  # the deepest shown blue
    ov.set_planes(False)
    assert ov.planes_or_none() is None
    with pytest.raises(ValueError, match="max depth"):
        ov.set_planes(True, -1)
    with pytest.raises(ValueError, match="out of range"):
        ov.set_highlight(tree.node_count)


def test_clip_convex_against_brute_force():
    sq = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]], float)
    half = clip_convex(sq, [1, 0, 0, -1])  # x >= 1
    assert _area(half) == pytest.approx(2.0)
    assert (half[:, 0] >= 1 - 1e-12).all()
    assert len(clip_convex(sq, [1, 0, 0, -5])) == 0
    np.testing.assert_array_equal(clip_convex(sq, [1, 0, 0, 5]), sq)


def test_scene_soup_keeps_only_the_selected_instance():
    """A node shared under two transforms: the subtree of one path gives that instance's
    polygons only (soup_from_scene(root=node) gives both)."""
    cube = Geometry("cube", "Cube")
    a, b = Transform(fm.translate(-3, 0, 0), name="A"), Transform(fm.translate(3, 0, 0), name="B")
    a.add_child(cube)
    b.add_child(cube)
    root = Group("root")
    root.add_child(a)
    root.add_child(b)
    scene = Scene(root)
    both = soup_from_scene(scene, root=cube)
    one = scene_soup(scene, (root.id, b.id, cube.id))
    assert one.polygon_count * 2 == both.polygon_count
    assert (one.centroids()[:, 0] > 1).all()  # the instance under B, at x = 3
    whole = scene_soup(scene, (root.id,))
    assert whole.polygon_count == both.polygon_count
    with pytest.raises(ValueError, match="nothing is selected"):
        scene_soup(scene, ())
    assert scene_soup(scene).polygon_count == both.polygon_count
    b.visible = False
    with pytest.raises(ValueError, match=r"subtree \(Cube\) has no polygons"):
        scene_soup(scene, (root.id, b.id, cube.id))
    a.visible = False
    with pytest.raises(ValueError, match="the scene has no polygons"):
        scene_soup(scene)


@pytest.mark.parametrize("strategy", ["first", "balanced"])
def test_visibility_runs_are_the_object_order_with_split_pieces_marked(strategy):
    tree = build_bsp(_random_soup(4, 30), strategy=strategy)
    rng = np.random.default_rng(5)
    origin = tree.polygons.origin
    for _ in range(6):
        eye = rng.uniform(-8, 8, 3)
        owners, split = visibility_runs(tree, eye)
        np.testing.assert_array_equal(owners, tree.object_order(eye))
        # brute force: walk the front-to-back fragments, a new run where the owner changes or
        # two pieces of one polygon meet; a run is starred when it holds a piece of a split one
        runs = []
        prev = None
        for f in tree.front_to_back(eye):
            o, g = int(tree.polygons.owner[f]), int(origin[f])
            if prev is None or o != prev[0] or g == prev[1]:
                runs.append([o, False])
            runs[-1][1] |= int((origin == g).sum()) > 1
            prev = (o, g)
        assert [r[0] for r in runs] == owners.tolist()
        assert [r[1] for r in runs] == split.tolist()
    if tree.stats["splits"]:  # every fragment is listed from a point on no plane
        assert split.any()


def test_node_text_names_side_plane_polygons_and_owners():
    scene = build_example("cyclic-overlap")
    tree = build_bsp(soup_from_scene(scene), strategy="first")
    names = {o: scene.cache.nodes[o].name for o in np.unique(tree.polygons.owner)}
    for node in range(tree.node_count):
        text, tip = node_text(tree, node, "front", names)
        info = tree.node_info(node)
        assert text.startswith("front: (")
        k = len(info["polygons"])
        assert f"{k} polygon" in text and f"{k} coincident polygon" in tip
        for o in info["owners"]:
            assert names[o] in tip
        assert f"depth {tree.depth[node]}" in tip
        a = float(tree.plane[node, 0])
        assert f"{0.0 if abs(a) < tree.eps else a:+.2f}" in text


def test_plane_cache_filters_shallower_and_clips_deeper():
    tree = build_bsp(_random_soup(6), strategy="first")
    lo, hi = tree_box(tree)
    cache = {}
    two = plane_outlines(tree, lo, hi, 2, cache)
    assert cache["depth"] == 2
    assert [n for _c, _d, n in two] == [n for _c, d, n in tree.partition_planes(lo, hi) if d <= 2]
    assert plane_outlines(tree, lo, hi, 1, cache) == [p for p in two if p[1] <= 1]
    assert cache["depth"] == 2  # (a filter of what was clipped)
    every = plane_outlines(tree, lo, hi, None, cache)
    assert len(every) == len(tree.partition_planes(lo, hi)) > len(two)
