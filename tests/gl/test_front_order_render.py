"""Nearest-first drawing (renderer.gl.frontorder) changes the cost, never the picture: a grid of
overlapping cubes, partly outside the frustum, some selected, draws the same colours and the
same stencil marks with it as in tree order, and its instance buffer does hold the kept
instances nearest first (uploaded again when the camera turns)."""

import numpy as np
from OpenGL import GL

from renderer import math as fm
from renderer.gl import Renderer
from renderer.scene import Geometry, Group, Light, RenderState, Scene, Transform

SIZE = 200


def cubes():
    root = Group("root")
    root.add_child(Light("sun", position=(0.3, 0.5, 1.0, 0.0)))
    rng = np.random.default_rng(5)
    for k in range(216):  # 6 x 6 x 6, spaced less than their size apart: they overlap on screen
        x, y, z = k % 6, (k // 6) % 6, k // 36
        t = root.add_child(Transform(fm.translate(1.2 * x - 3, 1.2 * y - 3, -1.2 * z)
                                     @ fm.rotate(rng.uniform(0, 360), *rng.normal(size=3)), name=f"t{k}"))
        t.add_child(Geometry("cube", f"cube{k}", color=(*rng.uniform(0.2, 1.0, 3), 1.0)))
    scene = Scene(root)
    scene.settings.clear_color = (0.0, 0.0, 0.0, 1.0)
    return scene


def frame(ctx, r, scene, view, selected):
    proj = fm.perspective(40.0, 1.0, 1.0, 40.0)
    ctx.make_current()
    if (ctx.width, ctx.height) != (SIZE, SIZE):
        ctx.resize(SIZE, SIZE)
    ctx.bind()
    GL.glStencilMask(0xFF)
    GL.glClearStencil(0)
    GL.glClear(GL.GL_STENCIL_BUFFER_BIT)  # (a render without a selection leaves it alone)
    stats = r.render(scene, view, proj, selected=selected)
    assert stats.gl_errors == []
    rgb = ctx.read()[:, :, :3].copy()
    stencil = np.frombuffer(GL.glReadPixels(0, 0, SIZE, SIZE, GL.GL_STENCIL_INDEX, GL.GL_UNSIGNED_BYTE),
                            np.uint8).copy()
    return rgb, stencil, stats


def buffer_depths(r, scene, view):
    """The eye z of each model matrix in the one group's instance buffer, in buffer order."""
    (ib,) = [b for b in r.gpu.instances.values() if b.count > 10]
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, ib.vbo)
    raw = GL.glGetBufferSubData(GL.GL_ARRAY_BUFFER, 0, ib.count * ib.width * 4)
    rows = np.frombuffer(raw, np.float32).reshape(ib.count, ib.width)
    t = rows[:, 12:15].astype(np.float64)  # column 3 of the column-major model matrix
    return t @ view[2, :3] + view[2, 3], ib.count


def test_nearest_first_draws_the_same_picture_and_marks(core_gl):
    scene = cubes()
    sorted_r, tree_r = Renderer(), Renderer()
    tree_r.front_to_back = False
    scene.cache.update()
    names = {"cube7", "cube40", "cube100", "cube200"}  # (WorldCache instances of a few cubes)
    selected = np.array([i for i, n in enumerate(scene.cache.nodes) if n.name in names], np.int64)
    views = [fm.look_at((2.5, 1.5, 4.0), (0, 0, -3), (0, 1, 0)),  # from the front, a corner cut off
             fm.look_at((-4.0, 3.0, -11.0), (0, 0, -3), (0, 1, 0))]  # from behind: the other order
    try:
        for view in views:
            for sel in (None, selected):
                a = frame(core_gl, sorted_r, scene, view, sel)
                assert a[2].culled_geometry > 0  # (culling cut some cubes)
                b = frame(core_gl, tree_r, scene, view, sel)
                assert np.array_equal(a[0], b[0])
                assert np.array_equal(a[1], b[1])
                assert (a[1] > 0).any() == (sel is not None)
            frame(core_gl, sorted_r, scene, view, None)
            z, count = buffer_depths(sorted_r, scene, view)
            assert count == 216 - a[2].culled_geometry
            assert (np.diff(z) <= 1e-4).all()  # nearest first
            frame(core_gl, tree_r, scene, view, None)
            z, _ = buffer_depths(tree_r, scene, view)
            assert not (np.diff(z) <= 1e-4).all()  # (the tree order is not)
    finally:
        sorted_r.release()
        tree_r.release()


def test_depth_writes_turned_off_put_the_tree_order_back(core_gl):
    """``depth_write`` is a uniform-only field (no render-list rebuild): once it is off the
    picture depends on the order again, and the group goes back to its tree order at once."""
    scene = cubes()
    state = RenderState("s", depth_write=True)
    root = scene.root
    for child in list(root.children)[1:]:  # the cubes under one RenderState
        root.remove_child(child)
        state.add_child(child)
    root.add_child(state)
    sorted_r, tree_r = Renderer(), Renderer()
    tree_r.front_to_back = False
    view = fm.look_at((2.5, 1.5, 4.0), (0, 0, -3), (0, 1, 0))
    try:
        on = frame(core_gl, sorted_r, scene, view, None)[0]
        assert np.array_equal(on, frame(core_gl, tree_r, scene, view, None)[0])
        state.depth_write = False
        off = frame(core_gl, sorted_r, scene, view, None)
        assert not off[2].rebuilt
        assert np.array_equal(off[0], frame(core_gl, tree_r, scene, view, None)[0])
        assert not np.array_equal(off[0], on)
        state.depth_write = True
        assert np.array_equal(frame(core_gl, sorted_r, scene, view, None)[0], on)
    finally:
        sorted_r.release()
        tree_r.release()
