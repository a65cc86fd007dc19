"""The normals overlay drawn by the renderer over a scene: the lines leave the surface on the side
the normals point to (the other side after a flip), as long as asked, in the overlay's colours."""

import numpy as np

from renderer import math as fm
from renderer.geometry import MeshData
from renderer.normals_overlay import COLORS, NormalsOverlay
from renderer.scene import Geometry, Group, Light, Scene

SIZE = 200
PROJ = fm.perspective(40.0, 1.0, 1.0, 10.0)
SIDE = fm.look_at((0.0, 0.0, 4.0), (0, 0, 0), (0, 1, 0))  # x runs to the right


def _render(core_gl, renderer, scene, ov, view=SIDE):
    core_gl.make_current()
    if (core_gl.width, core_gl.height) != (SIZE, SIZE):
        core_gl.resize(SIZE, SIZE)
    renderer.render(scene, view, PROJ)
    ov.update(scene)
    if not ov.empty:
        renderer.render(ov.scene, view, PROJ, clear=False)
    return core_gl.read()[:, :, :3].astype(int)  # bottom row first, as glReadPixels


def _col_row(p, view=SIDE):
    c = PROJ @ view @ np.append(p, 1.0)
    ndc = c[:3] / c[3]
    return (ndc[0] + 1) / 2 * SIZE, (ndc[1] + 1) / 2 * SIZE


def _line_mask(img, kind):
    """Pixels of the overlay's lines: its hue, from the dim foot to the bright tip."""
    tip = np.array(COLORS[kind][:3])
    unit = img / np.maximum(img.max(axis=2, keepdims=True), 1)
    return (np.abs(unit - tip / tip.max()).max(axis=2) < 0.2) & (img.max(axis=2) > 80)


def _near(mask, p, r=3):
    col, row = (int(round(v)) for v in _col_row(p))
    return mask[max(0, row - r):row + r + 1, max(0, col - r):col + r + 1].any()


def _wall():
    """A square in the plane x = 0, counter-clockwise seen from +x, lit from +x."""
    quad = MeshData([(0, -0.5, 0.5), (0, -0.5, -0.5), (0, 0.5, -0.5), (0, 0.5, 0.5)],
                    [(0, 1, 2), (0, 2, 3)], normals=[(1, 0, 0)] * 4)
    root = Group("root")
    root.add_child(Light("sun", position=(1, 0, 1, 0)))
    g = root.add_child(Geometry(mesh=quad, name="wall", normals="as built"))
    return Scene(root), g


def test_face_normals_are_drawn_on_the_front_side_and_flip_with_the_surface(core_gl, renderer):
    scene, g = _wall()
    ov = NormalsOverlay()
    ov.set_view("face", 1.0)
    mask = _line_mask(_render(core_gl, renderer, scene, ov), "face")
    assert ov.count == 2
    centroid = np.array((0.0, -0.5 / 3, 0.5 / 3))  # the first triangle's
    assert _near(mask, centroid + (0.9, 0, 0)) and not _near(mask, centroid - (0.9, 0, 0))
    g.flip_normals = True  # winding reversed: the front side, and the normals, face -x now
    mask = _line_mask(_render(core_gl, renderer, scene, ov), "face")
    assert _near(mask, centroid - (0.9, 0, 0)) and not _near(mask, centroid + (0.9, 0, 0))


def test_vertex_normal_lines_are_as_long_as_asked(core_gl, renderer):
    scene, g = _wall()
    ov = NormalsOverlay()
    for length in (0.4, 1.2):
        ov.set_view("vertex", length)
        mask = _line_mask(_render(core_gl, renderer, scene, ov), "vertex")
        cols = np.flatnonzero(mask.any(axis=0))
        c0, _ = _col_row((0.0, 0.5, 0.5))
        c1, _ = _col_row((length, 0.5, 0.5))
        assert len(cols), f"no vertex-normal lines drawn at length {length}"
        assert cols.min() >= min(c0, c1) - 3 and abs(cols.max() - max(c0, c1)) < 4, (length, cols, c0, c1)
