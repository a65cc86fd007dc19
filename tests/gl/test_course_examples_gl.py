"""Issue 11 item 5's examples drawn: each against Mesa's own fixed-function pipeline, 1e and 1f
pixel for pixel the same after the same redisplays (the course: "the exact same output"),
1e-drift not, and the appendix's colour cube's corners in its colours."""

import numpy as np
import pytest

from renderer.examples import build_example


def _compare(ours, ref, tol=2, frac=0.998):
    diff = np.abs(ours - ref).max(axis=2)
    drawn = (ref.sum(axis=2) != ref[0, 0].sum()).mean()
    assert drawn > 0.02, "the reference drew (almost) nothing: the test would prove nothing"
    assert (diff <= tol).mean() >= frac, f"max diff {diff.max()}"


@pytest.mark.parametrize("key", ["1b", "1c-open", "1e", "1f", "1e-drift", "1g", "colorcube-course", "5", "6"])
def test_new_examples_match_fixed_function(draw, draw_legacy, key):
    scene = build_example(key)
    scene.update(0.4)  # a few redisplays in (1e, 1f, 1e-drift)
    _compare(draw(scene), draw_legacy(scene))


def test_1e_and_1f_give_the_same_picture_and_1e_drift_does_not(draw):
    e, f, d = build_example("1e"), build_example("1f"), build_example("1e-drift")
    for s in (e, f, d):
        for _ in range(40):
            s.update(1 / 60)  # 40 redisplays of 1e and 1f; 1e-drift (2 a second) makes 1
    a = draw(e)
    assert (a.sum(axis=2) > 0).mean() > 0.05
    assert np.array_equal(a, draw(f))
    assert not np.array_equal(draw(build_example("1e")), a)  # theta moved them
    d.update(1.0)  # two more redisplays: the spheres have drifted out of the picture
    assert (draw(d).sum(axis=2) > 0).mean() < 0.5 * (a.sum(axis=2) > 0).mean()


def test_course_colour_cube_faces_are_the_appendix_colours(draw):
    from renderer import math as fm

    scene = build_example("colorcube-course")
    # look straight at the front face (z = +dia): corners magenta, red, white, yellow
    xf = next(n for n in scene.nodes if n.kind == "transform")
    xf.matrix = fm.translate(0, 0, 0)
    img = draw(scene)
    h, w, _ = img.shape
    # top-left (-d, d, d) magenta, bottom-left (-d, -d, d) red, top-right white, bottom-right yellow
    q = int(w * 0.36), int(w * 0.64)
    expect = {(q[0], q[0]): (255, 0, 255), (q[1], q[0]): (255, 0, 0),
              (q[0], q[1]): (255, 255, 255), (q[1], q[1]): (255, 255, 0)}
    for (row, col), rgb in expect.items():
        px = img[row, col]
        assert np.all(np.abs(px - np.array(rgb)) < 60), (row, col, px, rgb)
