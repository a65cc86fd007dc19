"""The mesh BVH: its structure encloses its triangles, and a ray query equals brute-force
Moller-Trumbore over every triangle (same distance, same triangle)."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))  # (--import-mode=importlib adds no test dirs)
from spatial_random import soup  # noqa: E402

from renderer.geometry import MeshData  # noqa: E402
from renderer.spatial.bvh import MeshBVH, mesh_bvh  # noqa: E402
from renderer.spatial.picking import ray_triangles  # noqa: E402


def brute(mesh, o, d):
    t = ray_triangles(o, d, mesh.positions[mesh.indices].astype(np.float64))
    if not t.size:
        return None
    k = int(np.argmin(t))
    return (float(t[k]), k) if np.isfinite(t[k]) else None


def rays_at(rng, mesh, count):
    """Rays from outside towards vertices, triangle centres and random points (many graze)."""
    p = mesh.positions.astype(np.float64)
    tri = p[mesh.indices]
    out = []
    for k in range(count):
        o = rng.normal(size=3)
        o *= 4 / np.linalg.norm(o)
        kind = k % 4
        if kind == 0:
            target = p[rng.integers(len(p))]  # a vertex: shared edges and corners
        elif kind == 1:
            target = tri[rng.integers(len(tri))].mean(axis=0)
        elif kind == 2:
            target = rng.uniform(-1.5, 1.5, 3)
        else:  # axis-aligned, often parallel to a slab
            target = o.copy()
            ax = rng.integers(3)
            target[ax] = -o[ax]
            o[(ax + 1) % 3] = target[(ax + 1) % 3] = p[rng.integers(len(p)), (ax + 1) % 3]
        out.append((o, target - o))
    return out


@pytest.mark.parametrize("seed", range(4))
def test_ray_equals_brute_force_on_random_meshes(seed):
    rng = np.random.default_rng(seed)
    mesh = soup(rng, int(rng.integers(5, 600)), spread=1.0, size=float(rng.uniform(0.05, 0.5)))
    bvh = MeshBVH(mesh.positions, mesh.indices, leaf_size=int(rng.integers(1, 6)),
                  sample=int(rng.integers(2, 64)), bottom=8)
    hits = 0
    for o, d in rays_at(rng, mesh, 120):
        want = brute(mesh, o, d)
        assert bvh.ray(o, d) == want
        hits += want is not None
        if want is not None:  # t_max just below the hit excludes it; at it keeps it
            assert bvh.ray(o, d, t_max=want[0]) == want
            assert bvh.ray(o, d, t_max=want[0] * (1 - 1e-6)) != want
    assert hits > 20


def test_structure_encloses_triangles():
    rng = np.random.default_rng(7)
    mesh = soup(rng, 500)
    bvh = MeshBVH(mesh.positions, mesh.indices, leaf_size=3)
    assert sorted(bvh.triangles) == list(range(500))
    p = mesh.positions.astype(np.float64)
    for i in range(bvh.node_count):
        tris = bvh.triangles[bvh.start[i]:bvh.start[i] + bvh.count[i]]
        v = p[mesh.indices[tris]].reshape(-1, 3)
        assert np.array_equal(v.min(axis=0), bvh.lo[i]) and np.array_equal(v.max(axis=0), bvh.hi[i])
        if bvh.left[i] < 0:
            assert 1 <= bvh.count[i] <= 3
        else:
            a, b = bvh.left[i], bvh.left[i] + 1
            assert bvh.count[a] + bvh.count[b] == bvh.count[i] and bvh.start[a] == bvh.start[i]
            assert bvh.start[b] == bvh.start[a] + bvh.count[a]
            assert bvh.depth[a] == bvh.depth[b] == bvh.depth[i] + 1
    for d in range(bvh.max_depth + 1):
        lo, hi = bvh.boxes_at_depth(d)
        c, r = bvh.spheres_at_depth(d)
        nodes = bvh.nodes_at_depth(d)
        assert len(lo) == len(hi) == len(c) == len(r) == len(nodes) > 0
        for j, i in enumerate(nodes):
            tris = bvh.triangles[bvh.start[i]:bvh.start[i] + bvh.count[i]]
            v = p[mesh.indices[tris]].reshape(-1, 3)
            assert np.linalg.norm(v - c[j], axis=1).max() <= r[j] * (1 + 1e-12)
    assert not bvh.lo.flags.writeable and not bvh.triangles.flags.writeable


def test_sah_separates_two_clusters():
    """Two far-apart clusters of 150 and 50 triangles: the root's SAH split puts each cluster in
    its own child (halving by count could not)."""
    rng = np.random.default_rng(3)
    a, b = soup(rng, 150, 0.5, 0.1), soup(rng, 50, 0.5, 0.1)
    pos = np.vstack([a.positions, b.positions + np.float32([50, 0, 0])])
    mesh = MeshData(pos, np.arange(len(pos)).reshape(-1, 3))
    bvh = MeshBVH(mesh.positions, mesh.indices, bottom=4)
    left = bvh.left[0]
    assert bvh.hi[left, 0] < 10 and bvh.lo[left + 1, 0] > 40
    assert bvh.count[left] == 150 and bvh.count[left + 1] == 50


def test_degenerate_meshes():
    empty = MeshData(np.zeros((0, 3)), np.zeros((0, 3)))
    bvh = mesh_bvh(empty)
    assert bvh.node_count == 0 and bvh.ray((0, 0, 5), (0, 0, -1)) is None and bvh.max_depth == -1
    # all triangles the same (coincident centroids): halved by index, still exact
    one = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    same = MeshData(np.tile(one, (40, 1)), np.arange(120).reshape(-1, 3))
    bvh = MeshBVH(same.positions, same.indices, leaf_size=2)
    assert bvh.count[bvh.left < 0].max() <= 2
    o, d = np.array([0.2, 0.2, 3.0]), np.array([0, 0, -1.0])
    assert bvh.ray(o, d) == brute(same, o, d)
    # only zero-area triangles: nothing can be hit
    flat = MeshData(np.array([[0, 0, 0], [1, 1, 1], [2, 2, 2]], np.float32), [[0, 1, 2]])
    assert mesh_bvh(flat).ray((1, 1, 5), (0, 0, -1)) is None


def test_ray_parallel_to_a_slab():
    """A flat square in z = 0; rays along x through its plane and just above it."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
    mesh = MeshData(pos, [[0, 1, 2], [0, 2, 3]])
    bvh = mesh_bvh(mesh)
    for o in ([-1, 0.5, 0.0], [-1, 0.5, 1e-9], [-1, 0.5, -1.0]):
        assert bvh.ray(o, (1, 0, 0)) is None  # in or beside the plane: parallel, no hit
    o, d = np.array([0.25, 0.5, 2]), np.array([0, 0, -1.0])
    assert bvh.ray(o, d) == brute(mesh, o, d) is not None
    t, k = bvh.ray((0.75, 0.25, 2), (0, 0, -2))  # t in units of the direction
    assert np.isclose(t, 1.0) and k == 0


def test_bad_rays_raise():
    bvh = mesh_bvh(soup(np.random.default_rng(1), 10))
    for d in ([np.nan, 0, 1], [0, 0, 0], [np.inf, 0, 0]):
        with pytest.raises(ValueError, match="direction"):
            bvh.ray((0, 0, 0), d)
    with pytest.raises(ValueError, match="origin"):
        bvh.ray((np.nan, 0, 0), (0, 0, 1))
    with pytest.raises(ValueError, match="t_max"):
        bvh.ray((0, 0, 0), (0, 0, 1), t_max=np.nan)
    with pytest.raises(ValueError, match="leaf_size"):
        MeshBVH(np.zeros((3, 3)), [[0, 1, 2]], leaf_size=0)
    with pytest.raises(ValueError, match="not a triangle mesh"):
        mesh_bvh(MeshData(np.zeros((2, 3)), [[0, 1]], mode="lines"))


def test_mesh_bvh_is_cached_per_mesh_and_rebuilt_when_its_arrays_change():
    mesh = soup(np.random.default_rng(2), 30)
    a = mesh_bvh(mesh)
    assert mesh_bvh(mesh) is a
    moved = mesh.positions + np.float32(10)
    moved.flags.writeable = False
    mesh.positions = moved
    b = mesh_bvh(mesh)
    assert b is not a and np.allclose(b.lo[0], a.lo[0] + 10)


@pytest.mark.parametrize("case", ["far", "flat"])
def test_far_from_the_origin_and_coplanar_meshes(case):
    rng = np.random.default_rng(11)
    base = soup(rng, 300, 1.0, 0.2)
    pos = base.positions.astype(np.float64)
    if case == "far":
        pos = pos + 1e5
    else:
        pos[:, 2] = 0.0  # every triangle in one plane: zero-thickness boxes
    mesh = MeshData(pos, base.indices)
    bvh = MeshBVH(mesh.positions, mesh.indices, bottom=16)
    hits = 0
    for o, d in rays_at(rng, MeshData(pos - pos.mean(axis=0), base.indices), 80):
        o = o + pos.mean(axis=0)
        want = brute(mesh, o, d)
        assert bvh.ray(o, d) == want
        hits += want is not None
    assert hits > 5
