"""View > Texture debug: the mip-level and texels-per-pixel views, in the viewport."""

import numpy as np


def test_texture_debug_views_change_the_textured_viewport_and_back(qtbot, win, grab):
    win.open_example("7")
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None and win.viewport.last_stats.groups >= 2)
    plain = grab(win).astype(np.int16)
    win.actions["texture_debug_levels"].trigger()
    assert win.viewport.overrides["texture_debug"] == "levels"
    levels = grab(win).astype(np.int16)
    win.actions["texture_debug_texel_ratio"].trigger()
    ratio = grab(win).astype(np.int16)
    win.actions["texture_debug_off"].trigger()
    assert "texture_debug" not in win.viewport.overrides
    again = grab(win).astype(np.int16)
    for img in (levels, ratio):
        assert (np.abs(img - plain).max(axis=2) > 40).mean() > 0.02
    assert (np.abs(again - plain).max(axis=2) > 2).mean() < 0.001
    assert win.viewport.last_stats.gl_errors == []


def test_a_scrolling_texture_animates_the_viewport_and_stops_when_still(qtbot, win, grab):
    from renderer.scene import Texture

    win.open_example("7")
    tex = next(n for n in win.doc.scene.nodes if isinstance(n, Texture))
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None)
    assert not win.viewport._anim_timer.isActive()
    win.doc.edit(tex, lambda t: t.set_fields(scroll=(0.5, 0.0)), "Scroll texture")
    qtbot.waitUntil(lambda: win.viewport._anim_timer.isActive(), timeout=3000)
    a = grab(win).astype(np.int16)
    qtbot.wait(300)
    b = grab(win).astype(np.int16)
    assert (np.abs(a - b).max(axis=2) > 30).mean() > 0.005  # it moved by itself
    assert tex.offset == (0.0, 0.0)  # the stored offset never changes: the file stays the same
    win.doc.undo_stack.undo()
    qtbot.waitUntil(lambda: not win.viewport._anim_timer.isActive(), timeout=3000)
