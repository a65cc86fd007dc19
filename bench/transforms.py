"""How long updating many transforms takes: a batch write plus the world-matrix refresh.

``python -m bench.transforms [N]`` builds a root with N transforms, each with a geometry child,
then times (median of 15) setting all N matrices through a ``TransformBatch`` and refreshing
the world cache, plus the refresh alone when nothing changed and after one edit.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from renderer.scene import Geometry, Group, Scene, Transform


def run(n: int = 100_000, repeats: int = 15) -> dict:
    root = Group("root")
    cube = Geometry("cube")
    ts = [root.add_child(Transform(name=f"t{i}")) for i in range(n)]
    for t in ts[: min(n, 1000)]:
        t.add_child(cube)
    scene = Scene(root)
    t0 = time.perf_counter()
    scene.cache.update()
    flatten = time.perf_counter() - t0
    batch = scene.transform_batch(ts)
    rng = np.random.default_rng(0)
    mats = np.tile(np.eye(4), (n, 1, 1))
    times = []
    for _ in range(repeats):
        mats[:, :3, 3] = rng.normal(size=(n, 3))
        t0 = time.perf_counter()
        batch.set(mats)
        scene.cache.update()
        times.append(time.perf_counter() - t0)
    assert np.allclose(scene.world_matrix(ts[7])[:3, 3], mats[7, :3, 3])
    t0 = time.perf_counter()
    scene.cache.update()
    idle = time.perf_counter() - t0
    ts[5].translation = (1, 2, 3)
    t0 = time.perf_counter()
    scene.cache.update()
    one = time.perf_counter() - t0
    return {"n": n, "update_all_ms": 1e3 * statistics.median(times), "flatten_ms": 1e3 * flatten,
            "idle_ms": 1e3 * idle, "one_edit_ms": 1e3 * one, "one_edit_recomputed": scene.cache.recomputed}


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    r = run(int(argv[0]) if argv else 100_000)
    print(f"transforms: {r['n']:,} set + world refresh: {r['update_all_ms']:.1f} ms (target < 50 ms); "
          f"first flatten {r['flatten_ms']:.0f} ms; refresh with nothing changed {r['idle_ms']:.3f} ms; "
          f"after one edit {r['one_edit_ms']:.2f} ms ({r['one_edit_recomputed']} recomputed)")


if __name__ == "__main__":
    main()
