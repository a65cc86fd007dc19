"""Random meshes and scene graphs for the spatial tests (BVH, culling, picking)."""

from __future__ import annotations

import numpy as np

from renderer import math as fm
from renderer.geometry import MeshData
from renderer.scene import Geometry, Group, Scene, Switch, Transform


def soup(rng, n: int = 200, spread: float = 1.0, size: float = 0.3) -> MeshData:
    """``n`` random triangles around the origin, a few of them zero-area."""
    centres = rng.uniform(-spread, spread, (n, 1, 3))
    tris = centres + rng.normal(scale=size, size=(n, 3, 3))
    if n >= 4:
        tris[: n // 20 + 1, 2] = tris[: n // 20 + 1, 1]  # degenerate: two corners coincide
    return MeshData(tris.reshape(-1, 3), np.arange(3 * n).reshape(-1, 3), name="soup")


def random_matrix(rng, spread: float = 4.0) -> np.ndarray:
    axis = rng.normal(size=3)
    m = fm.translate(*rng.uniform(-spread, spread, 3)) @ fm.rotate(rng.uniform(0, 360), *axis)
    return m @ fm.scale(*rng.uniform(0.4, 1.8, 3))


def random_scene(rng, count: int = 12, hide: bool = True):
    """A DAG of Groups, Transforms and a Switch over shared random meshes and primitives.
    Returns ``(scene, transforms)``."""
    meshes = [soup(rng, 150), soup(rng, 40, 0.5, 0.5)]
    geoms = [Geometry(mesh=m, name=f"soup{i}") for i, m in enumerate(meshes)]
    geoms += [Geometry("cube", "cube"), Geometry("sphere", "ball", params={"radius": 0.7})]
    root = Group("root")
    parents, transforms, flat = [root], [], []
    for k in range(count):
        p = parents[int(rng.integers(len(parents)))]
        roll = rng.uniform()
        if roll < 0.55:
            node = Transform(random_matrix(rng), name=f"t{k}")
            transforms.append(node)
        elif roll < 0.75:
            node = Group(f"g{k}")
        elif roll < 0.85:
            node = Switch(f"s{k}")
        else:
            node = Transform(name=f"flat{k}")  # made singular below (only a batch can)
            flat.append(node)
        p.add_child(node)
        parents.append(node)
        node.add_child(geoms[int(rng.integers(len(geoms)))])
    for p in parents[1:]:
        g = geoms[int(rng.integers(len(geoms)))]
        if rng.uniform() < 0.5 and g not in p.children:
            p.add_child(g)  # shared: more paths
    root.add_child(Group("empty"))  # an empty subtree: infinite bounds
    if hide:
        cand = [p for p in parents[1:] if p.kind != "switch"]
        if cand:
            cand[int(rng.integers(len(cand)))].visible = False
    for p in parents:
        if p.kind == "switch":
            p.active = int(rng.integers(-1, len(p.children)))
    scene = Scene(root)
    if flat:
        scene.transform_batch(flat).set(np.array([random_matrix(rng) @ fm.scale(1, 1, 0) for _ in flat]))
    return scene, transforms


def world_vertices(scene, i: int) -> np.ndarray:
    """World positions of every vertex of every geometry instance in instance ``i``'s subtree."""
    cache = scene.cache
    out = [np.zeros((0, 3))]
    for j in range(i, int(cache.end[i])):
        node = cache.nodes[j]
        if node.kind == "geometry":
            p = node.mesh.positions.astype(np.float64)
            w = cache.world[j]
            out.append(p @ w[:3, :3].T + w[:3, 3])
    return np.concatenate(out)
