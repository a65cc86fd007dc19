"""BSP trees of 10,000 polygons: build time per strategy and the back-to-front order per frame.

``python -m bench.bsp [--polygons N] [--frames F] [--strategies first,mixed,...]``.  Two soups
of about ``N`` polygons: "cubes", S1's first N/6 cubes (each with its own rotation, six quads
each, from ``soup_from_scene``), and "triangles", N random triangles in a box (they intersect
one another, so every strategy has to split).  For each soup and strategy: the build time (best
of 3; target < 1 s for "first" and "mixed"), the tree's stats, and the median time of
``back_to_front(eye)`` over F frames of an eye orbiting the soup (target < 5 ms); for the
record, the median ``ray`` from 50 of those eyes towards the centre and one
``partition_planes`` of the soup's box to depth 10.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from renderer.scene import Geometry, Group, Scene, Transform
from renderer.spatial.bsp import STRATEGIES, build_bsp
from renderer.spatial.polygons import PolygonSoup, soup_from_scene

from .scenes import BenchScene

BUILD_TARGET_S = 1.0
ORDER_TARGET_MS = 5.0


def cube_scene(n_polygons: int) -> Scene:
    """S1's first ``n_polygons // 6`` cubes, each with its own transform."""
    bs = BenchScene("S1")
    mats = bs.matrices_at(0)[: max(1, n_polygons // 6)]
    root = Group("root")
    for i, m in enumerate(mats):
        root.add_child(Transform(m, name=f"cube {i}")).add_child(Geometry("cube"))
    return Scene(root)


def cube_soup(n_polygons: int) -> PolygonSoup:
    return soup_from_scene(cube_scene(n_polygons))


def triangle_soup(n_polygons: int, seed: int = 12345) -> PolygonSoup:
    rng = np.random.default_rng(seed)
    side = n_polygons ** (1 / 3)
    c = rng.uniform(0, side, (n_polygons, 1, 3))
    return PolygonSoup.from_polygons(list(c + rng.normal(0, 0.3, (n_polygons, 3, 3))))


def _eyes(soup: PolygonSoup, frames: int):
    lo, hi = soup.positions.min(axis=0), soup.positions.max(axis=0)
    c, r = (lo + hi) / 2, float(np.linalg.norm(hi - lo))
    a = np.linspace(0, 2 * np.pi, frames, endpoint=False)
    return c + r * np.stack([np.cos(a), np.sin(a), 0.4 + 0.2 * np.sin(3 * a)], 1)


def run(name: str, soup: PolygonSoup, strategies, frames: int) -> None:
    print(f"\n{name}: {soup.polygon_count} polygons")
    print(f"  {'strategy':13s} {'build s':>8s} {'nodes':>7s} {'depth':>6s} {'splits':>7s} "
          f"{'out':>7s} {'order ms':>9s} {'ray ms':>7s} {'planes<=10 ms':>13s}")
    for st in strategies:
        best, tree = np.inf, None
        for _ in range(3):
            t0 = time.perf_counter()
            tree = build_bsp(soup, st)
            best = min(best, time.perf_counter() - t0)
        times = []
        for eye in _eyes(soup, frames):
            t0 = time.perf_counter()
            tree.back_to_front(eye)
            times.append(time.perf_counter() - t0)
        ms = statistics.median(times) * 1e3
        eyes = _eyes(soup, 50)
        centre = (soup.positions.min(axis=0) + soup.positions.max(axis=0)) / 2
        rays = []
        for eye in eyes:
            t0 = time.perf_counter()
            tree.ray(eye, centre - eye)
            rays.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        tree.partition_planes(soup.positions.min(axis=0), soup.positions.max(axis=0), max_depth=10)
        planes_ms = (time.perf_counter() - t0) * 1e3
        s = tree.stats
        flag = "" if best < BUILD_TARGET_S and ms < ORDER_TARGET_MS else "  (over target)"
        print(f"  {st:13s} {best:8.3f} {s['nodes']:7d} {s['depth']:6d} {s['splits']:7d} "
              f"{s['polygons_out']:7d} {ms:9.2f} {statistics.median(rays) * 1e3:7.2f} "
              f"{planes_ms:13.1f}{flag}")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(prog="python -m bench.bsp", description=__doc__.splitlines()[0])
    ap.add_argument("--polygons", type=int, default=10_000)
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--strategies", default=",".join(STRATEGIES))
    args = ap.parse_args(argv)
    strategies = [s for s in args.strategies.split(",") if s]
    print(f"BSP of {args.polygons} polygons: build (best of 3, target < {BUILD_TARGET_S:g} s), "
          f"back-to-front order (median of {args.frames} eyes, target < {ORDER_TARGET_MS:g} ms)")
    scene = cube_scene(args.polygons)
    soup_from_scene(scene)  # the cube mesh's merged polygons are cached after the first call
    t0 = time.perf_counter()
    cubes = soup_from_scene(scene)
    print(f"soup_from_scene of {cubes.polygon_count // 6} S1 cubes: "
          f"{(time.perf_counter() - t0) * 1e3:.1f} ms")
    run("cubes (S1's first cubes, 6 quads each)", cubes, strategies, args.frames)
    run("triangles (random, intersecting)", triangle_soup(args.polygons), strategies, args.frames)


if __name__ == "__main__":
    main()
