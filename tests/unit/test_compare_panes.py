"""The compare view's panes (renderer.gl.compare): equal columns, and each pane shows all that
the single view shows (a narrow pane used to crop the scene to its middle)."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.gl.compare import pane_projection, pane_rects


def test_pane_rects_cover_the_viewport_in_equal_columns():
    rects = pane_rects(1000, 300, 3)
    assert [r[2] for r in rects] in ([333, 334, 333], [333, 333, 334], [334, 333, 333])
    assert rects[0][0] == 0 and rects[-1][0] + rects[-1][2] == 1000
    assert all(r[1] == 0 and r[3] == 300 for r in rects)


@pytest.mark.parametrize("projection", [fm.perspective(45.0, 2.0, 0.5, 50.0),
                                        fm.ortho(-4.0, 4.0, -2.0, 2.0, -10.0, 10.0)])
def test_a_pane_shows_everything_the_whole_view_shows(projection):
    rng = np.random.default_rng(1)
    view = fm.look_at((0, 0, 8), (0, 0, 0), (0, 1, 0))
    pts = rng.uniform(-6, 6, (2000, 3))

    def ndc(p, proj):
        c = (proj @ view @ np.c_[p, np.ones(len(p))].T).T
        return c[:, :3] / c[:, 3:]

    full = ndc(pts, projection)
    seen = np.all(np.abs(full) <= 1, axis=1)
    assert seen.sum() > 100
    narrow = ndc(pts[seen], pane_projection(projection, 2.0, 2.0 / 3))  # a third as wide
    assert np.all(np.abs(narrow[:, :2]) <= 1 + 1e-9)
    assert np.allclose(narrow[:, 0], full[seen, 0])  # the full width, the same place
    assert np.allclose(narrow[:, 1], full[seen, 1] / 3)  # more room above and below
    wide = ndc(pts[seen], pane_projection(projection, 2.0, 6.0))
    assert np.allclose(wide[:, 1], full[seen, 1]) and np.allclose(wide[:, 0], full[seen, 0] / 3)
