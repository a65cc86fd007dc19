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
