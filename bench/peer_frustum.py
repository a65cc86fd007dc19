"""Frustum as one more peer of the shared peer benchmark (``shared/bench-peers``).

Run it beside the other viewers in one run, from the project root::

    EXTRA_PEERS="frustum=$PWD/.venv/bin/python $PWD/bench/peer_frustum.py" \\
        ../shared/bench-peers/run_all.sh 1

It imports the benchmark's ``common`` module (found next to ``run_all.sh`` or through
``PEERBENCH_DIR``), builds the standard scene from it as a Frustum scene graph, and draws it
with Frustum's renderer into a 1280x720 offscreen framebuffer (EGL, llvmpipe).  Each frame is
``update`` (S3: the new matrices through one TransformBatch), ``render`` and ``glFinish``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")  # before anything imports OpenGL.GL
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
peers = os.environ.get("PEERBENCH_DIR") or str(HERE.parent.parent / "shared" / "bench-peers")
sys.path.insert(0, peers)

import common  # noqa: E402  (the peer benchmark's shared module)
from OpenGL import GL  # noqa: E402

import renderer.offscreen as off  # noqa: E402,I001
from renderer.geometry import MeshData  # noqa: E402
from renderer.gl import Renderer  # noqa: E402
from renderer.scene import Geometry, Group, Light, Material, RenderState, Scene, Transform  # noqa: E402


def build(cs):
    root = Group("Root")
    root.add_child(Light("sun", position=(*common.LIGHT_DIR, 0.0), specular=(0.25, 0.25, 0.25, 1)))
    mat = root.add_child(Material("m", ambient=(0.15, 0.15, 0.15, 1), diffuse=(0.85, 0.85, 0.85, 1),
                                  specular=(1, 1, 1, 1), shininess=32))
    st = mat.add_child(RenderState("s", shading="phong", cull="back", color_material=cs.kind != "mesh",
                                   global_ambient=(0.15, 0.15, 0.15, 1)))
    transforms = []
    if cs.kind == "mesh":
        mesh = MeshData(cs.vertices, cs.faces, normals=cs.normals, name="icosphere")
        st.add_child(Geometry(mesh=mesh, name="icosphere", color=tuple(cs.mesh_color)))
    else:
        c = cs.cube
        cube = MeshData(c["v24"], c["i36"].reshape(-1, 3), normals=c["n24"], name="cube")
        mats = cs.matrices_at(0)
        for i in range(cs.n):
            t = st.add_child(Transform(mats[i]))
            t.add_child(Geometry(mesh=cube, name="cube", color=tuple(cs.colors[i])))
            transforms.append(t)
    scene = Scene(root)
    scene.settings.clear_color = common.BACKGROUND
    return scene, transforms


def main():
    args = common.parse_args("frustum")
    clock = common.Clock(args.budget)
    cs = common.Scene(args.scene)
    t0 = time.perf_counter()
    ctx = off.OffscreenContext(common.WIDTH, common.HEIGHT)
    scene, transforms = build(cs)
    r = Renderer()
    batch = scene.transform_batch(transforms) if cs.animated else None
    view, proj = cs.camera.view(), cs.camera.proj()

    def draw():
        r.render(scene, view, proj)

    draw()
    GL.glFinish()
    setup_s = time.perf_counter() - t0
    update = (lambda frame: batch.set(cs.matrices_at(frame))) if batch is not None else None
    res = common.time_frames(draw, GL.glFinish, clock, args.frames, args.warmup, update=update)
    if args.snapshot:
        os.makedirs(args.snapshot, exist_ok=True)
        off.save_png(ctx.read(), os.path.join(args.snapshot, f"frustum_{args.scene}.png"))
    common.emit(args, cs, setup_s, res, draw_calls=r.stats.draw_calls, **common.gl_strings())


if __name__ == "__main__":
    main()
