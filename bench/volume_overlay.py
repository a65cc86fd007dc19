"""The bounding-volume overlay's costs on the standard scenes (no GL): building the overlay's
line mesh at each depth of S1 (10,000 cubes) and S2 (1.31 M triangles, its mesh BVH's levels),
and the check a still frame pays (the overlay is not rebuilt).

    python -m bench.volume_overlay
"""

from __future__ import annotations

import time

import numpy as np

from renderer.spatial.scenebvh import scene_bvh
from renderer.volume_overlay import VolumeOverlay

from . import frustum_scene
from .scenes import LIGHT_DIR, BenchScene


def _ms(f, repeat: int = 3) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return 1e3 * best


def run(key: str, depths) -> list[str]:
    bs = BenchScene(key)
    scene, _ = frustum_scene.build(bs, LIGHT_DIR)
    bvh = scene_bvh(scene)
    bvh.refit()
    top = bvh.max_depth()
    lines = [f"overlay {key}: combined hierarchy depth {top} (scene graph {len(scene.cache.levels) - 1})"]
    for depth in depths(top):
        for kind in ("box", "sphere"):
            ov = VolumeOverlay()
            ov.set_view(kind, depth)
            keys = iter(range(1, 100))  # a new key: the scene "moved", the overlay is rebuilt
            ms = _ms(lambda ov=ov, keys=keys: ov.update(bvh, key=next(keys)))
            ov.update(bvh, key=0)
            still = _ms(lambda ov=ov: ov.update(bvh, key=0), 20)
            lines.append(f"overlay {key}: depth {depth:2d} {kind:6s} {len(ov.volumes):7,} volumes, "
                         f"{ov.count:6,} drawn, {len(ov.mesh.positions) if ov.mesh else 0:9,} vertices: "
                         f"build {ms:7.1f} ms, still frame {still * 1e3:6.1f} us")
    return lines


def main(argv=None) -> None:
    for line in run("S1", lambda top: [0, 1, 2, 3, top]):
        print(line)
    for line in run("S2", lambda top: [0, 4, 8, top // 2 + 2, top]):
        print(line)


if __name__ == "__main__":
    main()
