"""View-frustum culling in the renderer (the course's 2.4): it changes no pixel, it leaves out
what is outside, a frozen culling camera keeps its set, and a still frame costs nothing."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.scene import Geometry, Group, Light, Scene, Transform

SIZE = 160


@pytest.fixture()
def shoot(core_gl, renderer):
    def run(scene, view, proj, **kw):
        core_gl.make_current()
        if (core_gl.width, core_gl.height) != (SIZE, SIZE):
            core_gl.resize(SIZE, SIZE)
        stats = renderer.render(scene, view, proj, **kw)
        assert stats.gl_errors == [], stats.gl_errors
        run.stats = stats
        return core_gl.read()[:, :, :3].astype(np.int16)

    return run


def _field(seed, n=300):
    """Cubes and spheres scattered in a 40-unit box, some in nested groups, shared meshes."""
    rng = np.random.default_rng(seed)
    root = Group("Root")
    s = Scene(root)
    root.add_child(Light("L", position=(0.3, 0.5, 1.0, 0.0)))
    parent = root
    for i in range(n):
        if i % 25 == 0:
            parent = root.add_child(Transform(fm.translate(*rng.uniform(-10, 10, 3)), name=f"G{i}"))
        t = parent.add_child(Transform(fm.translate(*rng.uniform(-12, 12, 3))
                                       @ fm.rotate(float(rng.uniform(0, 360)), *rng.normal(size=3)),
                                       name=f"T{i}"))
        prim = "cube" if i % 2 else "sphere"
        t.add_child(Geometry(prim, f"{prim}{i}", color=(*rng.uniform(0.2, 1, 3), 1.0)))
    return s


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_culling_never_changes_a_pixel(shoot, seed):
    scene = _field(seed)
    rng = np.random.default_rng(100 + seed)
    proj = fm.perspective(50.0, 1.0, 0.5, 80.0)
    culled_any = False
    for _ in range(6):
        eye = rng.uniform(-25, 25, 3)
        view = fm.look_at(eye, rng.uniform(-8, 8, 3), (0, 1, 0))
        on = shoot(scene, view, proj)
        culled = shoot.stats.culled_geometry
        culled_any |= culled > 0
        assert shoot.stats.cull_tested > 0
        off = shoot(scene, view, proj, overrides={"frustum_culling": False})
        assert shoot.stats.culled_geometry == 0
        assert np.array_equal(on, off), f"culling changed pixels from {eye} ({culled} culled)"
    assert culled_any


def test_orthographic_culling_is_exact_too(shoot):
    scene = _field(3)
    view = fm.look_at((0, 0, 30), (0, 0, 0), (0, 1, 0))
    proj = fm.ortho(-6, 6, -6, 6, 1, 60)
    on = shoot(scene, view, proj)
    assert shoot.stats.culled_geometry > 50
    assert np.array_equal(on, shoot(scene, view, proj, overrides={"frustum_culling": False}))


def test_culled_instances_are_not_drawn_and_stats_add_up(shoot):
    scene = _field(4)
    view = fm.look_at((0, 0, 40), (0, 0, 0), (0, 1, 0))
    narrow = fm.perspective(8.0, 1.0, 1.0, 100.0)
    shoot(scene, view, narrow)
    st = shoot.stats
    assert st.culled_geometry > 200 and st.culled_triangles > 0
    assert st.instances == 300 - st.culled_geometry  # only the kept ones were drawn


def test_frozen_culling_keeps_the_first_cameras_set(shoot):
    scene = _field(5)
    proj = fm.perspective(30.0, 1.0, 1.0, 100.0)
    view_a = fm.look_at((0, 0, 40), (0, 0, 0), (0, 1, 0))
    shoot(scene, view_a, proj)
    kept_a = shoot.stats.instances
    frozen = proj @ view_a
    # orbit away: a wide view that sees everything, still culled as camera A saw it
    view_b = fm.look_at((0, 60, 1), (0, 0, 0), (0, 0, -1))
    wide = fm.perspective(70.0, 1.0, 1.0, 200.0)
    shoot(scene, view_b, wide, cull_viewproj=frozen)
    assert shoot.stats.instances == kept_a
    shoot(scene, view_b, wide)
    assert shoot.stats.instances > kept_a


def test_a_still_frame_reuses_the_culling_and_uploads_nothing(shoot):
    scene = _field(6)
    view = fm.look_at((0, 0, 30), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(30.0, 1.0, 1.0, 100.0)
    shoot(scene, view, proj)
    shoot(scene, view, proj)
    assert shoot.stats.uploaded_instances == 0
    a = shoot.stats.cull_ms
    assert a < 5.0


def test_moving_a_node_into_view_draws_it(shoot):
    root = Group("Root")
    s = Scene(root)
    s.settings.lighting = False
    t = root.add_child(Transform(fm.translate(50, 0, 0), name="far away"))
    t.add_child(Geometry("cube", "Cube", color=(1, 0, 0, 1)))
    view = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(45.0, 1.0, 1.0, 20.0)
    img = shoot(s, view, proj)
    assert shoot.stats.culled_geometry == 1 and img[..., 0].max() == 0
    t.matrix = fm.translate(0, 0, 0)
    img = shoot(s, view, proj)
    assert shoot.stats.culled_geometry == 0 and img[SIZE // 2, SIZE // 2, 0] == 255


def test_a_degenerate_projection_skips_culling_with_a_warning(shoot):
    """frustum_planes refuses a projection with no extent; the frame is drawn unculled."""
    scene = _field(7, n=20)
    view = fm.look_at((0, 0, 30), (0, 0, 0), (0, 1, 0))
    flat = np.zeros((4, 4))
    flat[3, 3] = 1.0  # every point projects to the centre: no plane has a direction
    shoot(scene, view, flat)
    assert shoot.stats.culled_geometry == 0
    assert any("frustum culling skipped" in w for w in shoot.stats.warnings)
