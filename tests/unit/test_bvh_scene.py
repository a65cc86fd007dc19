"""The scene BVH: boxes and spheres per instance that contain their subtree's geometry and
each other (child inside parent), kept so by the incremental refit after random moves, and
tight again after ``rebuild``."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # (--import-mode=importlib adds no test dirs)
from spatial_random import random_matrix, random_scene, world_vertices  # noqa: E402

from renderer import math as fm  # noqa: E402
from renderer.scene import Geometry, Group, Scene, Transform  # noqa: E402
from renderer.spatial.bvh import mesh_bvh  # noqa: E402
from renderer.spatial.scenebvh import SceneBVH, scene_bvh  # noqa: E402

TOL = 1e-9


def assert_contains_geometry(scene, bvh):
    for i in range(len(scene.cache.nodes)):
        v = world_vertices(scene, i)
        if not len(v):
            assert bvh.radius[i] == -np.inf or scene.cache.nodes[i].kind == "geometry"
            continue
        assert (v >= bvh.lo[i] - TOL).all() and (v <= bvh.hi[i] + TOL).all(), i
        assert np.linalg.norm(v - bvh.center[i], axis=1).max() <= bvh.radius[i] + TOL, i


def assert_children_inside(scene, bvh):
    cache = scene.cache
    for i in range(1, len(cache.nodes)):
        p = int(cache.parent[i])
        if bvh.radius[i] == -np.inf:
            continue  # an empty child is inside anything
        assert (bvh.lo[i] >= bvh.lo[p] - TOL).all() and (bvh.hi[i] <= bvh.hi[p] + TOL).all()
        reach = np.linalg.norm(bvh.center[i] - bvh.center[p]) + bvh.radius[i]
        assert reach <= bvh.radius[p] + TOL


@pytest.mark.parametrize("seed", range(5))
def test_volumes_contain_geometry_and_children(seed):
    scene, _ = random_scene(np.random.default_rng(seed), count=14)
    bvh = SceneBVH(scene)
    st = bvh.refit()
    assert st.full
    assert_contains_geometry(scene, bvh)
    assert_children_inside(scene, bvh)
    # the tight boxes are the scene's own bounds
    b = scene.cache.bounds()
    fin = np.isfinite(b[:, 0]).all(axis=1)
    assert np.allclose(bvh.lo[fin], b[fin, 0], atol=1e-9) and np.allclose(bvh.hi[fin], b[fin, 1], atol=1e-9)
    assert not fin.all() and (bvh.lo[~fin] == np.inf).all() and (bvh.radius[~fin] == -np.inf).all()


@pytest.mark.parametrize("seed", range(5))
def test_refit_after_random_moves_keeps_containment(seed):
    rng = np.random.default_rng(100 + seed)
    scene, transforms = random_scene(rng, count=16)
    bvh = SceneBVH(scene)
    bvh.refit()
    for _ in range(4):
        for t in rng.choice(transforms, size=min(4, len(transforms)), replace=False):
            t.matrix = random_matrix(rng, spread=float(rng.choice([0.5, 8.0])))
        st = bvh.refit()
        assert not st.full and st.moved > 0 and st.recomputed >= st.moved
        assert_contains_geometry(scene, bvh)
        assert_children_inside(scene, bvh)
        loose = (bvh.lo.copy(), bvh.hi.copy(), bvh.radius.copy())
        tight = SceneBVH(scene)
        tight.rebuild()
        fin = np.isfinite(tight.lo).all(axis=1)
        # refit is never tighter than the tight fit, and the moved leaves are exactly tight
        assert (loose[0][fin] <= tight.lo[fin] + TOL).all() and (loose[1][fin] >= tight.hi[fin] - TOL).all()
        geo = bvh.geometry
        assert np.allclose(loose[0][geo], tight.lo[geo]) and np.allclose(loose[2][geo], tight.radius[geo])
    assert bvh.refit().moved == 0  # nothing moved since


def test_still_inside_stops_and_escape_climbs():
    root = Group("root")
    arm = root.add_child(Transform(name="arm"))
    a = arm.add_child(Transform(fm.translate(-5, 0, 0), name="a"))
    b = arm.add_child(Transform(fm.translate(5, 0, 0), name="b"))
    a.add_child(Geometry("cube"))
    b.add_child(Geometry("cube"))
    scene = Scene(root)
    bvh = scene_bvh(scene)
    bvh.refit()
    ia, iarm = scene.cache.instances(a)[0], scene.cache.instances(arm)[0]
    box_arm = (bvh.lo[iarm].copy(), bvh.hi[iarm].copy())
    a.matrix = fm.translate(-3, 0, 0)  # inwards: still inside the arm's box
    st = bvh.refit()
    assert (st.moved, st.stopped, st.escaped) == (2, 1, 0)
    assert np.array_equal(bvh.lo[iarm], box_arm[0])  # the arm keeps its (now loose) box
    assert np.allclose(bvh.lo[ia], (-3.5, -0.5, -0.5))
    a.matrix = fm.translate(-20, 0, 0)  # out of the arm, and out of the root too
    st = bvh.refit()
    assert st.escaped == 2 and st.stopped == 0  # a -> arm, arm -> root
    assert np.isclose(bvh.lo[iarm, 0], -20.5) and np.isclose(bvh.lo[0, 0], -20.5)
    assert np.isclose(bvh.hi[iarm, 0], 5.5)
    bvh.rebuild()
    assert bvh.stats.full


def test_mesh_change_and_topology_change_refit():
    root = Group("root")
    t = root.add_child(Transform(fm.translate(1, 0, 0)))
    g = t.add_child(Geometry("cube"))
    scene = Scene(root)
    bvh = scene_bvh(scene)
    bvh.refit()
    g.set_params(size=4.0) if "size" in g.params else g.set_primitive("sphere", {"radius": 3.0})
    st = bvh.refit()
    assert st.moved == 1 and not st.full
    assert_contains_geometry(scene, bvh)
    assert_children_inside(scene, bvh)
    root.add_child(Transform(fm.translate(0, 9, 0))).add_child(Geometry("cube"))
    assert bvh.refit().full
    assert_contains_geometry(scene, bvh)


def test_volumes_at_depth_continue_into_mesh_bvhs():
    rng = np.random.default_rng(4)
    scene, _ = random_scene(rng, count=10, hide=False)
    bvh = scene_bvh(scene)
    bvh.refit()
    cache = scene.cache
    top = bvh.max_depth()
    assert top > len(cache.levels) - 1  # meshes go deeper than the graph
    for depth in range(top + 1):
        box, sph = bvh.volumes(depth, "box"), bvh.volumes(depth, "sphere")
        assert len(box) == len(sph) > 0
        assert np.array_equal(box.instance, sph.instance) and np.array_equal(box.node, sph.node)
        for j in range(len(box)):
            i, k = box.instance[j], box.node[j]
            if k < 0:
                assert cache.depth[i] == depth and np.allclose(box.matrix[j], np.eye(4))
                continue
            assert cache.nodes[i].kind == "geometry" and cache.depth[i] < depth
            mb = mesh_bvh(cache.nodes[i].mesh)
            assert mb.depth[k] == depth - cache.depth[i]
            assert np.array_equal(box.lo[j], mb.lo[k]) and np.array_equal(box.matrix[j], cache.world[i])
            # the world sphere holds the node's triangles carried into the world
            tris = mb.triangles[mb.start[k]:mb.start[k] + mb.count[k]]
            mesh = cache.nodes[i].mesh
            v = mesh.positions[mesh.indices[tris]].reshape(-1, 3).astype(np.float64)
            w = cache.world[i]
            vw = v @ w[:3, :3].T + w[:3, 3]
            assert np.linalg.norm(vw - sph.center[j], axis=1).max() <= sph.radius[j] * (1 + 1e-9) + TOL
    mask = np.zeros(len(cache.nodes), bool)
    assert len(bvh.volumes(1, mask=mask)) == 0
    with pytest.raises(ValueError, match="kind"):
        bvh.volumes(0, "cone")
    with pytest.raises(ValueError, match="depth"):
        bvh.volumes(-1)


def test_the_caches_do_not_keep_scenes_or_meshes_alive():
    import gc
    import weakref

    from renderer.spatial import bvh as bvh_module
    from renderer.spatial import scenebvh

    gc.collect()
    before = (len(scenebvh._bvhs), len(bvh_module._cache))
    root = Group("root")
    root.add_child(Transform(fm.translate(1, 2, 3))).add_child(Geometry("sphere", params={"radius": 0.37}))
    scene = Scene(root)
    scene_bvh(scene).refit()
    mesh = root.children[0].children[0].mesh
    mesh_bvh(mesh)
    ref_scene, ref_mesh = weakref.ref(scene), weakref.ref(mesh)
    del scene, root, mesh
    gc.collect()
    assert ref_scene() is None and ref_mesh() is None
    assert len(scenebvh._bvhs) == before[0] and len(bvh_module._cache) == before[1]
