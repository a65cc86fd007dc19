"""A uniform-only field edited on the scene's own settings (not on a RenderState node) shows in
the next frame without a list rebuild, as the same edit on a RenderState node does."""

import numpy as np

from renderer import math as fm
from renderer.scene import Geometry, Group, Light, Scene

VIEW = fm.look_at((0.0, 0.0, 5.0), (0, 0, 0), (0, 1, 0))
PROJ = fm.perspective(45.0, 1.0, 1.0, 10.0)


def test_scene_settings_uniform_edit_is_drawn_without_a_rebuild(draw, draw_legacy):
    root = Group("root")
    root.add_child(Light("sun", position=(0.0, 0.0, 1.0, 0.0)))
    root.add_child(Geometry("cube"))
    scene = Scene(root)
    before = draw(scene, VIEW, PROJ)
    draw(scene, VIEW, PROJ)
    scene.settings.global_ambient = (1.0, 0.0, 0.0, 1.0)
    after = draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt
    assert (np.abs(after - before).max(axis=2) > 20).mean() > 0.05
    ref = draw_legacy(scene, VIEW, PROJ)
    assert (np.abs(after - ref).max(axis=2) <= 2).mean() >= 0.998
