"""The painter's algorithm and the depth view together with the rest of a frame: overlays,
panes side by side, culling, selection, fallbacks, mirrored instances (found in review)."""

import numpy as np
import pytest
from OpenGL import GL

from renderer import math as fm
from renderer.examples import build_example
from renderer.geometry import MeshData
from renderer.gl.compare import render_panes
from renderer.scene import Geometry, Group, RenderState, Scene, Transform
from renderer.view import scene_camera_matrices

SIZE = 120
VIEW = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
PROJ = fm.perspective(45.0, 1.0, 1.0, 20.0)


@pytest.fixture()
def ctx(core_gl):
    core_gl.make_current()
    if (core_gl.width, core_gl.height) != (SIZE, SIZE):
        core_gl.resize(SIZE, SIZE)
    return core_gl


def _read(ctx):
    return ctx.read()[:, :, :3].astype(np.int16)


def _cube(color=(1, 0, 0, 1), matrix=None, cull=None, primitive="cube"):
    root = Group("Root")
    s = Scene(root)
    s.settings.lighting = False
    if cull:
        s.settings.cull = cull
    parent = root.add_child(Transform(matrix if matrix is not None else np.eye(4), name="T"))
    parent.add_child(Geometry(primitive, "Cube", color=color))
    return s


def _wall(z=-2.0):
    root = Group("Overlay")
    s = Scene(root)
    s.settings.lighting = False
    quad = MeshData([[-3, -3, z], [3, -3, z], [3, 3, z], [-3, 3, z]], [[0, 1, 2], [0, 2, 3]], name="wall")
    root.add_child(Geometry(mesh=quad, name="wall", color=(0, 1, 0, 1)))
    return s


def test_a_painter_survives_the_overlay_drawn_after_it(ctx, renderer):
    """Every z-buffer render (the viewport's grid after the scene) threw the painter away: the
    BSP was built again on every frame."""
    scene, overlay = _cube(), _wall()
    for _ in range(3):
        renderer.render(scene, VIEW, PROJ, overrides={"hidden_surface": "bsp"})
        renderer.render(overlay, VIEW, PROJ, clear=False)
    painter = renderer._painters[(scene.serial, "bsp")]
    model = painter.model
    renderer.render(scene, VIEW, PROJ, overrides={"hidden_surface": "bsp"})
    assert painter.model is model


def test_panes_keep_their_painters(ctx, renderer):
    scene = build_example("cyclic-overlap")
    view, _ = scene_camera_matrices(scene, 1.0)
    panes = [{"hidden_surface": m} for m in ("zbuffer", "depth_sort", "bsp")]
    proj = scene_camera_matrices(scene, 1.0)[1]
    render_panes(renderer, scene, view, proj, SIZE, SIZE, panes)
    models = {m: renderer._painters[(scene.serial, m)].model for m in ("depth_sort", "bsp")}
    render_panes(renderer, scene, view, proj, SIZE, SIZE, panes)
    assert all(renderer._painters[(scene.serial, m)].model is models[m] for m in models)


@pytest.mark.parametrize("mode", ["depth_sort", "bsp"])
def test_overlays_behind_painted_objects_stay_hidden(ctx, renderer, mode):
    """The painter drew with the depth test off, so no depth was written and the overlay (a
    wall behind the cube) covered the cube."""
    scene, overlay = _cube(), _wall()
    renderer.render(scene, VIEW, PROJ, overrides={"hidden_surface": mode})
    renderer.render(overlay, VIEW, PROJ, clear=False)
    img = _read(ctx)
    assert tuple(img[SIZE // 2, SIZE // 2]) == (255, 0, 0)
    assert img[2, 2, 1] == 255  # the wall where no cube is
    assert GL.glIsEnabled(GL.GL_DEPTH_TEST)  # and the state is left as it was found


def test_the_depth_view_of_each_pane_is_its_own(ctx, renderer):
    """The depth view's blit was scissored to the pane: panes 2 and 3 showed pane 1's depth."""
    scene = _cube()
    panes = [{"hidden_surface": "depth_sort", "depth_view": "raw"}, {"depth_view": "raw"},
             {"depth_view": "raw"}]
    w = 3 * SIZE
    ctx.resize(w, SIZE)
    render_panes(renderer, scene, VIEW, fm.perspective(45.0, 3.0, 1.0, 20.0), w, SIZE, panes)
    img = _read(ctx)
    for k in range(3):
        pane = img[:, k * SIZE:(k + 1) * SIZE, 0]
        assert pane[SIZE // 2, SIZE // 2] < 250  # the cube is nearer than the far plane
        assert pane[2, 2] == 255  # the background is at the far plane


def test_a_selected_translucent_object_is_marked_while_culling_drops_something(ctx, renderer):
    root = Group("Root")
    s = Scene(root)
    s.settings.lighting = False
    glass = root.add_child(RenderState("glass", blend=True, blend_src="src_alpha",
                                       blend_dst="one_minus_src_alpha"))
    ball = glass.add_child(Geometry("sphere", "Ball", color=(0, 0, 1, 0.5)))
    far = root.add_child(Transform(fm.translate(0, 0, 50), name="behind the eye"))
    far.add_child(Geometry("cube", "Cube"))
    s.cache.update()
    sel = np.array(s.cache.instances(ball))
    stats = renderer.render(s, VIEW, PROJ, selected=sel)
    assert stats.culled_geometry == 1
    st = np.frombuffer(GL.glReadPixels(0, 0, SIZE, SIZE, GL.GL_STENCIL_INDEX, GL.GL_UNSIGNED_BYTE),
                       np.uint8)
    assert (st == 1).sum() > 100


def test_the_bsp_fallback_draws_translucent_objects_too(ctx, renderer, monkeypatch):
    import renderer.gl.painter as painter

    scene = build_example("blend")
    view, proj = scene_camera_matrices(scene, 1.0)
    renderer.render(scene, view, proj)
    z = _read(ctx)
    monkeypatch.setattr(painter, "BSP_POLYGON_LIMIT", 10)
    stats = renderer.render(scene, view, proj, overrides={"hidden_surface": "bsp"})
    assert any("BSP painter" in w for w in stats.warnings)
    assert (np.abs(_read(ctx) - z).max(axis=2) > 2).mean() == 0


def test_translucent_points_are_painted_on_a_fresh_renderer(ctx):
    from renderer.gl import Renderer

    root = Group("Root")
    s = Scene(root)
    s.settings.lighting = False
    rs = root.add_child(RenderState("dots", blend=True, blend_src="src_alpha",
                                    blend_dst="one_minus_src_alpha", point_size=8.0))
    pts = MeshData([[x, y, 0] for x in (-1, 0, 1) for y in (-1, 0, 1)], [[i] for i in range(9)],
                   mode="points", name="dots")
    rs.add_child(Geometry(mesh=pts, name="dots", color=(1, 1, 0, 0.8)))
    r = Renderer()
    try:
        stats = r.render(s, VIEW, PROJ, overrides={"hidden_surface": "depth_sort"})
        assert stats.draw_calls >= 1
        assert (_read(ctx)[..., 0] > 150).sum() > 50
    finally:
        r.release()


@pytest.mark.parametrize("mode", ["depth_sort", "bsp"])
def test_a_mirrored_instance_with_back_faces_culled_paints_as_the_zbuffer_draws(ctx, renderer, mode):
    # (the colour cube: its far faces, drawn if the near ones were culled, have other colours)
    scene = _cube(matrix=fm.rotate(30, 1, 1, 0) @ np.diag([-1.0, 1.0, 1.0, 1.0]), cull="back",
                  primitive="color_cube")
    renderer.render(scene, VIEW, PROJ)
    z = _read(ctx)
    renderer.render(scene, VIEW, PROJ, overrides={"hidden_surface": mode})
    assert (np.abs(_read(ctx) - z).max(axis=2) > 2).mean() < 0.002
