"""ms/frame of 1,000 spinning cubes driven by Spin nodes, beside the bare reference and S3.

``python -m bench.animation [--frames N]``.  The scene is S3's (``bench.scenes``: 1,000 cubes on
a 10 x 10 x 10 grid, each spinning about its own axis at its own rate), built three ways and
drawn in one run, frame by frame in alternation (so that a slow moment of this shared machine
hits all three):

- bare: the bare PyOpenGL reference (``bench.bare``: one instanced draw, one buffer upload);
- batch: Frustum with S3's ``TransformBatch`` (the matrices computed outside, set in one write);
- animators: Frustum with a ``Transform`` (the cube's place) over a ``Spin`` (its axis, rate and
  start angle) per cube, posed by ``Scene.seek`` from the frame's time: the animation system's
  own cost (finding the animators, evaluating them, writing the pool) is inside the frame.

- tree order: the animators again with ``Renderer.front_to_back`` False (the cubes drawn in
  the scene's order, not nearest first: ``renderer.gl.frontorder``), to show what that
  ordering saves (the depth test rejecting hidden fragments before they are shaded) apart
  from the CPU work of the frame.

The target is animators <= 1.2x bare (the ratio printed is the median of per-frame ratios);
animators / batch says what the animation system adds over hand-written batch updates.  The
animators' image is checked against the batch's (the same poses: the same pixels), and the
tree order's against the animators' (the same pixels exactly).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

import renderer.offscreen as off  # renderer selects PyOpenGL's EGL platform on import
from renderer.gl import Renderer
from renderer.scene import Geometry, Spin, Transform

from . import bare, frustum_scene
from .scenes import DT, HEIGHT, LIGHT_DIR, WIDTH, BenchScene

TARGET = 1.2


def build_spinning(bs):
    """S3 as a scene of Spin nodes: Transform(place) > Spin(axis, rate, phase) > cube, under
    ``frustum_scene.build``'s light, material and state."""
    scene, transforms = frustum_scene.build(Cubeless(bs), LIGHT_DIR)
    state = scene.root.children[1].children[0]
    for i in range(bs.n):
        t = state.add_child(Transform(translation=tuple(bs.translations[i]), name=f"cube {i}"))
        spin = t.add_child(Spin(f"spin {i}", axis=tuple(bs.axes[i]), rate=math.degrees(bs.omegas[i]),
                                phase=math.degrees(bs.angles0[i])))
        spin.add_child(Geometry("cube", "cube", color=tuple(bs.colors[i])))
    return scene


class Cubeless:
    """``bs`` with no cubes, for ``frustum_scene.build`` to make the rest of the scene."""

    def __init__(self, bs):
        self.key, self.n = bs.key, 0

    def matrices_at(self, frame=0):
        return np.zeros((0, 4, 4))


def _interleaved(fns, frames, warmup):
    from OpenGL import GL

    for i in range(warmup):
        for fn in fns:
            fn(i)
    GL.glFinish()
    times = [[] for _ in fns]
    for i in range(frames):
        order = list(range(len(fns)))
        k = i % len(fns)
        order = order[k:] + order[:k]  # who goes first rotates
        for j in order:
            t0 = time.perf_counter()
            fns[j](warmup + i)
            GL.glFinish()
            times[j].append(1e3 * (time.perf_counter() - t0))
    return times


def run(frames=60, warmup=5) -> dict:
    from OpenGL import GL

    ctx = off.OffscreenContext(WIDTH, HEIGHT)
    bs = BenchScene("S3")
    view, proj, eye = bs.camera()
    ref = bare.BareDraw(bs, LIGHT_DIR)
    batch_scene, transforms = frustum_scene.build(bs, LIGHT_DIR)
    batch = batch_scene.transform_batch(transforms)
    t0 = time.perf_counter()
    anim_scene = build_spinning(bs)
    build_s = time.perf_counter() - t0
    r_batch, r_anim, r_tree = Renderer(), Renderer(), Renderer()
    r_tree.front_to_back = False
    seek_ms = []

    def bare_frame(i):
        ref.update(i)
        ref.draw(view, proj, eye)

    def batch_frame(i):
        batch.set(bs.matrices_at(i))
        r_batch.render(batch_scene, view, proj)

    def anim_frame(i):
        t = time.perf_counter()
        anim_scene.seek(i * DT)
        seek_ms.append(1e3 * (time.perf_counter() - t))
        r_anim.render(anim_scene, view, proj)

    def tree_frame(i):
        anim_scene.seek(i * DT)
        r_tree.render(anim_scene, view, proj)

    tb, tbatch, tanim, ttree = _interleaved([bare_frame, batch_frame, anim_frame, tree_frame], frames,
                                            warmup)
    batch_frame(7)
    img_batch = ctx.read()
    anim_frame(7)
    img_anim = ctx.read()
    tree_frame(7)
    img_tree = ctx.read()
    diff = np.abs(img_batch.astype(int) - img_anim.astype(int)).max(axis=2)
    assert not r_anim.stats.gl_errors, r_anim.stats.gl_errors
    res = {
        "bare_ms": statistics.median(tb), "batch_ms": statistics.median(tbatch),
        "anim_ms": statistics.median(tanim),
        "anim_vs_bare": statistics.median(a / b for a, b in zip(tanim, tb, strict=True)),
        "batch_vs_bare": statistics.median(a / b for a, b in zip(tbatch, tb, strict=True)),
        "anim_vs_batch": statistics.median(a / b for a, b in zip(tanim, tbatch, strict=True)),
        "tree_ms": statistics.median(ttree),
        "tree_vs_bare": statistics.median(a / b for a, b in zip(ttree, tb, strict=True)),
        "seek_ms": statistics.median(seek_ms), "build_s": build_s,
        "same_image": float((diff > 2).mean()) < 1e-3, "draw_calls": r_anim.stats.draw_calls,
        "tree_same_image": bool(np.array_equal(img_tree, img_anim)),
        "renderer": ctx.renderer,
    }
    r_batch.release()
    r_anim.release()
    r_tree.release()
    GL.glFinish()
    ctx.release()
    return res


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(prog="python -m bench.animation")
    p.add_argument("--frames", type=int, default=60)
    args = p.parse_args(argv)
    res = run(args.frames)
    ok = "ok" if res["anim_vs_bare"] <= TARGET else "OVER TARGET"
    print(f"GL: {res['renderer']}; {WIDTH}x{HEIGHT}; median of {args.frames} frames after warm-up")
    print(f"animation (1,000 spinning cubes, Spin nodes): {res['anim_ms']:.1f} ms/frame "
          f"(seek {res['seek_ms']:.2f} ms), bare reference {res['bare_ms']:.1f} ms -> "
          f"{res['anim_vs_bare']:.2f}x (target {TARGET}x: {ok}); TransformBatch (S3) "
          f"{res['batch_ms']:.1f} ms = {res['batch_vs_bare']:.2f}x bare; animators / batch "
          f"{res['anim_vs_batch']:.2f}x; {res['draw_calls']} draw call(s); "
          f"same image as the batch: {'yes' if res['same_image'] else 'NO'}; "
          f"scene built in {res['build_s']:.2f} s")
    print(f"the animators in tree order (Renderer.front_to_back False): {res['tree_ms']:.1f} ms/frame "
          f"= {res['tree_vs_bare']:.2f}x bare; the same pixels: {'yes' if res['tree_same_image'] else 'NO'}")
    return res


if __name__ == "__main__":
    main()
