"""Blending, the alpha test and the depth mask against Mesa's own fixed-function pipeline.

The reference (``fixed_function.draw_fixed_function``) draws with glBlendFunc, glBlendColor,
glAlphaFunc and glDepthMask, opaque geometry first and then the translucent one at a time,
farthest first by the eye-space z of its box centre from GL's own modelview.  The tolerance is
``test_vs_fixed_function``'s: 99.8% of pixels within 2 levels of 255.
"""

import numpy as np
import pytest
from test_vs_fixed_function import _compare

from renderer import math as fm
from renderer.geometry import MeshData
from renderer.scene import Geometry, Group, Light, Material, RenderState, Scene, Texture, Transform

VIEW = fm.look_at((0.4, 0.6, 6.0), (0, 0, 0), (0, 1, 0))
BEHIND = fm.look_at((0.4, 0.6, -6.0), (0, 0, 0), (0, 1, 0))  # the other side of the scene
PROJ = fm.perspective(45.0, 1.0, 1.0, 20.0)
TRANSLUCENT = dict(blend=True, blend_src="src_alpha", blend_dst="one_minus_src_alpha")


def _scene(lighting=False, clear=(0.2, 0.3, 0.4, 1.0)):
    root = Group("root")
    scene = Scene(root)
    scene.settings.clear_color = clear
    scene.settings.lighting = lighting
    if lighting:
        root.add_child(Light("sun", position=(0.5, 1.0, 1.0, 0.0)))
    return scene, root


def _at(parent, xyz, geometry):
    return parent.add_child(Transform(translation=xyz)).add_child(geometry)


def _ball(color, radius=1.0, name="ball"):
    return Geometry("sphere", name, params={"radius": radius, "slices": 32, "stacks": 24}, color=color)


def _over_object_and_background(**state):
    """An opaque box behind and to the left; a translucent ball in front that covers part of
    it and part of the background."""
    scene, root = _scene()
    _at(root, (-0.8, 0.0, -1.5), Geometry("cube", "box", params={"size": 1.6}, color=(0.9, 0.6, 0.1, 1.0)))
    rs = root.add_child(RenderState("glass", **state))
    _at(rs, (0.3, 0.0, 0.0), _ball((0.1, 0.5, 0.9, 0.45)))
    return scene


FACTORS = {
    "translucent": dict(blend_src="src_alpha", blend_dst="one_minus_src_alpha"),
    "additive": dict(blend_src="one", blend_dst="one"),
    "additive by alpha": dict(blend_src="src_alpha", blend_dst="one"),
    "multiply": dict(blend_src="dst_color", blend_dst="zero"),
    "screen": dict(blend_src="one_minus_dst_color", blend_dst="one"),
    "src colour": dict(blend_src="zero", blend_dst="one_minus_src_color"),
    "constant": dict(blend_src="constant_color", blend_dst="one_minus_constant_alpha",
                     blend_color=(0.3, 0.6, 0.9, 0.25)),
    "constant alpha": dict(blend_src="constant_alpha", blend_dst="one_minus_constant_color",
                           blend_color=(0.3, 0.6, 0.9, 0.6)),
    "saturate": dict(blend_src="src_alpha_saturate", blend_dst="one"),
    "dst alpha": dict(blend_src="one_minus_dst_alpha", blend_dst="dst_alpha"),
}


@pytest.mark.parametrize("name", FACTORS)
def test_blend_factors_over_another_object_and_the_background(draw, draw_legacy, name):
    scene = _over_object_and_background(blend=True, **FACTORS[name])
    ours, ref = draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ)
    _compare(ours, ref)
    opaque = draw(_over_object_and_background(), VIEW, PROJ)
    if name not in ("src colour",):  # (zero, 1 - src colour) over black would look opaque
        assert (np.abs(ours - opaque).max(axis=2) > 10).mean() > 0.02, "blending changed nothing"


def test_alpha_from_the_material_when_lit_and_from_the_texture(draw, draw_legacy):
    scene, root = _scene(lighting=True)
    _at(root, (-0.6, 0.2, -1.5), Geometry("cube", "box", params={"size": 1.6}))
    rs = root.add_child(RenderState("glass", **TRANSLUCENT))
    m = rs.add_child(Material("glass", diffuse=(0.2, 0.8, 0.4, 0.35), specular=(0.8, 0.8, 0.8, 1.0),
                              shininess=40))
    _at(m, (0.6, 0.0, 0.0), _ball((1, 1, 1, 1), name="lit ball"))  # the colour's alpha is not read
    tex = rs.add_child(Texture("decal", image="builtin:decal", env_mode="modulate",
                               mag_filter="nearest", min_filter="nearest"))
    _at(tex, (-0.9, -0.9, 1.0), Geometry("cube", "decal box", params={"size": 1.0}))
    _compare(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))


def _pair(near_first: bool, one_group: bool):
    """Two overlapping translucent objects, the near one red, the far one green."""
    scene, root = _scene()
    _at(root, (0.0, -1.6, -3.0), Geometry("cube", "floor", params={"size": 1.2}, color=(0.9, 0.9, 0.9, 1.0)))
    if one_group:  # same mesh, state and material: one draw group of two instances
        rs = root.add_child(RenderState("glass", **TRANSLUCENT))
        near, far = rs, rs
    else:
        near = root.add_child(RenderState("near glass", **TRANSLUCENT))
        far = root.add_child(RenderState("far glass", **TRANSLUCENT))
    items = [(near, (0.3, 0.2, 0.8), (0.9, 0.1, 0.1, 0.5)), (far, (-0.3, -0.1, -0.8), (0.1, 0.9, 0.2, 0.6))]
    for parent, xyz, color in items if near_first else items[::-1]:
        _at(parent, xyz, _ball(color))
    return scene


@pytest.mark.parametrize("one_group", [True, False], ids=["one group", "two groups"])
def test_two_translucent_objects_draw_alike_whichever_comes_first_in_the_tree(draw, draw_legacy, legacy_gl,
                                                                            one_group):
    a, b = _pair(True, one_group), _pair(False, one_group)
    ours_a, ours_b = draw(a, VIEW, PROJ), draw(b, VIEW, PROJ)
    assert np.array_equal(ours_a, ours_b)
    ref = draw_legacy(b, VIEW, PROJ)  # (the reference sorts as well)
    _compare(ours_a, ref)
    _compare(ours_b, ref)
    # drawn in tree order, near first, the result is visibly different: the order matters
    wrong = _unsorted(legacy_gl, a)
    assert (np.abs(wrong - ref).max(axis=2) > 10).mean() > 0.01


def _unsorted(legacy_gl, scene):
    """The reference drawn in tree order (no sorting of the translucent draws)."""
    from fixed_function import draw_fixed_function

    legacy_gl.make_current()
    legacy_gl.bind()
    draw_fixed_function(scene, VIEW, PROJ, sort_transparent=False)
    return legacy_gl.read()[:, :, :3].astype(np.int16)


def test_a_translucent_object_behind_an_opaque_one_is_hidden(draw, draw_legacy):
    scene, root = _scene()
    rs = root.add_child(RenderState("glass", **TRANSLUCENT))
    ball = _at(rs, (0.6, 0.3, -2.0), _ball((0.1, 0.9, 0.2, 0.5), radius=1.2))  # first in the tree
    _at(root, (0.0, 0.0, 0.5), Geometry("cube", "wall", params={"size": 1.5}, color=(0.8, 0.3, 0.2, 1.0)))
    ours = draw(scene, VIEW, PROJ)
    _compare(ours, draw_legacy(scene, VIEW, PROJ))
    ball.visible = False
    wall_only = draw(scene, VIEW, PROJ)
    wall = np.all(wall_only == np.array([204, 77, 51]), axis=2) | (
        np.abs(wall_only - np.array([204, 77, 51])).max(axis=2) <= 1)
    assert wall.mean() > 0.05
    assert np.array_equal(ours[wall], wall_only[wall])  # where the wall is, no trace of the ball
    assert (np.abs(ours - wall_only).max(axis=2) > 10).mean() > 0.02  # the ball shows elsewhere


def _row(parent):
    """Three translucent balls of one draw group, one behind the other along z."""
    for i, (z, color) in enumerate(((1.2, (0.9, 0.1, 0.1, 0.5)), (0.0, (0.1, 0.9, 0.1, 0.5)),
                                    (-1.2, (0.1, 0.2, 0.9, 0.5)))):
        _at(parent, (0.25 * i, 0.1 * i, z), _ball(color, radius=0.8))


def test_the_order_is_made_each_frame_and_uploaded_only_when_it_changes(draw, draw_legacy):
    scene, root = _scene()
    _row(root.add_child(RenderState("glass", **TRANSLUCENT)))
    front = draw(scene, VIEW, PROJ)
    assert draw.stats.draw_calls == 1, "one group sorted in its buffer: one run, one draw"
    _compare(front, draw_legacy(scene, VIEW, PROJ))
    draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt and draw.stats.uploaded_instances == 0
    slightly = fm.look_at((0.5, 0.7, 6.0), (0, 0, 0), (0, 1, 0))
    draw(scene, slightly, PROJ)
    assert draw.stats.uploaded_instances == 0, "the camera moved, the order did not"
    back = draw(scene, BEHIND, PROJ)
    assert not draw.stats.rebuilt and draw.stats.uploaded_instances == 3
    assert draw.stats.draw_calls == 1
    _compare(back, draw_legacy(scene, BEHIND, PROJ))
    _compare(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))  # and back again


def test_instances_of_different_groups_interleave_by_depth(draw, draw_legacy):
    """Near and far balls of one group with a box of another between them: three runs."""
    scene, root = _scene()
    rs = root.add_child(RenderState("glass", **TRANSLUCENT))
    _at(rs, (0.2, 0.0, 1.5), _ball((0.9, 0.1, 0.1, 0.4), radius=0.7))
    _at(rs, (-0.2, 0.0, -1.5), _ball((0.1, 0.2, 0.9, 0.6), radius=0.7))
    _at(rs, (0.0, 0.1, 0.0), Geometry("cube", "box", params={"size": 1.2}, color=(0.1, 0.9, 0.1, 0.5)))
    _compare(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))
    assert draw.stats.draw_calls == 3
    _compare(draw(scene, BEHIND, PROJ), draw_legacy(scene, BEHIND, PROJ))


def _alpha_ramp_quad(**state):
    """A quad whose vertex alpha runs from 0 (left) to 1 (right), over an opaque box."""
    scene, root = _scene()
    _at(root, (0.0, 0.0, -2.0), Geometry("cube", "box", params={"size": 2.0}, color=(0.9, 0.6, 0.1, 1.0)))
    pos = np.array([(-1.5, -1.2, 0), (1.5, -1.2, 0), (1.5, 1.2, 0), (-1.5, 1.2, 0)], np.float32)
    colors = np.array([(0.2, 0.4, 1, 0), (1, 0.2, 0.6, 1), (1, 1, 0.2, 1), (0.2, 1, 1, 0)], np.float32)
    mesh = MeshData(pos, np.array([0, 1, 2, 0, 2, 3], np.uint32), colors=colors, name="ramp")
    rs = root.add_child(RenderState("cut-out", **state))
    rs.add_child(Geometry(mesh=mesh, name="ramp"))
    return scene, rs


@pytest.mark.parametrize("func", ["greater", "gequal", "less", "lequal", "notequal", "equal"])
def test_alpha_test_on_vertex_alpha(draw, draw_legacy, func):
    scene, _ = _alpha_ramp_quad(alpha_test=func, alpha_ref=0.5)
    _compare(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))


def test_alpha_test_never_draws_nothing_and_the_reference_is_a_uniform(draw, draw_legacy):
    scene, rs = _alpha_ramp_quad(alpha_test="never")
    box_only, _ = _alpha_ramp_quad(alpha_test="never")
    box_only.root.children[-1].visible = False
    assert np.array_equal(draw(scene, VIEW, PROJ), draw(box_only, VIEW, PROJ))
    rs.alpha_test = "greater"
    rs.alpha_ref = 0.5
    half = draw(scene, VIEW, PROJ)
    assert draw.stats.rebuilt  # a new comparison is a new program
    rs.alpha_ref = 0.8
    most = draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt  # the reference is a uniform
    assert (np.abs(half - most).max(axis=2) > 10).mean() > 0.03
    _compare(most, draw_legacy(scene, VIEW, PROJ))


@pytest.mark.parametrize("blend", [False, True], ids=["cut-out", "cut-out and blended"])
def test_alpha_test_greater_half_with_a_texture(draw, draw_legacy, blend):
    scene, root = _scene(lighting=True)
    _at(root, (0.0, 0.0, -2.0), Geometry("cube", "box", params={"size": 2.0}))
    rs = root.add_child(RenderState("cut-out", alpha_test="greater", alpha_ref=0.5,
                                    **(TRANSLUCENT if blend else {})))
    tex = rs.add_child(Texture("decal", image="builtin:decal", env_mode="modulate",
                               mag_filter="nearest", min_filter="nearest"))
    t = tex.add_child(Transform(rotation=(90, 0, 0)))
    t.add_child(Geometry("plane", "pane", params={"width": 3.0, "depth": 3.0, "divisions": 1}))
    ours = draw(scene, VIEW, PROJ)
    _compare(ours, draw_legacy(scene, VIEW, PROJ))
    rs.alpha_test = "always"
    assert (np.abs(draw(scene, VIEW, PROJ) - ours).max(axis=2) > 10).mean() > 0.05


def test_depth_write_off(draw, draw_legacy):
    """A near ball that does not write depth, drawn first, is painted over by the box behind
    it (both opaque, so both drawn in tree order); with depth writes on it hides the box."""
    scene, root = _scene()
    rs = root.add_child(RenderState("no depth write", depth_write=False))
    _at(rs, (0.3, 0.0, 1.0), _ball((0.9, 0.2, 0.2, 1.0), radius=0.9))
    _at(root, (-0.2, 0.0, -1.0), Geometry("cube", "box", params={"size": 1.8}, color=(0.2, 0.8, 0.3, 1.0)))
    ours = draw(scene, VIEW, PROJ)
    _compare(ours, draw_legacy(scene, VIEW, PROJ))
    rs.depth_write = True
    with_depth = draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt  # the depth mask is GL state, set per draw
    assert (np.abs(with_depth - ours).max(axis=2) > 10).mean() > 0.03
    _compare(with_depth, draw_legacy(scene, VIEW, PROJ))


def test_translucent_with_depth_writes_off_and_opaque_in_front(draw, draw_legacy):
    scene, root = _scene(lighting=True)
    glass = root.add_child(RenderState("glass", depth_write=False, **TRANSLUCENT))
    m = glass.add_child(Material("glass", diffuse=(0.6, 0.8, 1.0, 0.3)))
    for x in (-0.7, 0.7):
        _at(m, (x, 0.0, -0.5 * x), _ball((1, 1, 1, 1), radius=0.9))
    _at(root, (0.0, -0.6, 1.2), Geometry("cube", "block", params={"size": 0.7}))
    _compare(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))
    _compare(draw(scene, BEHIND, PROJ), draw_legacy(scene, BEHIND, PROJ))


def test_the_blend_example_matches_fixed_function(draw, draw_legacy):
    from renderer.examples import build_example

    scene = build_example("blend")
    _compare(draw(scene), draw_legacy(scene))
    reversed_scene = build_example("blend")
    g2 = next(n for n in reversed_scene.nodes if n.kind == "render_state" and n.blend)
    kids = list(g2.children)
    for k in kids:
        g2.remove_child(k)
    for k in reversed(kids):
        g2.add_child(k)
    assert np.array_equal(draw(reversed_scene), draw(scene))  # the tree order does not matter


@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_vertex_alpha_blends(draw, draw_legacy, shading):
    scene, _ = _alpha_ramp_quad(**TRANSLUCENT)
    scene.settings.shading = shading
    _compare(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))


@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_colour_material_takes_the_colours_alpha(draw, draw_legacy, shading):
    """With GL_COLOR_MATERIAL (ambient and diffuse) the diffuse alpha is the colour's."""
    scene, root = _scene(lighting=True)
    scene.settings.shading = shading
    _at(root, (-0.6, 0.2, -1.5), Geometry("cube", "box", params={"size": 1.6}))
    rs = root.add_child(RenderState("glass", color_material=True, two_sided=True, **TRANSLUCENT))
    _at(rs, (0.5, 0.0, 0.0), _ball((0.9, 0.4, 0.1, 0.35)))
    _at(rs, (-0.7, -0.6, 1.0), _ball((0.2, 0.4, 0.9, 0.6), radius=0.6))
    ours = draw(scene, VIEW, PROJ)
    _compare(ours, draw_legacy(scene, VIEW, PROJ))
    rs.blend = False
    assert (np.abs(draw(scene, VIEW, PROJ) - ours).max(axis=2) > 10).mean() > 0.02


@pytest.mark.parametrize("view", [VIEW, BEHIND], ids=["front", "behind"])
def test_orthographic_and_a_scaled_view_sort_by_eye_z_too(draw, draw_legacy, view):
    """An orthographic projection, and a view with a non-uniform scale in it (not rigid: lighting
    in eye space), order by eye z as the perspective case does."""
    scene = _pair(True, one_group=False)
    ortho = fm.ortho(-3, 3, -3, 3, 1, 20)
    _compare(draw(scene, view, ortho), draw_legacy(scene, view, ortho))
    squashed = fm.scale(1.2, 0.8, 1.0) @ view
    _compare(draw(scene, squashed, PROJ), draw_legacy(scene, squashed, PROJ))
