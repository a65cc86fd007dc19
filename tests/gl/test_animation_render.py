"""Animation nodes drawn: a Spin at time t is the pixels of glRotatef(theta(t)), the animated
course examples match Mesa's fixed function at any time, and a played clock draws what a seek
to the same time draws."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.examples import build_example
from renderer.scene import Geometry, Group, Keyframes, Scene, Spin, Transform
from renderer.scene.keys import Key


def _compare(ours, ref, tol=2, frac=0.998):
    diff = np.abs(ours - ref).max(axis=2)
    drawn = (ref.sum(axis=2) != ref[0, 0].sum()).mean()
    assert drawn > 0.02, "the reference drew (almost) nothing: the test would prove nothing"
    assert (diff <= tol).mean() >= frac, f"max diff {diff.max()}"


def _one(parent_node):
    root = Group("Root")
    s = Scene(root)
    s.settings.lighting = False
    root.add_child(parent_node).add_child(Geometry("color_cube", "cube", params={"size": 1.0}))
    return s


def test_a_spin_at_time_t_draws_as_glrotate_of_its_angle(draw):
    spin_scene = _one(Spin("spin", axis=(1, 2, 0), rate=75.0, phase=10.0))
    spin_scene.seek(1.7)
    fixed = _one(Transform(fm.rotate(10.0 + 75.0 * 1.7, 1, 2, 0), name="glRotatef"))
    view, proj = fm.look_at((0, 0, 3), (0, 0, 0), (0, 1, 0)), fm.perspective(50, 1, 1, 10)
    a, b = draw(spin_scene, view, proj), draw(fixed, view, proj)
    assert np.abs(a - b).max() <= 1 and (a.sum(axis=2) > 0).mean() > 0.05
    spin_scene.seek(0.0)  # and the image moves with the clock
    assert (np.abs(draw(spin_scene, view, proj) - a).max(axis=2) > 30).mean() > 0.02


@pytest.mark.parametrize("key", ["1a", "1j", "colorcube"])
@pytest.mark.parametrize("t", [0.8, 4.25])
def test_animated_examples_match_fixed_function_at_any_time(draw, draw_legacy, key, t):
    scene = build_example(key)
    scene.seek(t)
    _compare(draw(scene), draw_legacy(scene))


def test_played_clock_draws_what_a_seek_draws(draw):
    played, sought = build_example("1j"), build_example("1j")
    k = Keyframes("Bob", keys=[Key(0.0), Key(1.0, (0, 0.4, 0), (0, 0, 40), interpolation="smooth")],
                  loop="pingpong")
    for s in (played, sought):
        spin = next(n for n in s.nodes if n.kind == "spin")
        s.root.remove_child(spin)
        s.root.add_child(Keyframes("Bob", id=k.id, keys=k.keys, loop=k.loop)).add_child(spin)
    for _ in range(45):
        played.update(1.0 / 30.0)
    sought.seek(played.time)
    assert np.array_equal(draw(played), draw(sought))
