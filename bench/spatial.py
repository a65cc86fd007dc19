"""The spatial structures' costs: ``python -m bench.spatial``.

S2 (one icosphere of 1.31 M triangles): the mesh BVH build, and a pick (median over random
rays from around the camera that hit the sphere) through the BVH against brute-force
Moller-Trumbore.  S1 (10,000 cubes): frustum culling per frame (median while the camera
orbits), the refit after moving 1,000 random cubes, and a pick.  S3 (1,000 cubes, every one
moving every frame): the refit and cull the renderer does per frame.  Each line prints its
target.
"""

from __future__ import annotations

import math
import statistics
import sys
import time

import numpy as np

from renderer import math as fm
from renderer.spatial.bvh import MeshBVH, mesh_bvh
from renderer.spatial.culling import cull
from renderer.spatial.picking import pick, pick_brute
from renderer.spatial.scenebvh import scene_bvh

from . import frustum_scene
from .scenes import HEIGHT, LIGHT_DIR, WIDTH, BenchScene


def _ms(times) -> float:
    return 1e3 * statistics.median(times)


CPU: dict[str, list] = {}  # the same timings in process CPU time (the machine may be shared)


def _timed(f, *args, key=None):
    c0, t0 = time.process_time(), time.perf_counter()
    r = f(*args)
    t1, c1 = time.perf_counter(), time.process_time()
    if key:
        CPU.setdefault(key, []).append(c1 - c0)
    return r, t1 - t0


def _cpu(key) -> str:
    return f"CPU {_ms(CPU[key]):.2f} ms" if key in CPU else ""


def _rays(rng, eye, radius, count):
    """Rays from near the eye towards random points inside the sphere of ``radius``."""
    out = []
    for _ in range(count):
        o = eye + rng.normal(scale=0.05 * radius, size=3)
        target = rng.normal(size=3)
        target *= 0.9 * radius * rng.uniform() ** (1 / 3) / np.linalg.norm(target)
        d = target - o
        out.append((o, d / np.linalg.norm(d)))
    return out


def s2(rays: int = 200, brute: int = 5) -> dict:
    bs = BenchScene("S2")
    scene, _ = frustum_scene.build(bs, LIGHT_DIR)
    mesh = scene.root.children[1].children[0].children[0].mesh
    _, build = _timed(MeshBVH, mesh.positions, mesh.indices, key="build")
    mesh_bvh(mesh)  # the cached one pick uses
    _, eye = bs.camera()[:2], bs.camera()[2]
    rng = np.random.default_rng(2)
    pick(scene, *(_rays(rng, eye, 1.0, 1)[0]))  # the scene BVH's first fit
    times, hits = [], 0
    rs = _rays(rng, eye, bs.radius, rays)
    for o, d in rs:
        h, dt = _timed(pick, scene, o, d, key="s2pick")
        times.append(dt)
        hits += h is not None
    bt, same = [], 0
    for o, d in rs[:brute]:
        hb, dt = _timed(pick_brute, scene, o, d)
        bt.append(dt)
        h = pick(scene, o, d)
        same += h is not None and hb is not None and h.triangle == hb.triangle
    return {"build_s": build, "pick_ms": _ms(times), "hits": hits, "rays": rays,
            "brute_ms": _ms(bt), "same": same, "brute": brute, "triangles": bs.triangles}


def s1(frames: int = 60, moves: int = 15, rays: int = 50) -> dict:
    bs = BenchScene("S1")
    scene, transforms = frustum_scene.build(bs, LIGHT_DIR)
    view, proj, eye = bs.camera()
    bvh = scene_bvh(scene)
    _, first = _timed(bvh.refit)
    # culling while the camera orbits (closer than the framing camera, so some is culled)
    dist = 0.6 * float(np.linalg.norm(eye))
    times, culled = [], []
    for f in range(frames):
        az = math.radians(45 + 6 * f)
        e = dist * np.array([math.cos(az) * 0.87, math.sin(az) * 0.87, 0.5])
        vp = fm.perspective(45.0, WIDTH / HEIGHT, 1.0, 4 * dist) @ fm.look_at(e, (0, 0, 0), (0, 0, 1))
        r, dt = _timed(cull, bvh, vp, key="cull")
        times.append(dt)
        culled.append(r.culled_geometry)
    # refit after moving 1,000 random cubes (a third far enough to escape their parent box)
    rng = np.random.default_rng(3)
    rt, rt_all, stats = [], [], None
    mats = bs.matrices_at(0)
    for _ in range(moves):
        pick_ = rng.choice(len(transforms), 1000, replace=False)
        batch = scene.transform_batch([transforms[i] for i in pick_])
        m = mats[pick_].copy()
        far = rng.choice([0.2, 20.0], (1000, 1), p=[2 / 3, 1 / 3])
        m[:, :3, 3] += rng.normal(size=(1000, 3)) * far
        batch.set(m)
        t0 = time.perf_counter()
        scene.cache.update()
        t1, c1 = time.perf_counter(), time.process_time()
        stats = bvh.refit()
        t2 = time.perf_counter()
        CPU.setdefault("refit", []).append(time.process_time() - c1)
        rt.append(t2 - t1)
        rt_all.append(t2 - t0)
        mats[pick_] = m
    _, rebuild = _timed(bvh.rebuild)
    # picks
    pt, bt = [], []
    for o, d in _rays(rng, eye, bs.radius * 0.7, rays):
        pt.append(_timed(pick, scene, o, d, key="s1pick")[1])
        if len(bt) < 5:
            bt.append(_timed(pick_brute, scene, o, d)[1])
    return {"first_fit_ms": 1e3 * first, "cull_ms": _ms(times), "culled": statistics.median(culled),
            "n": bs.n, "refit_ms": _ms(rt), "refit_all_ms": _ms(rt_all), "stats": stats,
            "rebuild_ms": 1e3 * rebuild, "pick_ms": _ms(pt), "brute_ms": _ms(bt)}


def s3(frames: int = 150, warm: int = 20) -> dict:
    """Refit + cull per frame (as the renderer calls it) with all 1,000 cubes moving."""
    bs = BenchScene("S3")
    scene, transforms = frustum_scene.build(bs, LIGHT_DIR)
    batch = scene.transform_batch(transforms)
    view, proj, _ = bs.camera()
    vp = proj @ view
    bvh = scene_bvh(scene)
    mats = [bs.matrices_at(i) for i in range(frames)]
    rt, ct, tt, res, stats = [], [], [], None, None


    for i in range(frames):
        batch.set(mats[i])
        scene.cache.update()  # (the world matrices: the renderer's, not the BVH's)
        c0, t0 = time.process_time(), time.perf_counter()
        st = bvh.refit()
        t1 = time.perf_counter()
        res = cull(bvh, vp, visible=bvh.visible())
        t2, c2 = time.perf_counter(), time.process_time()
        if i >= warm:
            rt.append(t1 - t0)
            ct.append(t2 - t1)
            tt.append(t2 - t0)
            CPU.setdefault("s3", []).append(c2 - c0)
            stats = st
    return {"ms": _ms(tt), "refit_ms": _ms(rt), "cull_ms": _ms(ct), "stats": stats, "res": res,
            "n": len(transforms)}


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    a = s2()
    print("spatial: wall-clock medians (and in process CPU time, which a busy machine inflates less)")
    print(f"spatial S2: mesh BVH build for {a['triangles']:,} triangles: {a['build_s']:.2f} s "
          f"(CPU {CPU['build'][0]:.2f} s) (target < 2 s)")
    print(f"spatial S2: pick through the BVH {a['pick_ms']:.2f} ms median over {a['rays']} rays "
          f"({a['hits']} hit; {_cpu('s2pick')}) (target < 10 ms); brute force {a['brute_ms']:.0f} ms "
          f"({a['brute_ms'] / a['pick_ms']:.0f}x slower; {a['same']}/{a['brute']} same triangle)")
    b = s1()
    st = b["stats"]
    print(f"spatial S1: cull {b['n']:,} cubes {b['cull_ms']:.2f} ms per frame, median while orbiting "
          f"({b['culled']:.0f} cubes culled; {_cpu('cull')}) (target < 2 ms); "
          f"first fit {b['first_fit_ms']:.1f} ms")
    print(f"spatial S1: refit after moving 1,000 cubes {b['refit_ms']:.2f} ms ({_cpu('refit')}) "
          f"(target < 5 ms); "
          f"with the world-matrix refresh {b['refit_all_ms']:.2f} ms; last: {st.recomputed} recomputed, "
          f"{st.stopped} still inside their parent, {st.escaped} escaped; "
          f"tight rebuild {b['rebuild_ms']:.1f} ms")
    c = s3()
    st, res = c["stats"], c["res"]
    print(f"spatial S3: refit + cull per frame with all {c['n']:,} cubes moving {c['ms']:.2f} ms "
          f"({_cpu('s3')}) (target < 1 ms): refit {c['refit_ms']:.2f} ms ({st.recomputed} recomputed, "
          f"{st.stopped} still inside their parent, {st.escaped} escaped), cull {c['cull_ms']:.2f} ms "
          f"({res.tested} tests, {res.culled_geometry} cubes culled)")
    print(f"spatial S1: pick {b['pick_ms']:.2f} ms ({_cpu('s1pick')}); brute force {b['brute_ms']:.1f} ms "
          f"({b['brute_ms'] / b['pick_ms']:.0f}x slower)")


if __name__ == "__main__":
    main()
