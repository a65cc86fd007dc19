"""What the renderer keeps between frames (the camera's uniforms and lighting frame, the lights
in that frame, the frustum's plane rows) never shows a stale frame: a renderer that drew
other cameras, lights and scenes before draws each frame exactly as a fresh renderer does."""

import numpy as np

from renderer import math as fm
from renderer.gl import Renderer
from renderer.scene import Geometry, Group, Light, Scene, Transform


def lit_scene(color):
    root = Group("Root")
    arm = root.add_child(Transform(name="arm"))  # (a light lights its siblings' subtrees)
    light = arm.add_child(Light("sun", position=(0, 0, 1, 0), diffuse=color))
    for k in range(5):
        t = arm.add_child(Transform(fm.translate(2.5 * (k - 2), 0, 0), name=f"t{k}"))
        t.add_child(Geometry("sphere", f"ball{k}", params={"radius": 1, "slices": 24, "stacks": 24}))
    return Scene(root), arm, light


def test_a_renderer_that_drew_other_frames_draws_as_a_fresh_one(draw, core_gl):
    a, arm, light = lit_scene((1.0, 1.0, 1.0, 1.0))
    b, _, _ = lit_scene((1.0, 0.2, 0.2, 1.0))  # the same node layout, another light colour
    proj = fm.perspective(50, 1, 1, 40)
    near, far = fm.look_at((0, 0, 9), (0, 0, 0), (0, 1, 0)), fm.look_at((3, 2, 14), (0, 0, 0), (0, 1, 0))
    steps = [
        (a, near, None), (a, far, None),  # the camera moves
        (a, far, lambda: setattr(arm, "rotation", (0, 40, 0))),  # the light's transform turns
        (a, far, lambda: setattr(light, "diffuse", (0.2, 1.0, 0.2, 1.0))),  # its colour changes
        (b, far, None), (a, far, None),  # another scene, then back
        (a, near, lambda: setattr(light, "position", (1, 0, 0, 0))),
        (a, np.diag([1.0, 1.0, 1.0, 1.0]) @ fm.translate(0, 0, -12) @ fm.scale(1, 1, 2), None),  # not rigid
    ]
    seen = []
    for k, (scene, view, change) in enumerate(steps):
        if change is not None:
            change()
        img = draw(scene, view, proj)
        core_gl.make_current()
        fresh = Renderer()
        fresh.render(scene, view, proj)
        want = core_gl.read()[:, :, :3].astype(np.int16)
        fresh.release()
        assert np.array_equal(img, want), k
        seen.append(img.tobytes())
    assert seen[5] == seen[3]  # (back to scene a as it was)
    assert len(set(seen)) == len(steps) - 1  # (every other step changed the picture)
