"""What the selection highlight costs: ms/frame with nothing selected vs with a selection.

``python -m bench.selection [S1 S2] [--frames N] [--wireframe] [--snapshot DIR]``.  A frame is
what the viewport draws (``widgets.viewport.paintGL``): the scene (marking the selection in the
stencil), the overlay (grid, axes, the selection's bounding boxes), the outline pass, then
glFinish, at 1280x720.  S2 selects its icosphere of 1.31 M triangles; S1 selects 100 of its
10,000 cubes (the grid's diagonal, so that the selection spans the screen).  ``--wireframe``
also times the old highlight (the selected meshes drawn again as lines, no outline).

Each variant has its own ``Renderer`` on the same scene (so switching between them never
re-partitions or re-uploads anything), and the variants are timed frame by frame in
alternation (``bench.render._interleaved``), so a slow moment of this shared machine hits all
of them; the ratio printed is the median of the per-frame ratios.  Target: at most 1.10x.
"""

from __future__ import annotations

import argparse
import statistics
import time

import renderer.offscreen as off  # renderer selects PyOpenGL's EGL platform on import
from renderer.gl import Renderer
from renderer.overlay import HIGHLIGHT, Overlay
from renderer.scene import Geometry, RenderState, Transform

from . import frustum_scene
from .scenes import HEIGHT, LIGHT_DIR, WIDTH, BenchScene

TARGET = 1.10


def _selected_paths(scene, key):
    geos = [n for n in scene.nodes if n.kind == "geometry"]  # S2: one; S1: one per cube
    # S1: cube 101 k is at (k, k) on the 100 x 100 grid: the diagonal, so the selection's
    # box covers the whole grid on screen (the outline's worst case for 100 small cubes)
    return [tuple(n.id for n in scene.paths(g)[0]) for g in geos[::101]][:100]


class _Frame:
    """One viewport frame: scene, overlay, outline (``mode``: none | outline | wireframe)."""

    def __init__(self, scene, view, proj, paths, mode):
        self.scene, self.view, self.proj, self.mode = scene, view, proj, mode
        self.r = Renderer()
        self.overlay = Overlay()
        self.overlay.update_selection(scene, paths if mode != "none" else [])
        if mode == "wireframe":  # the old highlight: every selected mesh again, as lines
            cache = scene.cache
            for i in self.overlay.selected:
                t = self.overlay.selection.add_child(Transform(cache.world[i]))
                wire = t.add_child(RenderState("wire", polygon_mode="line"))
                wire.add_child(Geometry(mesh=cache.nodes[i].mesh, name="highlight", color=HIGHLIGHT))
        self.stats = None

    def __call__(self, _i=0):
        ov = self.overlay
        marked = ov.selected if self.mode == "outline" else None
        self.stats = self.r.render(self.scene, self.view, self.proj, selected=marked)
        self.r.render(ov.scene, self.view, self.proj, clear=False)
        if self.mode == "outline" and len(ov.selected):
            errors = self.r.outline(HIGHLIGHT, ov.bounds, self.proj @ self.view)
            assert not errors, errors


def _interleaved(fns, frames, warmup):
    from OpenGL import GL

    for i in range(warmup):
        for fn in fns:
            fn(i)
    GL.glFinish()
    times = [[] for _ in fns]
    n = len(fns)
    for i in range(frames):
        for j in range(n):
            k = (i + j) % n  # rotate which variant goes first
            t0 = time.perf_counter()
            fns[k](warmup + i)
            GL.glFinish()
            times[k].append(1e3 * (time.perf_counter() - t0))
    return times


def run_scene(key, ctx, frames=30, warmup=3, wireframe=False, snapshot=None) -> dict:
    bs = BenchScene(key)
    view, proj, _eye = bs.camera()
    scene, _ = frustum_scene.build(bs, LIGHT_DIR)
    paths = _selected_paths(scene, key)
    modes = ["none", "outline"] + (["wireframe"] if wireframe else [])
    fns = [_Frame(scene, view, proj, paths, m) for m in modes]
    times = _interleaved(fns, frames, warmup)
    if snapshot:
        for fn, m in zip(fns, modes, strict=True):
            fn()
            off.save_png(ctx.read(), f"{snapshot}/selection_{key}_{m}.png")
    out = {"scene": key, "selected": len(fns[1].overlay.selected),
           "triangles": fns[0].stats.triangles, "draw_calls": fns[1].stats.draw_calls}
    base = times[0]
    for m, t in zip(modes, times, strict=True):
        out[f"{m}_ms"] = statistics.median(t)
        out[f"{m}_ratio"] = statistics.median(a / b for a, b in zip(t, base, strict=True))
    for fn in fns:
        fn.r.release()
    return out


def main(argv=None) -> list[dict]:
    p = argparse.ArgumentParser(prog="python -m bench.selection")
    p.add_argument("scenes", nargs="*", default=["S2", "S1"])
    p.add_argument("--frames", type=int, default=30)
    p.add_argument("--wireframe", action="store_true", help="also time the old wireframe highlight")
    p.add_argument("--snapshot", metavar="DIR", help="save each variant's frame as PNG (untimed)")
    args = p.parse_args(argv)
    ctx = off.OffscreenContext(WIDTH, HEIGHT)
    print(f"GL: {ctx.renderer}; {WIDTH}x{HEIGHT}; median of {args.frames} frames after warm-up, "
          "variants interleaved")
    out = []
    for key in args.scenes:
        res = run_scene(key, ctx, args.frames, wireframe=args.wireframe, snapshot=args.snapshot)
        out.append(res)
        ok = "ok" if res["outline_ratio"] <= TARGET else "OVER TARGET"
        line = (f"{key} ({res['selected']:,} selected instance(s), {res['triangles']:,} triangles): "
                f"nothing selected {res['none_ms']:.1f} ms/frame, selected (outline + box) "
                f"{res['outline_ms']:.1f} ms -> {res['outline_ratio']:.3f}x (target {TARGET}x: {ok})")
        if "wireframe_ms" in res:
            line += f"; old wireframe highlight {res['wireframe_ms']:.1f} ms -> {res['wireframe_ratio']:.2f}x"
        print(line)
    ctx.release()
    return out


if __name__ == "__main__":
    main()
