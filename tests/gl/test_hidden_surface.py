"""Hidden-surface removal as a choice (the course's 2.6): the painter's algorithm by depth sort
and in BSP order against the z-buffer, and the depth buffer shown as an image (figure 2.11)."""

import numpy as np
import pytest
from OpenGL import GL

from renderer import math as fm
from renderer.examples import build_example
from renderer.geometry import primitives
from renderer.gl.depthview import linear_depth, near_far
from renderer.scene import Geometry, Group, Light, Scene, Transform
from renderer.view import scene_camera_matrices

SIZE = 200


@pytest.fixture()
def shoot(core_gl, renderer):
    def run(scene, view=None, proj=None, size=SIZE, **overrides):
        core_gl.make_current()
        if (core_gl.width, core_gl.height) != (size, size):
            core_gl.resize(size, size)
        if view is None:
            view, proj = scene_camera_matrices(scene, 1.0)
        stats = renderer.render(scene, view, proj, overrides=overrides)
        assert stats.gl_errors == [], stats.gl_errors
        run.stats = stats
        return core_gl.read()[:, :, :3].astype(np.int16)

    return run


def _differs(a, b, tol=40):
    return (np.abs(a - b).max(axis=2) > tol).mean()


def test_cyclic_overlap_depth_sort_is_wrong_bsp_and_zbuffer_are_right(shoot):
    scene = build_example("cyclic-overlap")
    z = shoot(scene)
    sort = shoot(scene, hidden_surface="depth_sort")
    assert shoot.stats.triangles == 6  # three quads, unsplit
    bsp = shoot(scene, hidden_surface="bsp")
    assert shoot.stats.triangles > 6  # split where the polygons span a partition plane
    assert _differs(bsp, z) == 0.0
    wrong = _differs(sort, z)
    assert 0.003 < wrong < 0.1  # one crossing of the three comes out wrong (figure 2.12)


def _random_boxes(seed, n=12, lit=True):
    rng = np.random.default_rng(seed)
    root = Group("Root")
    s = Scene(root)
    s.settings.lighting = lit
    root.add_child(Light("L", position=(0.3, 0.6, 1.0, 0.0)))
    placed = []
    while len(placed) < n:  # disjoint boxes (the painter's condition: a plane separates any two)
        c = rng.uniform(-2.5, 2.5, 3)
        if all(np.linalg.norm(c - p) > 1.9 for p in placed):
            placed.append(c)
    for i, c in enumerate(placed):
        rot = fm.rotate(float(rng.uniform(0, 360)), *rng.normal(size=3))
        t = root.add_child(Transform(fm.translate(*c) @ rot, name=f"T{i}"))
        prim = ("cube", "sphere", "cone")[i % 3]
        params = {"cube": {"size": 1.1}, "sphere": {"radius": 0.6, "slices": 12, "stacks": 8},
                  "cone": {"base": 0.5, "height": 1.0, "slices": 12}}[prim]
        col = tuple(rng.uniform(0.2, 1, 3)) + (1.0,)
        g = t.add_child(Geometry(prim, f"{prim}{i}", params=params, color=col))
        g.get_material().diffuse = tuple(rng.uniform(0.2, 1, 3)) + (1.0,)
    return s


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_bsp_painter_draws_what_the_zbuffer_draws(shoot, seed):
    scene = _random_boxes(seed)
    view = fm.look_at((6.0, 4.0, 7.0), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(45.0, 1.0, 1.0, 30.0)
    z = shoot(scene, view, proj)
    bsp = shoot(scene, view, proj, hidden_surface="bsp")
    # fragments of split polygons meet along new edges: a few pixels there may round apart
    assert _differs(bsp, z, tol=24) < 0.002
    assert (np.abs(bsp - z).max(axis=2) > 2).mean() < 0.01


def test_bsp_painter_is_right_from_the_other_side_too(shoot):
    scene = _random_boxes(4)
    proj = fm.perspective(45.0, 1.0, 1.0, 30.0)
    for eye in ((6.0, 4.0, 7.0), (-7.0, -3.0, -6.0), (0.0, 9.0, 0.5)):
        view = fm.look_at(eye, (0, 0, 0), (0, 1, 0))
        assert _differs(shoot(scene, view, proj, hidden_surface="bsp"), shoot(scene, view, proj),
                        tol=24) < 0.002


def test_painter_shades_exactly_as_the_main_pass_where_nothing_overlaps(shoot):
    """One lit, textured-free sphere: painter's fragments use the group's own program."""
    root = Group("Root")
    s = Scene(root)
    root.add_child(Light("L", position=(1.0, 1.0, 1.0, 0.0)))
    root.add_child(Geometry("sphere", "Ball", params={"radius": 1.0, "slices": 24, "stacks": 16}))
    view = fm.look_at((0, 0, 4), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(45.0, 1.0, 1.0, 10.0)
    z = shoot(s, view, proj)
    for mode in ("depth_sort", "bsp"):
        assert (np.abs(shoot(s, view, proj, hidden_surface=mode) - z).max(axis=2) > 2).mean() < 0.002


def test_depth_view_raw_is_the_depth_buffer_and_linear_its_distance(core_gl, renderer, shoot):
    scene = build_example("zbuffer")
    view, proj = scene_camera_matrices(scene, 1.0)
    shoot(scene, view, proj)
    d = GL.glReadPixels(0, 0, SIZE, SIZE, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT)
    depth = np.frombuffer(d, np.float32).reshape(SIZE, SIZE)[::-1]  # top row first, as read()
    raw = shoot(scene, view, proj, depth_view="raw")
    assert np.abs(raw[..., 0] - np.round(depth * 255)).max() <= 1
    assert (raw[..., 0] == raw[..., 1]).all() and (raw[..., 1] == raw[..., 2]).all()
    lin = shoot(scene, view, proj, depth_view="linear")
    want = np.round(linear_depth(depth, proj) * 255)
    assert np.abs(lin[..., 0] - want).max() <= 1
    assert lin[..., 0].mean() < raw[..., 0].mean()  # perspective crowds raw depth towards 1


def test_near_far_read_back_from_projections():
    assert np.allclose(near_far(fm.perspective(60.0, 1.5, 0.5, 40.0))[1:], (0.5, 40.0))
    assert near_far(fm.perspective(60.0, 1.5, 0.5, 40.0))[0] is True
    persp, n, f = near_far(fm.ortho(-1, 1, -1, 1, -2.0, 7.0))
    assert persp is False and np.allclose((n, f), (-2.0, 7.0))


def test_bad_choices_are_clear_errors(shoot):
    scene = build_example("cyclic-overlap")
    with pytest.raises(ValueError, match="hidden_surface"):
        shoot(scene, hidden_surface="raytrace")
    with pytest.raises(ValueError, match="depth_view"):
        shoot(scene, depth_view="log")


def test_a_bsp_too_big_to_build_while_drawing_falls_back_to_the_zbuffer(shoot, monkeypatch):
    import renderer.gl.painter as painter

    monkeypatch.setattr(painter, "BSP_POLYGON_LIMIT", 2)
    scene = build_example("cyclic-overlap")
    z = shoot(scene)
    img = shoot(scene, hidden_surface="bsp")
    assert any("BSP painter" in w and "3 polygons" in w for w in shoot.stats.warnings)
    assert _differs(img, z) == 0.0


def test_lines_are_painted_first_and_polygons_over_them(shoot):
    root = Group("Root")
    s = Scene(root)
    s.settings.lighting = False
    quad = Geometry("plane", "Quad", params={"width": 2.0, "depth": 2.0, "divisions": 1}, color=(1, 0, 0, 1))
    root.add_child(Transform(fm.rotate(90, 1, 0, 0), name="up")).add_child(quad)
    axes = Geometry(mesh=primitives.MeshData([[-3, 0, 1], [3, 0, 1]], [[0, 1]], mode="lines"), name="line",
                    color=(0, 1, 0, 1))
    root.add_child(axes)  # in front of the quad (z = 1), drawn first: the painter paints over it
    view = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(45.0, 1.0, 1.0, 10.0)
    z = shoot(s, view, proj)
    p = shoot(s, view, proj, hidden_surface="depth_sort")
    mid = SIZE // 2
    assert z[mid, mid, 1] > 200  # the z-buffer shows the line in front
    assert p[mid - 1:mid + 2, mid, 1].max() < 50 and p[mid, mid, 0] > 200


def test_intersecting_translucent_polygons_blend_right_only_in_bsp_order(shoot):
    """Two translucent quads crossing along the y axis: each is in front on one side.  Sorting
    whole objects gets one side wrong; the BSP splits them and paints each half in order."""
    from renderer.scene import RenderState

    root = Group("Root")
    s = Scene(root)
    s.settings.lighting = False
    s.settings.clear_color = (1.0, 1.0, 1.0, 1.0)
    rs = root.add_child(RenderState("glass", blend=True, blend_src="src_alpha",
                                    blend_dst="one_minus_src_alpha"))
    red, blue = (1.0, 0.0, 0.0, 0.5), (0.0, 0.0, 1.0, 0.5)
    for angle, col, name in ((30.0, red, "A"), (-30.0, blue, "B")):
        t = rs.add_child(Transform(fm.rotate(angle, 0, 1, 0) @ fm.rotate(90, 1, 0, 0), name=name))
        t.add_child(Geometry("plane", name, params={"width": 2.0, "depth": 2.0, "divisions": 1}, color=col))
    view = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    proj = fm.ortho(-1.5, 1.5, -1.5, 1.5, 1, 10)

    def over(c, dst):
        return 0.5 * np.array(c[:3]) + 0.5 * dst

    white = np.ones(3)
    left_want = 255 * over(red, over(blue, white))  # x < 0: A (red) is in front
    right_want = 255 * over(blue, over(red, white))
    y, xl, xr = SIZE // 2, SIZE // 2 - 25, SIZE // 2 + 25
    bsp = shoot(s, view, proj, hidden_surface="bsp")
    assert np.abs(bsp[y, xl] - left_want).max() <= 2 and np.abs(bsp[y, xr] - right_want).max() <= 2
    z = shoot(s, view, proj)  # object order: one of the two sides is blended the wrong way round
    wrong = [np.abs(z[y, xl] - left_want).max() > 20, np.abs(z[y, xr] - right_want).max() > 20]
    assert sum(wrong) == 1
