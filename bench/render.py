"""ms/frame for the three standard scenes at 1280x720, Frustum beside the bare reference.

``python -m bench.render [S1 S2 S3] [--frames N]``.  Each frame is update (S3) + draw +
glFinish, timed after warm-up.  Both drawers run in the same process and context, frame by
frame in alternation, so that a slow moment of this shared machine hits both; the ratio
printed is the median of the per-frame ratios.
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


def _interleaved(a, b, frames, warmup):
    """Time ``a(i)`` and ``b(i)`` (each + glFinish) alternately, swapping which goes first each
    frame, so that both see the same machine; returns the two lists of ms."""
    from OpenGL import GL  # imported here, after renderer chose the EGL platform

    for i in range(warmup):
        a(i)
        b(i)
    GL.glFinish()
    ta, tb = [], []
    for i in range(frames):
        order = ((a, ta), (b, tb)) if i % 2 == 0 else ((b, tb), (a, ta))
        for fn, out in order:
            t0 = time.perf_counter()
            fn(warmup + i)
            GL.glFinish()
            out.append(1e3 * (time.perf_counter() - t0))
    return ta, tb


def run_scene(key, ctx, frames=60, warmup=5, snapshot=None) -> dict:
    from OpenGL import GL

    bs = BenchScene(key)
    view, proj, eye = bs.camera()
    t0 = time.perf_counter()
    ref = bare.BareDraw(bs, LIGHT_DIR)
    ref.draw(view, proj, eye)
    GL.glFinish()
    ref_setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    scene, transforms = frustum_scene.build(bs, LIGHT_DIR)
    r = Renderer()
    batch = scene.transform_batch(transforms) if bs.animated else None
    r.render(scene, view, proj)
    GL.glFinish()
    setup = time.perf_counter() - t0
    upd = []

    def ref_frame(i):
        if bs.animated:
            ref.update(i)
        ref.draw(view, proj, eye)

    def frame(i):
        if batch is not None:
            t = time.perf_counter()
            batch.set(bs.matrices_at(i))
            upd.append(time.perf_counter() - t)
        r.render(scene, view, proj)

    bare_t, ours_t = _interleaved(ref_frame, frame, frames, warmup)
    if snapshot:
        ref_frame(0)
        off.save_png(ctx.read(), f"{snapshot}/{key}_bare.png")
        frame(0)
        off.save_png(ctx.read(), f"{snapshot}/{key}_frustum.png")
    stats = r.stats
    assert not stats.gl_errors, stats.gl_errors
    r.release()
    ms, bare_ms = statistics.median(ours_t), statistics.median(bare_t)
    ratio = statistics.median(o / b for o, b in zip(ours_t, bare_t, strict=True))
    return {"scene": key, "frustum_ms": ms, "bare_ms": bare_ms, "ratio": ratio,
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
              f" -> {res['ratio']:.2f}x (median of per-frame ratios; target {res['target']}x: {ok}); "
              f"{res['draw_calls']} draw call(s), "
              f"{res['triangles']:,} triangles, setup {res['setup_s']:.2f} s{upd}")
    ctx.release()
    return out


if __name__ == "__main__":
    main()
