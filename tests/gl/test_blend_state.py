"""The blending fields as the renderer treats them: which edits rebuild the list (blend on/off
moves a group between opaque and transparent; the alpha test is a program switch) and which only
set GL state or a uniform (factors, blend colour, alpha reference, depth mask); the transparent
pass marks the selection in the stencil as the main pass does."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.gl.outline import partition
from renderer.overlay import HIGHLIGHT, Overlay
from renderer.scene import Geometry, Group, RenderState, Scene, Transform

VIEW = fm.look_at((0.0, 0.0, 6.0), (0, 0, 0), (0, 1, 0))
PROJ = fm.perspective(45.0, 1.0, 1.0, 20.0)


def _scene():
    root = Group("root")
    scene = Scene(root)
    scene.settings.lighting = False
    scene.settings.clear_color = (0.2, 0.3, 0.4, 1.0)
    root.add_child(Transform(translation=(0, 0, -2))).add_child(
        Geometry("cube", "wall", params={"size": 3.0}, color=(0.9, 0.8, 0.1, 1.0)))
    rs = root.add_child(RenderState("glass", blend=True, blend_src="src_alpha",
                                    blend_dst="one_minus_src_alpha"))
    balls = []
    for x in (-0.9, 0.9):
        balls.append(rs.add_child(Transform(translation=(x, 0, x * 0.5))).add_child(
            Geometry("sphere", f"ball {x:+}", params={"slices": 32, "stacks": 24},
                     color=(0.1, 0.3, 0.9, 0.5))))
    return scene, rs, balls


def _changed(a, b, frac=0.02):
    return (np.abs(a - b).max(axis=2) > 8).mean() > frac


@pytest.mark.parametrize("edit", [
    dict(blend_dst="one"), dict(blend_src="one"), dict(depth_write=False),
    dict(blend_src="constant_alpha", blend_color=(0.0, 0.0, 0.0, 0.8)),
], ids=["dst factor", "src factor", "depth mask", "blend colour"])
def test_factor_colour_and_depth_mask_edits_rebuild_nothing(draw, renderer, edit):
    scene, rs, _ = _scene()
    before = draw(scene, VIEW, PROJ)
    draw(scene, VIEW, PROJ)
    version = scene.state_version
    rs.set_fields(**edit)
    after = draw(scene, VIEW, PROJ)
    assert scene.state_version == version and not draw.stats.rebuilt
    assert draw.stats.uploaded_instances == 0
    if "depth_write" not in edit:  # (two balls apart: no depth write shows nothing here)
        assert _changed(before, after)


def test_blend_on_and_off_rebuilds_and_moves_the_group(draw, renderer):
    scene, rs, _ = _scene()
    draw(scene, VIEW, PROJ)
    rl = renderer._lists[scene.serial][2]
    assert len(rl.transparent) == 1 and len(rl.transparent[0].instances) == 2 and len(rl.opaque) == 1
    see_through = draw(scene, VIEW, PROJ)
    rs.blend = False
    solid = draw(scene, VIEW, PROJ)
    assert draw.stats.rebuilt
    rl = renderer._lists[scene.serial][2]
    assert rl.transparent == [] and len(rl.opaque) == 2
    assert _changed(see_through, solid)
    rs.blend = None  # inherit the scene's (off)
    assert np.array_equal(draw(scene, VIEW, PROJ), solid)
    scene.settings.blend = True  # now inherited from the scene: transparent again
    assert np.array_equal(draw(scene, VIEW, PROJ), see_through)


def test_the_scene_settings_blend_the_whole_scene(draw, renderer):
    scene, rs, _ = _scene()
    rs.set_fields(blend=None, blend_src=None, blend_dst=None)
    scene.settings.set_fields(blend=True, blend_src="one", blend_dst="one")
    draw(scene, VIEW, PROJ)
    rl = renderer._lists[scene.serial][2]
    assert rl.opaque == [] and len(rl.transparent) == 2
    img = draw(scene, VIEW, PROJ)
    # the middle: both balls (0.1, 0.3, 0.9) added to the wall (0.9, 0.8, 0.1) added to the
    # clear colour: white; with blending off there the nearer ball alone
    assert np.all(img[100, 100] >= 250)


def test_selected_transparent_instances_are_outlined(core_gl, renderer, draw):
    scene, _rs, balls = _scene()
    plain = draw(scene, VIEW, PROJ)
    ctx = core_gl
    ctx.bind()
    ov = Overlay()
    ov.set_visible(False, False)
    ov.update_selection(scene, [tuple(n.id for n in scene.paths(balls[1])[0])])
    marks = partition(renderer._lists[scene.serial][2].groups, ov.selected)
    assert len(marks) == 1  # the transparent group holds the selected instance
    stats = renderer.render(scene, VIEW, PROJ, selected=ov.selected)
    assert stats.gl_errors == []
    assert renderer.outline(HIGHLIGHT, ov.bounds, PROJ @ VIEW) == []
    img = ctx.read()[:, :, :3].astype(np.int16)
    hl = np.array([round(c * 255) for c in HIGHLIGHT[:3]])
    ring = np.abs(img - hl).max(axis=2) <= 2
    assert ring.sum() > 100
    ys, xs = np.nonzero(ring)
    assert xs.mean() > 110  # round the right-hand ball (x = +0.9), not the left one
    same = ~ring
    assert (np.abs(img - plain).max(axis=2)[same] <= 1).mean() > 0.999  # nothing else changed


def test_runs_draw_alike_with_and_without_base_instance(draw, draw_legacy, renderer):
    """Three groups interleaved in depth (many runs): OpenGL 4.2's base instance and 3.3's
    re-pointed attributes give the same pixels, and going back to a group draws it right."""
    root = Group("root")
    scene = Scene(root)
    scene.settings.lighting = False
    rs = root.add_child(RenderState("glass", blend=True, blend_src="src_alpha",
                                    blend_dst="one_minus_src_alpha"))
    kinds = [("sphere", {"slices": 12, "stacks": 8}), ("cube", {}), ("icosahedron", {})]
    for i in range(24):
        prim, params = kinds[i % 3]
        rs.add_child(Transform(translation=((i % 5) * 0.4 - 0.8, (i % 4) * 0.3 - 0.5, 2.0 - i * 0.2))
                     ).add_child(Geometry(prim, params={**params}, color=((i * 37 % 10) / 10, 0.5,
                                                                          (i % 3) / 2, 0.4)))
    (tp,) = [p for p in renderer.passes if p.name == "transparent"]
    assert tp.base_instance in (None, True, False)
    saved = tp.base_instance
    try:
        tp.base_instance = False
        old = draw(scene, VIEW, PROJ)
        assert draw.stats.draw_calls >= 20  # the order alternates between the groups
        tp.base_instance = None  # found again: what the context has
        new = draw(scene, VIEW, PROJ)
    finally:
        tp.base_instance = saved
    assert np.array_equal(old, new)
    from test_vs_fixed_function import _compare

    _compare(new, draw_legacy(scene, VIEW, PROJ))
