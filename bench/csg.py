"""What CSG nodes cost: evaluations of the course's example and of bigger inputs, a cached
``mesh`` (the key check every render-list rebuild does), one drag step of an operand, and the
visibility pass on a big scene (the generalised Switch check).

``python -m bench.csg [--repeat N]`` prints medians in milliseconds (no pass/fail).
"""

from __future__ import annotations

import argparse
import statistics
import time

from renderer.examples import build_example
from renderer.scene import CSG, Geometry, Group, Scene, Transform
from renderer.spatial.visibility import visibility


def _ms(fn, repeat: int) -> float:
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        out.append((time.perf_counter() - t) * 1e3)
    return statistics.median(out)


def _spheres(n: int):
    """A box minus a sphere of ``n`` x ``n`` quads (2 n^2 triangles), as a scene."""
    root = Group("Root")
    c = root.add_child(CSG("difference", "Body"))
    c.add_child(Geometry("cube", "Box", params={"size": 2.0}))
    t = c.add_child(Transform(translation=(0.5, 0.0, 0.0), name="move"))
    t.add_child(Geometry("sphere", "Ball", params={"radius": 0.9, "slices": n, "stacks": n}))
    return Scene(root), c, t


def _worker(repeat: int) -> None:
    """The app's background path (``app.csg_jobs``, without Qt): a job's arrays to a spawned
    worker process and its result back, against the same evaluation in place."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from app.csg_jobs import _plain, _work

    _, c, _ = _spheres(256)
    job = c.job()
    t = time.perf_counter()
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        pool.submit(int).result()
        start = (time.perf_counter() - t) * 1e3
        trip = _ms(lambda: pool.submit(_work, job.operation, _plain(job), job.name).result(), repeat)
    here = _ms(job.run, repeat)
    print(f"csg: {job.triangles:,} input triangles in the worker process: {trip:.1f} ms "
          f"(in place {here:.1f} ms; starting the worker once {start:.0f} ms)")


def main(argv=None) -> None:
    p = argparse.ArgumentParser(prog="python -m bench.csg")
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args(argv)
    r = args.repeat

    def example():
        s = build_example("csg")
        top = next(n for n in s.root.children if isinstance(n, CSG))
        return top.mesh

    print(f"csg: the course's example (A - B) U (C n D), built and evaluated: {_ms(example, r):.1f} ms")
    for n in (32, 128, 256):
        def first(n=n):
            _, c, _ = _spheres(n)
            return c.mesh
        _, c, t = _spheres(n)
        c.mesh  # noqa: B018 - evaluated once; then only the key is checked
        cached = _ms(lambda c=c: c.mesh, r * 20)
        x = [0.5]

        def drag(c=c, t=t, x=x):
            x[0] = 0.5 - x[0] + 0.01  # a new place each step
            t.translation = (x[0], 0.0, 0.0)
            return c.mesh
        print(f"csg: box minus a sphere of {2 * n * n:,} triangles: evaluate {_ms(first, r):.1f} ms, "
              f"cached mesh {cached:.3f} ms, one drag step {_ms(drag, r):.1f} ms")
    _worker(r)
    root = Group("Root")
    for i in range(100):
        g = root.add_child(Group(f"g{i}"))
        for j in range(100):
            g.add_child(Transform(translation=(i, j, 0), name="t")).add_child(Geometry("cube", "c"))
    s = Scene(root)
    s.cache.update()
    vis = _ms(lambda: visibility(s.cache), r)
    print(f"csg: visibility of 30,000 instances (no CSG in the scene): {vis:.1f} ms")


if __name__ == "__main__":
    main()
