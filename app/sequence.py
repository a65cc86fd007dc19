"""``frustum render SCENE --frames N --fps F -o out_%04d.png``: an animation as numbered PNGs.

Frame ``i`` (numbered from 0, as ffmpeg's ``-i out_%04d.png`` reads them) is the scene at time
``start + i / fps`` exactly (``Scene.seek``, never a sum of steps), so any frame of a sequence is
the same image as ``frustum render --time`` at its time.  One headless context and one renderer
draw every frame; a progress bar on stderr counts them.  The output pattern must hold one frame
number field (``%d``, ``%04d``); each file is written through a temporary file and renamed,
like a single render.
"""

from __future__ import annotations

import re
import sys
from contextlib import contextmanager
from pathlib import Path

__all__ = ["frame_paths", "check_pattern", "render_sequence", "camera_at", "MAX_FRAMES", "MAX_FPS"]

MAX_FRAMES = 100_000
MAX_FPS = 1000.0
_FIELD = re.compile(r"%0?(\d*)d")


def check_pattern(pattern: str) -> str:
    """``pattern`` if it holds exactly one frame number field, else a one-line ValueError."""
    fields = _FIELD.findall(pattern.replace("%%", ""))
    if len(fields) != 1:
        raise ValueError(f"with --frames, -o needs one frame number field such as out_%04d.png, "
                         f"got {pattern!r:.80}")
    if fields[0] and int(fields[0]) > 12:
        raise ValueError(f"-o {pattern!r:.80}: a frame number of more than 12 digits")
    if re.search(r"%(?!%|0?\d*d)", pattern.replace("%%", "")):
        raise ValueError(f"-o {pattern!r:.80}: only %d (or %04d) and %% may follow a % sign")
    return pattern


def frame_paths(pattern: str, frames: int) -> list[Path]:
    """The file of each frame: ``pattern % i`` for i in 0 .. frames - 1."""
    check_pattern(pattern)
    return [Path(pattern % i) for i in range(frames)]


def camera_at(scene, aspect: float, t: float):
    """``(view, projection)`` for rendering ``scene`` at time ``t``, leaving it posed at ``t``:
    through its active camera at ``t`` (a camera under a Spin or Keyframes node moves), or,
    with none, framing what it holds at time 0, so that the view stays put while things move
    (framing each instant would follow them and hide the motion)."""
    from renderer.view import scene_camera_matrices

    scene.seek(t if scene.active_camera is not None else 0.0)
    view, proj = scene_camera_matrices(scene, aspect)
    scene.seek(t)
    return view, proj


def _progress(done: int, total: int, out=None) -> None:
    out = out or sys.stderr
    width = 30
    filled = width * done // total
    out.write(f"\rframes [{'#' * filled}{'.' * (width - filled)}] {done}/{total} "
              f"{100 * done // total:3d}%")
    if done == total:
        out.write("\n")
    out.flush()


def render_sequence(scene, pattern: str, frames: int, fps: float, size: tuple[int, int],
                    samples: int = 0, overrides: dict | None = None, start: float = 0.0,
                    legend: bool = True, compare: bool = False, progress=_progress):
    """Write ``frames`` PNGs of ``scene`` from time ``start`` at ``fps`` frames a second;
    returns ``(paths, stats of the last frame)``.  Bad arguments are a ValueError, checked
    before anything is drawn."""
    import renderer.offscreen  # noqa: F401  (first: it picks PyOpenGL's EGL platform)
    from renderer.gl import Renderer
    from renderer.scene.animation import check_time

    from .cli import check_output, write_png

    if isinstance(frames, bool) or not isinstance(frames, int) or not 1 <= frames <= MAX_FRAMES:
        raise ValueError(f"--frames {frames!r}: expected a whole number from 1 to {MAX_FRAMES:,}")
    if isinstance(fps, bool) or not isinstance(fps, int | float) or not 0 < fps <= MAX_FPS:
        raise ValueError(f"--fps {fps!r}: expected a number above 0 and at most {MAX_FPS:g}")
    paths = frame_paths(pattern, frames)
    for p in {paths[0], paths[-1]}:  # (the folder is the same for all: check the ends)
        check_output(str(p))
    times = [check_time(start + i / fps, f"frame {i}'s time") for i in range(frames)]
    w, h = size
    stats = None
    with render_context(w, h, samples) as ctx:
        r = Renderer()
        try:
            for i, (path, t) in enumerate(zip(paths, times, strict=True)):
                img, stats = draw_frame(r, ctx, scene, w, h, overrides, t, legend, compare)
                write_png(img, path)
                if progress is not None:
                    progress(i + 1, frames)
        finally:
            r.release()
    return paths, stats


@contextmanager
def render_context(w: int, h: int, samples: int = 0):
    """A headless ``w`` x ``h`` context with ``samples`` multisampling, lowered (with a note on
    stderr) to the context's ``GL_MAX_SAMPLES``."""
    import renderer.offscreen as off  # first: it picks PyOpenGL's EGL platform

    with off.OffscreenContext(w, h, samples=0) as ctx:
        if samples:
            from OpenGL import GL

            mx = int(GL.glGetIntegerv(GL.GL_MAX_SAMPLES))
            if samples > mx:
                print(f"frustum: note: --samples {samples} lowered to {mx}, this OpenGL's maximum",
                      file=sys.stderr)
                samples = mx
            if samples:
                ctx.samples = samples
                ctx.resize(w, h)
        yield ctx


def draw_frame(r, ctx, scene, w, h, overrides, t, legend, compare, overlays=()):
    """One frame at time ``t`` as ``frustum render`` draws it (panes, titles and legend
    included; ``overlays``, Scenes drawn over the image with the scene's camera, not over
    compare panes): ``(image, stats)``."""
    view, proj = camera_at(scene, w / h, t)
    if compare:
        from renderer.gl.compare import COMPARE_MODES, PANE_TITLES, combine_stats, pane_rects, render_panes
        from renderer.legend import draw_titles

        panes = [{**(overrides or {}), "hidden_surface": m} for m in COMPARE_MODES]
        stats = combine_stats(render_panes(r, scene, view, proj, w, h, panes, time=t))
        img = draw_titles(ctx.read(), [(x, PANE_TITLES[m]) for (x, _, _, _), m in
                                       zip(pane_rects(w, h, 3), COMPARE_MODES, strict=True)])
    else:
        stats = r.render(scene, view, proj, overrides=overrides or None, time=t)
        for extra in overlays:
            r.render(extra, view, proj, clear=False)
        img = ctx.read()
    mode = (overrides or {}).get("texture_debug")
    if legend and mode in ("levels", "texel_ratio"):
        from renderer.legend import draw_legend

        levels = max((x.levels for x in (*r.gpu.textures.values(), *r.gpu.arrays.values())), default=0)
        img = draw_legend(img, mode, levels)
    return img, stats
