"""Shapes (every glBegin primitive type) drawn by Frustum's core-profile shaders against Mesa's
fixed function drawing the same ``glBegin(mode) ... glEnd()`` block: the triangulation and its
order (a quad's diagonal, a polygon's fan), the provoking vertex of flat shading, point sizes,
line widths and the front and back polygon modes."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.examples_shapes import SHAPES, make_shape, vertex
from renderer.scene import Group, Light, RenderState, Scene, Shape, Transform

VIEW = fm.look_at((0.0, 0.0, 3.2), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
PROJ = fm.perspective(45.0, 1.0, 1.0, 10.0)


def _scene(shape, rotation=None, lighting=False, shading="gouraud", **settings):
    root = Group("Root")
    scene = Scene(root)
    scene.settings.lighting = lighting
    scene.settings.shading = shading
    scene.settings.clear_color = (0.0, 0.0, 0.0, 1.0)
    for k, v in settings.items():
        setattr(scene.settings, k, v)
    if lighting:
        root.add_child(Light("L", position=(0.5, 1.0, 2.0, 1.0), specular=(0.6, 0.6, 0.6, 1.0)))
    root.add_child(Transform(rotation=rotation or (0.0, 0.0, 0.0))).add_child(shape)
    return scene


def _same(ours, ref, tol=2, frac=0.995, least=40):
    """Pixels drawn by either image agree (within ``tol`` levels) but for ``1 - frac`` of them."""
    bg = ref[0, 0]
    drawn = (np.abs(ref - bg).max(axis=2) > 0) | (np.abs(ours - bg).max(axis=2) > 0)
    assert (np.abs(ref - bg).max(axis=2) > 0).sum() >= least, "the reference drew (almost) nothing"
    diff = np.abs(ours - ref).max(axis=2)[drawn]
    close = (diff <= tol).mean()
    assert close >= frac, f"only {close:.4f} of {drawn.sum()} drawn pixels within {tol} levels"


@pytest.mark.parametrize("name", list(SHAPES))
@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_every_tutor_shape_matches_fixed_function(draw, draw_legacy, name, shading):
    """Each entry of the shapes tutor, smooth and flat shaded, as glBegin draws it."""
    scene = _scene(make_shape(name), SHAPES[name][4], shading=SHAPES[name][3] or shading)
    _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))


_QUAD = (vertex(-0.8, -0.8, 0.6, 0), vertex(0.8, -0.8, -0.6, 2), vertex(0.8, 0.8, 0.6, 3),
         vertex(-0.8, 0.8, -0.6, 4))


_DART = (vertex(-0.8, -0.8, 0.0, 0), vertex(0.0, -0.1, 0.0, 2), vertex(0.8, -0.8, 0.0, 3),
         vertex(0.0, 0.8, 0.0, 4))


@pytest.mark.parametrize("shading", ["gouraud", "flat"])
@pytest.mark.parametrize("rows,rotation", [(_QUAD, (-30.0, 20.0, 0.0)), (_DART, None)],
                         ids=["non-planar", "concave"])
def test_quads_split_where_mesa_splits_them(draw, draw_legacy, rows, rotation, shading):
    """Mesa splits a quad along 0-2 when smooth shaded and along 1-3 when flat shaded: a
    non-planar quad's colours and a concave quad's outline show which; the other split fails."""
    scene = _scene(Shape("quads", rows), rotation, shading=shading)
    ours, ref = draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ)
    _same(ours, ref)
    split = (0, 1, 3, 1, 2, 3) if shading == "gouraud" else (0, 1, 2, 0, 2, 3)  # the other one
    other = _scene(Shape("triangles", [rows[i] for i in split]), rotation, shading=shading)
    wrong = draw(other, VIEW, PROJ)
    if rows is _DART or shading == "gouraud":
        assert np.abs(wrong - ref).max(axis=2).mean() > np.abs(ours - ref).max(axis=2).mean() + 1


def test_concave_polygon_is_a_fan_from_vertex_0(draw, draw_legacy):
    """Figure 1.6b: the notch of a concave GL_POLYGON is filled, as OpenGL fills it."""
    name = "concave GL_POLYGON (figure 1.6b)"
    scene = _scene(make_shape(name))
    ours, ref = draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ)
    _same(ours, ref)
    h = ours.shape[0]
    notch = ours[int(h * 0.3), h // 2]  # inside the notch (x 0, y 0.45 in the shape)
    assert notch.max() > 0, "the notch should be filled by the fan"


@pytest.mark.parametrize("mode", ["polygon", "quads", "quad_strip", "triangle_strip", "triangle_fan"])
def test_flat_shading_provoking_vertex(draw, draw_legacy, mode):
    """Flat shading takes each primitive's provoking vertex: the first of a polygon, the last of
    every other primitive."""
    rows = SHAPES[{"polygon": "GL_POLYGON", "quads": "GL_QUADS", "quad_strip": "GL_QUAD_STRIP",
                   "triangle_strip": "GL_TRIANGLE_STRIP", "triangle_fan": "GL_TRIANGLE_FAN"}[mode]][1]
    scene = _scene(Shape(mode, rows), shading="flat")
    _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ), tol=1, frac=0.998)


@pytest.mark.parametrize("mode", ["polygon", "quads", "triangle_strip", "quad_strip"])
def test_lit_shapes_match_fixed_function(draw, draw_legacy, mode):
    rows = SHAPES[{"polygon": "GL_POLYGON", "quads": "GL_QUADS", "quad_strip": "GL_QUAD_STRIP",
                   "triangle_strip": "GL_TRIANGLE_STRIP"}[mode]][1]
    for shading in ("gouraud", "flat"):
        scene = _scene(Shape(mode, rows), (-20.0, 15.0, 0.0), lighting=True, shading=shading)
        _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))


_FOLDED = [vertex(-0.9, 0.6, 0.0, 0), vertex(-0.9, -0.6, 0.0, 1), vertex(-0.2, 0.7, -0.5, 2),
           vertex(-0.2, -0.7, -0.5, 3), vertex(0.2, 0.7, 0.5, 4), vertex(0.2, -0.7, 0.5, 5),
           vertex(0.9, 0.6, 0.0, 6), vertex(0.9, -0.6, 0.0, 7)]


# a non-planar hexagon: seen from the side, some of its fan's triangles turn their backs
_WAVY = [vertex(0.9 * np.cos(a), 0.9 * np.sin(a), 0.7 * (-1) ** k, k)
         for k, a in enumerate(np.linspace(0, 2 * np.pi, 6, endpoint=False))]


@pytest.mark.parametrize("front,back", [("fill", "line"), ("line", "fill"), ("fill", "point"),
                                        ("point", "line"), ("line", "line"), ("point", "point")])
@pytest.mark.parametrize("mode", ["triangle_strip", "triangles", "quad_strip", "quads", "polygon"])
def test_front_and_back_polygon_modes(draw, draw_legacy, front, back, mode):
    """glPolygonMode(GL_FRONT) and (GL_BACK) apart: a strip folded so both faces show."""
    rows = _FOLDED if mode != "polygon" else _WAVY
    shape = Shape(mode, rows, point_size=4.0, line_width=2.0, polygon_front=front, polygon_back=back)
    for shading in ("gouraud", "flat"):
        scene = _scene(shape.copy_node(), (0.0, 70.0, 0.0), shading=shading)
        # (where a point or line of one face lies on a pixel of the other face's, OpenGL's
        # primitive order decides which shows, Frustum's two draws the front's: a few pixels)
        _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ), frac=0.99, least=20)


@pytest.mark.parametrize("mode", ["quads", "polygon", "quad_strip"])
@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_outlines_with_flat_shading_take_the_provoking_vertex(draw, draw_legacy, mode, shading):
    """A flat-shaded quad's or polygon's outline is all its provoking vertex's colour."""
    rows = SHAPES[{"polygon": "GL_POLYGON", "quads": "GL_QUADS", "quad_strip": "GL_QUAD_STRIP"}[mode]][1]
    scene = _scene(Shape(mode, rows, polygon_front="line", polygon_back="line", line_width=2.0),
                   shading=shading)
    _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ), least=20)


@pytest.mark.parametrize("mode", ["quads", "polygon", "quad_strip"])
def test_wireframe_quads_and_polygons_have_no_diagonals(draw, draw_legacy, mode):
    """glPolygonMode(GL_FRONT_AND_BACK, GL_LINE): the outline of each quad or polygon only."""
    rows = SHAPES[{"polygon": "GL_POLYGON", "quads": "GL_QUADS", "quad_strip": "GL_QUAD_STRIP"}[mode]][1]
    scene = _scene(Shape(mode, rows, polygon_front="line", polygon_back="line", line_width=2.0))
    _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ), least=20)


@pytest.mark.parametrize("size", [2.0, 4.0, 8.0])
def test_point_size(draw, draw_legacy, size):
    scene = _scene(Shape("points", SHAPES["GL_POINTS"][1], point_size=size))
    ours, ref = draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ)
    _same(ours, ref, least=8)
    assert (ours.max(axis=2) > 0).sum() >= 8 * size * size * 0.8


@pytest.mark.parametrize("size", [1.0, 3.0, 9.0])
def test_odd_point_sizes(draw, draw_legacy, size):
    """Odd sizes on the tutor's ring (some centres on pixel edges): legacy GL's tie-breaking
    (``renderer.gl.features.points``)."""
    scene = _scene(Shape("points", SHAPES["GL_POINTS"][1], point_size=size))
    _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ), tol=0, frac=1.0, least=8)


@pytest.mark.parametrize("size", [1.0, 2.0, 3.0, 4.0])
def test_points_on_pixel_edges_and_centres(draw, draw_legacy, size):
    """Points at every 1/16 pixel across a pixel, and just off its edges and centre, under a
    pixel-aligned glOrtho: the same pixels as legacy points (whose ties a core profile's point
    sprites break the other way without the nudge)."""
    proj = fm.ortho(0, 200, 0, 200, -1, 1)
    fs = list(np.arange(0, 1, 1 / 16)) + [1 / 256, 255 / 256, 0.5 - 1 / 256, 0.5 + 1 / 256]
    rows = [vertex(10 + 10 * (k % 18) + f, 10 + 40 * (k // 18) + f, 0.0, k) for k, f in enumerate(fs)]
    rows += [vertex(10 + 10 * k + 0.5, 150 + f, 0.0, k) for k, f in enumerate(fs[:18])]
    scene = _scene(Shape("points", rows, point_size=size))
    _same(draw(scene, np.eye(4), proj), draw_legacy(scene, np.eye(4), proj), tol=0, frac=1.0, least=8)


@pytest.mark.parametrize("width", [1.0, 3.0, 6.0])
@pytest.mark.parametrize("mode", ["lines", "line_strip", "line_loop"])
def test_line_width(draw, draw_legacy, mode, width):
    scene = _scene(Shape(mode, SHAPES["GL_" + mode.upper()][1], line_width=width))
    _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ), least=20)


def test_node_sizes_beat_the_render_state_in_scope(draw, draw_legacy):
    """A shape's own point size wins over a RenderState above it; blank inherits it."""
    root = Group("Root")
    scene = Scene(root)
    scene.settings.lighting = False
    rs = root.add_child(RenderState("sizes", point_size=7.0))
    rs.add_child(Transform(translation=(-0.5, 0, 0))).add_child(
        Shape("points", SHAPES["GL_POINTS"][1][:4]))
    rs.add_child(Transform(translation=(0.5, 0, 0))).add_child(
        Shape("points", SHAPES["GL_POINTS"][1][4:], point_size=2.0))
    _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ), least=8)


def test_culling_in_scope_applies_to_split_faces(draw, draw_legacy):
    shape = Shape("triangle_strip", _FOLDED, polygon_front="line", polygon_back="fill")
    for cull in ("back", "front", "front_and_back"):
        scene = _scene(shape.copy_node(), (0.0, 70.0, 0.0), cull=cull)
        ours, ref = draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ)
        if cull == "front_and_back":
            assert ours.max() == 0 and ref.max() == 0
        else:
            _same(ours, ref, least=20)


@pytest.mark.parametrize("mode", ["line", "point"])
@pytest.mark.parametrize("cull", ["back", "front"])
def test_culled_quad_outlines(draw, draw_legacy, mode, cull):
    """glCullFace with both faces of non-planar quads in line or point mode: only the outlines
    (or vertices) of the triangles not culled, no diagonals."""
    shape = Shape("quads", _FOLDED, point_size=4.0, line_width=2.0, polygon_front=mode,
                  polygon_back=mode)
    for shading in ("gouraud", "flat"):
        scene = _scene(shape.copy_node(), (0.0, 70.0, 0.0), cull=cull, shading=shading)
        _same(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ), least=10)


def test_facing_edges_follow_the_view():
    """The outline edges one face draws flip to the other face seen from behind."""
    from renderer.gl.face_edges import facing_edges

    mesh = Shape("quads", _QUAD).mesh_for("gouraud", unfilled=True)
    front = fm.perspective(45.0, 1.0, 1.0, 10.0) @ VIEW
    behind = fm.perspective(45.0, 1.0, 1.0, 10.0) @ fm.look_at((0, 0, -3.2), (0, 0, 0), (0, 1, 0))
    assert len(facing_edges(mesh, front, "front")) == 4 and len(facing_edges(mesh, front, "back")) == 0
    assert len(facing_edges(mesh, behind, "back")) == 4 and len(facing_edges(mesh, behind, "front")) == 0


def test_wide_lines_are_available_on_the_core_context(draw):
    """Line widths above 1 are drawn natively: the core contexts Frustum makes (this one and the
    viewport's, which asks for deprecated functions) are not forward-compatible, and llvmpipe's
    GL_ALIASED_LINE_WIDTH_RANGE goes past 1 (a forward-compatible context would clamp to 1:
    ``glstate.StateTracker``)."""
    from OpenGL import GL

    draw.ctx.make_current()
    lo, hi = np.asarray(GL.glGetFloatv(GL.GL_ALIASED_LINE_WIDTH_RANGE)).ravel()[:2]
    assert lo <= 1.0 and hi >= 6.0
    assert draw.r._state.max_line_width >= 6.0
