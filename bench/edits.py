"""What edits and textures cost per frame on S1 (10,000 cubes), at 1280x720.

``python -m bench.edits [--frames N]`` prints three ratios, each the median of per-frame ratios
of two drawers timed frame by frame in alternation (``bench.render._interleaved``):

* **material drag**: a frame after the material's diffuse colour changed (what a colour slider
  drag does, frame after frame) against an unchanged frame of the same scene.  The colour is a
  uniform-only field: no list rebuild, no upload.  Target: at most 1.10x.
* **texture swap**: S1 with a texture per cube (10 Texture nodes, 10 different images), one
  texture's image swapped between two files every frame, against the unchanged textured frame;
  also prints how many instances were re-uploaded (target: none).
* **textured S1**: S1 with a texture per cube (10 different 256 x 256 images, mipmapped with
  OpenGL's default minification filter, GL_NEAREST_MIPMAP_LINEAR, which is also a new Texture
  node's) against plain S1.  Target: at most 1.20x.  The ten textures are alike but for their
  pixels, so they are drawn as the layers of one texture array in one draw call.  Also
  printed: the same with trilinear filtering (GL_LINEAR_MIPMAP_LINEAR), which samples twice as
  many texels, and with one image on every cube (one 2-D texture: what sampling an array
  rather than a 2-D texture costs on this GL).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

import numpy as np

import renderer.offscreen as off  # renderer selects PyOpenGL's EGL platform on import
from renderer.gl import Renderer
from renderer.scene import Texture

from . import frustum_scene
from .render import _interleaved
from .scenes import HEIGHT, LIGHT_DIR, WIDTH, BenchScene

TARGETS = {"material drag": 1.10, "texture swap": 1.10, "textured S1": 1.20}


def _images(folder: Path, n: int = 10, seed: int = 7) -> list[str]:
    """``n`` different 256x256 PNGs (checkers of different sizes and colours)."""
    from PIL import Image

    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    paths = []
    y, x = np.mgrid[0:256, 0:256]
    for i in range(n):
        cell = 4 << (i % 5)
        on = ((x // cell + y // cell) % 2).astype(bool)
        px = np.empty((256, 256, 3), np.uint8)
        px[on] = rng.integers(128, 256, 3)
        px[~on] = rng.integers(0, 96, 3)
        p = folder / f"tex{i}.png"
        Image.fromarray(px).save(p)
        paths.append(str(p))
    return paths


def textured_s1(bs, images, min_filter="nearest_mipmap_linear"):
    """S1 with the cubes under 10 Texture nodes (cube i under texture i % 10)."""
    scene, transforms = frustum_scene.build(bs, LIGHT_DIR)
    state = transforms[0].parents[0]
    textures = [Texture(f"tex {i}", image=p, min_filter=min_filter) for i, p in enumerate(images)]
    for i, t in enumerate(transforms):
        state.remove_child(t)
        textures[i % len(textures)].add_child(t)
    for t in textures:
        state.add_child(t)
    return scene, textures


def _ratio(a, b):
    return statistics.median(x / y for x, y in zip(a, b, strict=True))


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(prog="python -m bench.edits")
    p.add_argument("--frames", type=int, default=60)
    args = p.parse_args(argv)
    ctx = off.OffscreenContext(WIDTH, HEIGHT)
    print(f"GL: {ctx.renderer}; {WIDTH}x{HEIGHT}; S1; median of {args.frames} frames after warm-up")
    bs = BenchScene("S1")
    view, proj, _eye = bs.camera()
    out = {}

    # material drag ------------------------------------------------------------------------
    scene, _ = frustum_scene.build(bs, LIGHT_DIR)
    mat = next(n for n in scene.nodes if n.kind == "material")
    r = Renderer()
    r.render(scene, view, proj)
    rebuilt = uploads = 0

    def still(i):
        r.render(scene, view, proj)

    def drag(i):
        nonlocal rebuilt, uploads
        mat.diffuse = (0.5 + 0.4 * np.sin(i * 0.1), 0.6, 0.7, 1.0)
        s = r.render(scene, view, proj)
        rebuilt += s.rebuilt
        uploads += s.uploaded_instances

    a, b = _interleaved(drag, still, args.frames, 5)
    out["material drag"] = _ratio(a, b)
    print(f"material drag: {statistics.median(a):.1f} ms/frame vs unchanged {statistics.median(b):.1f} ms"
          f" -> {out['material drag']:.2f}x (target {TARGETS['material drag']}x); "
          f"{rebuilt} list rebuilds, {uploads} instances uploaded")
    r.release()

    with tempfile.TemporaryDirectory() as tmp:
        images = _images(Path(tmp))
        extra = _images(Path(tmp) / "other", 1, seed=8)

        # texture swap ---------------------------------------------------------------------
        tscene, textures = textured_s1(bs, images)
        r = Renderer()
        r.render(tscene, view, proj)
        swaps = [images[0], extra[0]]
        uploads = 0

        def tstill(i):
            r.render(tscene, view, proj)

        def swap(i):
            nonlocal uploads
            textures[0].image = swaps[i % 2]
            uploads += r.render(tscene, view, proj).uploaded_instances

        a, b = _interleaved(swap, tstill, args.frames, 5)
        out["texture swap"] = _ratio(a, b)
        print(f"texture swap: {statistics.median(a):.1f} ms/frame vs unchanged {statistics.median(b):.1f} ms"
              f" -> {out['texture swap']:.2f}x; {uploads} instances re-uploaded (target 0)")
        r.release()

        # textured S1 against plain S1 -----------------------------------------------------
        plain, _ = frustum_scene.build(bs, LIGHT_DIR)
        rp = Renderer()
        for label, filt, imgs in (("textured S1", "nearest_mipmap_linear", images),
                                  ("textured S1, trilinear", "linear_mipmap_linear", images),
                                  ("textured S1, one 2-D texture", "nearest_mipmap_linear", images[:1])):
            rt = Renderer()
            tscene, _ = textured_s1(bs, imgs, filt)
            a, b = _interleaved(lambda i, r=rt, s=tscene: r.render(s, view, proj),
                                lambda i: rp.render(plain, view, proj), args.frames, 5)
            out[label] = _ratio(a, b)
            st = rt.stats
            target = f" (target {TARGETS[label]}x)" if label in TARGETS else ""
            print(f"{label}: {statistics.median(a):.1f} ms/frame vs plain S1 {statistics.median(b):.1f} ms"
                  f" -> {out[label]:.2f}x{target}; {st.draw_calls} draw calls, {st.programs} programs")
            assert not st.gl_errors, st.gl_errors
            rt.release()
        rp.release()
    ctx.release()
    return out


if __name__ == "__main__":
    main()
