"""What transparency costs: S1 / S3 with every cube translucent against the same scene opaque.

``python -m bench.blend [S1 S3] [--frames N]``.  The translucent variant puts the bench's
RenderState on ``blend`` (src alpha, 1 - src alpha) and gives every cube alpha 0.5, so all
10,000 (S1) or 1,000 (S3) instances are one transparent draw group sorted back to front each
frame (``renderer.gl.passes.TransparentPass``); "two interleaved groups" makes every other
cube another mesh, so the back-to-front order alternates between two groups (a draw call per
run of one group: the worst case).  Camera cases:

* still: the camera does not move (the order is made each frame, nothing is uploaded);
* orbit: the camera turns 2 degrees about the scene each frame (the order changes: the
  group's instance buffer is re-uploaded in the new order);
* the CPU time of the order alone (``renderlist.back_to_front``) for that many instances.

S3 also animates its cubes (every frame moves all 1,000 matrices), as ``bench.render`` does.
Each variant has its own scene and ``Renderer``; the variants are timed frame by frame in
rotation (with glFinish), medians printed.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

import renderer.offscreen as off  # renderer selects PyOpenGL's EGL platform on import
from renderer import math as fm
from renderer.gl import Renderer
from renderer.gl.renderlist import back_to_front, build_render_list

from . import frustum_scene
from .scenes import HEIGHT, LIGHT_DIR, WIDTH, BenchScene


def _scene(bs, translucent: bool, mixed: bool = False):
    scene, transforms = frustum_scene.build(bs, LIGHT_DIR)
    if translucent:
        state = next(n for n in scene.nodes if n.kind == "render_state")
        state.set_fields(blend=True, blend_src="src_alpha", blend_dst="one_minus_src_alpha")
        geos = [n for n in scene.nodes if n.kind == "geometry"]
        for i, n in enumerate(geos):
            n.color = (*n.color[:3], 0.5)
            if mixed and i % 2:  # another mesh: a second group, interleaved in depth
                n.set_params(size=0.999)
    return scene, transforms


def _orbit(bs, frame: int):
    view, proj, eye = bs.camera()
    a = math.radians(2.0 * frame)
    c, s = math.cos(a), math.sin(a)
    e = np.array([c * eye[0] - s * eye[1], s * eye[0] + c * eye[1], eye[2]])
    return fm.look_at(e, (0, 0, 0), (0, 0, 1)), proj


class _Variant:
    """One (scene, camera) case with its own scene and ``Renderer``; a call draws frame ``i``."""

    def __init__(self, bs, translucent: bool, moving: bool, mixed: bool = False):
        self.bs, self.moving = bs, moving
        self.scene, transforms = _scene(bs, translucent, mixed)
        self.batch = self.scene.transform_batch(transforms) if bs.animated else None
        self.r = Renderer()
        self.uploads, self.draws = [], []

    def __call__(self, i: int) -> None:
        if self.batch is not None:
            self.batch.set(self.bs.matrices_at(i))
        view, proj = _orbit(self.bs, i) if self.moving else self.bs.camera()[:2]
        st = self.r.render(self.scene, view, proj)
        self.uploads.append(st.uploaded_instances)
        self.draws.append(st.draw_calls)


def _interleaved(fns, frames: int, warmup: int = 3) -> list[float]:
    """Median ms per frame of each of ``fns``, timed frame by frame in rotation (a slow moment
    of the shared machine hits them all)."""
    from OpenGL import GL

    for i in range(warmup):
        for fn in fns:
            fn(i)
    GL.glFinish()
    times = [[] for _ in fns]
    for i in range(frames):
        for j in range(len(fns)):
            k = (i + j) % len(fns)
            t0 = time.perf_counter()
            fns[k](warmup + i)
            GL.glFinish()
            times[k].append(1e3 * (time.perf_counter() - t0))
    return [statistics.median(t) for t in times]


def run_scene(key: str, frames: int) -> dict:
    bs = BenchScene(key)
    out = {"scene": key, "instances": bs.n}
    cases = {(name, cam): _Variant(bs, name != "opaque", cam == "orbit", name == "mixed")
             for name in ("opaque", "translucent", "mixed") for cam in ("still", "orbit")}
    for (name, cam), ms in zip(cases, _interleaved(list(cases.values()), frames), strict=True):
        out[f"{name}_{cam}_ms"] = ms
        out[f"{name}_{cam}_uploads"] = statistics.median(cases[name, cam].uploads[-frames:])
        out[f"{name}_{cam}_draws"] = statistics.median(cases[name, cam].draws[-frames:])
    scene = cases["translucent", "orbit"].scene
    rl = build_render_list(scene)
    cpu = []
    for i in range(frames):
        view = _orbit(bs, i)[0]
        t0 = time.perf_counter()
        back_to_front(rl.transparent, scene.cache.world, view, scene.cache.world_version)
        cpu.append(1e3 * (time.perf_counter() - t0))
    out["order_ms"] = statistics.median(cpu)
    for v in cases.values():
        v.r.release()
    return out


def main(argv=None) -> list[dict]:
    p = argparse.ArgumentParser(prog="python -m bench.blend")
    p.add_argument("scenes", nargs="*", default=["S1", "S3"])
    p.add_argument("--frames", type=int, default=30)
    args = p.parse_args(argv)
    ctx = off.OffscreenContext(WIDTH, HEIGHT)
    print(f"GL: {ctx.renderer}; {WIDTH}x{HEIGHT}; median of {args.frames} frames after warm-up")
    out = []
    for key in args.scenes:
        res = run_scene(key, args.frames)
        out.append(res)
        print(f"{key} ({res['instances']:,} instances): opaque {res['opaque_still_ms']:.1f} ms/frame "
              f"still, {res['opaque_orbit_ms']:.1f} orbiting; translucent "
              f"{res['translucent_still_ms']:.1f} still ({res['translucent_still_uploads']:,.0f} "
              f"instances uploaded/frame), {res['translucent_orbit_ms']:.1f} orbiting "
              f"({res['translucent_orbit_uploads']:,.0f} uploaded); back-to-front order alone "
              f"{res['order_ms']:.2f} ms; two interleaved groups {res['mixed_still_ms']:.1f} still, "
              f"{res['mixed_orbit_ms']:.1f} orbiting ({res['mixed_still_draws']:,.0f} draw calls)")
    ctx.release()
    return out


if __name__ == "__main__":
    main()
