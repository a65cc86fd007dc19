"""bsp_build's one-step chains (``bsp_chain``): scenes of closed convex objects build the same
valid tree as the level-by-level builder, in few levels.

A convex object's faces each have all the others behind their plane, so the course's routine
makes a chain of back children as deep as the object has faces (coplanar faces sharing a node).
"""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # the brute-force helpers next to this file
from bsp_support import ancestor_violation, order_violations, rays_at  # noqa: E402

from renderer.spatial import bsp_build, bsp_chain, bsp_spine
from renderer.spatial.bsp import build_bsp
from renderer.spatial.polygons import PolygonSoup

ARRAYS = ("plane", "front", "back", "parent", "depth", "end", "node_offsets", "fragment_node")


def uv_sphere(lat=12, lon=16, centre=(0, 0, 0), r=1.0, triangles=False):
    """A closed convex UV sphere: planar quads (two triangles each if ``triangles``) and
    triangles at the poles, facing out."""
    th = np.linspace(0, np.pi, lat + 1)
    ph = np.linspace(0, 2 * np.pi, lon, endpoint=False)
    p = np.stack([np.sin(th)[:, None] * np.cos(ph), np.sin(th)[:, None] * np.sin(ph),
                  np.cos(th)[:, None] * np.ones_like(ph)], -1) * r + np.asarray(centre)
    polys = []
    for i in range(lat):
        for j in range(lon):
            j1 = (j + 1) % lon
            a, b, c, d = p[i, j], p[i + 1, j], p[i + 1, j1], p[i, j1]
            if i == 0:
                polys.append([a, b, c])
            elif i == lat - 1:
                polys.append([a, b, d])
            elif triangles:
                polys += [[a, b, c], [a, c, d]]
            else:
                polys.append([a, b, c, d])
    return polys


def _spheres():
    rng = np.random.default_rng(3)
    polys = []
    for c in rng.uniform(-3, 3, (6, 3)):
        polys += uv_sphere(10, 14, c, float(rng.uniform(0.6, 1.4)), triangles=True)
    return PolygonSoup.from_polygons(polys)


def _shells():
    """Spheres seen from inside (faces facing in: every face has the others in front), and
    one seen from outside: front chains."""
    rng = np.random.default_rng(5)
    polys = []
    for i, c in enumerate(rng.uniform(-3, 3, (4, 3))):
        s = uv_sphere(9, 12, c, float(rng.uniform(0.6, 1.4)), triangles=True)
        polys += s if i == 0 else [p[::-1] for p in s]
    return PolygonSoup.from_polygons(polys)


SPHERES = _spheres()
SHELLS = _shells()


def _level_by_level(monkeypatch, soup, strategy, weight):
    with monkeypatch.context() as m:
        m.setattr(bsp_chain, "CHAIN_MIN", 10 ** 9)
        m.setattr(bsp_spine, "SPINE_MIN", 10 ** 9)
        return build_bsp(soup, strategy, weight=weight)


@pytest.mark.parametrize("scene", ["spheres", "shells"])
@pytest.mark.parametrize(("strategy", "weight"), [
    ("first", 0.5), ("mixed", 0.5), ("mixed", 1.0), ("mixed", 0.0), ("least_splits", 0.5),
    ("balanced", 0.5), ("axis", 0.5), ("axis", 1.0)])
def test_chains_build_the_level_by_level_tree(monkeypatch, strategy, weight, scene):
    soup = SPHERES if scene == "spheres" else SHELLS
    tree = build_bsp(soup, strategy, weight=weight)
    assert tree.stats["chain_nodes"] + tree.stats["spine_nodes"] > 0  # the one-step path ran
    slow = _level_by_level(monkeypatch, soup, strategy, weight)
    assert slow.stats["chain_nodes"] == slow.stats["spine_nodes"] == 0
    assert slow.stats["levels"] == slow.stats["depth"]  # one level per depth without chains
    for a in ARRAYS:
        np.testing.assert_array_equal(getattr(tree, a), getattr(slow, a), err_msg=a)
    np.testing.assert_array_equal(tree.polygons.origin, slow.polygons.origin)
    np.testing.assert_allclose(tree.polygons.positions[tree.polygons.indices],
                               slow.polygons.positions[slow.polygons.indices])


@pytest.mark.parametrize("strategy", ["first", "mixed"])
def test_a_chain_heavy_scene_is_a_valid_bsp(strategy):
    tree = build_bsp(SPHERES, strategy)
    assert ancestor_violation(tree) <= 1e-9
    area = np.bincount(tree.polygons.origin, tree.polygons.areas(),
                       minlength=SPHERES.polygon_count)
    np.testing.assert_allclose(area, SPHERES.areas(), rtol=1e-9)
    rng = np.random.default_rng(11)
    for eye in ([9.0, 1.0, 2.0], [-1.0, -8.0, 0.5], [0.2, 0.1, 0.3]):
        eye = np.asarray(eye)
        dirs = rays_at(tree.polygons, eye, 25, rng)
        assert not order_violations(tree.polygons, tree.back_to_front(eye), eye, dirs)


@pytest.mark.parametrize("strategy", ["first", "least_splits", "balanced", "mixed"])
@pytest.mark.parametrize("triangles", [False, True])
def test_one_convex_object_is_one_chain_of_its_planes(strategy, triangles):
    polys = uv_sphere(12, 16, triangles=triangles)
    soup = PolygonSoup.from_polygons(polys)
    tree = build_bsp(soup, strategy)
    planes = 12 * 16  # one per quad (its two triangles share it) and per pole triangle
    assert tree.node_count == planes and tree.stats["depth"] == planes
    assert (tree.front == -1).all() and tree.stats["splits"] == 0
    np.testing.assert_array_equal(tree.back[:-1], np.arange(1, planes))
    assert np.bincount(tree.fragment_node).max() == (2 if triangles else 1)
    # level by level until a balanced tree would be done, then the rest of the chain at once
    after = int(np.ceil(np.log2(soup.polygon_count))) + bsp_build.CHAIN_AFTER
    assert tree.stats["levels"] <= after + 1 < planes
