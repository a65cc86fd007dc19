"""ms/frame for the three standard scenes at 1280x720, Frustum beside the bare reference.

``python -m bench.render [S1 S2 S3] [--frames N]``.  Each frame is update (S3) + draw +
glFinish, timed after warm-up, median reported; both drawers run in the same process and
context, one after the other, so their ratio is what to compare.
"""

from __future__ import annotations

import argparse
import statistics
import time

import renderer.offscreen as off  # renderer selects PyOpenGL's EGL platform on import
from renderer.gl import Renderer

from . import bare, frustum_scene
from .scenes import HEIGHT, LIGHT_DIR, WIDTH, BenchScene

TARGETS = {"S1": 1.25, "S2": 1.1, "S3": 1.5}


def _time(fn, frames, warmup):
    from OpenGL import GL  # imported here, after renderer chose the EGL platform

    for i in range(warmup):
        fn(i)
    ts = []
    for i in range(frames):
        t0 = time.perf_counter()
        fn(warmup + i)
        GL.glFinish()
        ts.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(ts)


def run_scene(key, ctx, frames=60, warmup=5, snapshot=None) -> dict:
    from OpenGL import GL

    bs = BenchScene(key)
    view, proj, eye = bs.camera()
    t0 = time.perf_counter()
    ref = bare.BareDraw(bs, LIGHT_DIR)
    ref.draw(view, proj, eye)
    GL.glFinish()
    ref_setup = time.perf_counter() - t0

    def ref_frame(i):
        if bs.animated:
            ref.update(i)
        ref.draw(view, proj, eye)

    bare_ms = _time(ref_frame, frames, warmup)
    if snapshot:
        off.save_png(ctx.read(), f"{snapshot}/{key}_bare.png")
    t0 = time.perf_counter()
    scene, transforms = frustum_scene.build(bs, LIGHT_DIR)
    r = Renderer()
    batch = scene.transform_batch(transforms) if bs.animated else None
    stats = r.render(scene, view, proj)
    GL.glFinish()
    setup = time.perf_counter() - t0
    upd = []

    def frame(i):
        if batch is not None:
            t = time.perf_counter()
            batch.set(bs.matrices_at(i))
            upd.append(time.perf_counter() - t)
        r.render(scene, view, proj)

    ms = _time(frame, frames, warmup)
    stats = r.stats
    if snapshot:
        off.save_png(ctx.read(), f"{snapshot}/{key}_frustum.png")
    assert not stats.gl_errors, stats.gl_errors
    r.release()
    return {"scene": key, "frustum_ms": ms, "bare_ms": bare_ms, "ratio": ms / bare_ms,
            "target": TARGETS[key], "draw_calls": stats.draw_calls, "triangles": stats.triangles,
            "setup_s": setup, "bare_setup_s": ref_setup,
            "update_ms": 1e3 * statistics.median(upd) if upd else None}


def main(argv=None) -> list[dict]:
    p = argparse.ArgumentParser(prog="python -m bench.render")
    p.add_argument("scenes", nargs="*", default=["S1", "S2", "S3"])
    p.add_argument("--frames", type=int, default=60)
    p.add_argument("--snapshot", metavar="DIR", help="save each drawer's last frame as PNG (untimed)")
    args = p.parse_args(argv)
    ctx = off.OffscreenContext(WIDTH, HEIGHT)
    print(f"GL: {ctx.renderer}; {WIDTH}x{HEIGHT}; median of {args.frames} frames after warm-up")
    out = []
    for key in args.scenes:
        res = run_scene(key, ctx, args.frames, snapshot=args.snapshot)
        out.append(res)
        ok = "ok" if res["ratio"] <= res["target"] else "OVER TARGET"
        upd = f", update {res['update_ms']:.2f} ms" if res["update_ms"] is not None else ""
        print(f"{key}: frustum {res['frustum_ms']:.1f} ms/frame, bare reference {res['bare_ms']:.1f} ms"
              f" -> {res['ratio']:.2f}x (target {res['target']}x: {ok}); {res['draw_calls']} draw call(s), "
              f"{res['triangles']:,} triangles, setup {res['setup_s']:.2f} s{upd}")
    ctx.release()
    return out


if __name__ == "__main__":
    main()
