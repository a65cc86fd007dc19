"""Selecting in the window outlines the selection: pixels change only along the selected
sphere's silhouette and on its bounding box, never inside it (the old wireframe highlight drew
lines all over the model)."""

import numpy as np
from PySide6.QtCore import Qt
from scipy.spatial import ConvexHull

from renderer import math as fm


def _node(win, prefix):
    return next(n for n in win.doc.scene.nodes if n.name.startswith(prefix))


def _select_in_tree(qtbot, win, node):
    idx = win.tree.index_of_path(tuple(n.id for n in win.doc.scene.paths(node)[0]))
    view = win.tree.view
    view.scrollTo(idx)
    qtbot.mouseClick(view.viewport(), Qt.LeftButton, pos=view.visualRect(idx).center())


def _to_pixels(m, pts, w, h):
    ndc = fm.transform_points(m, pts)
    return np.stack([(ndc[:, 0] + 1) / 2 * w, (1 - ndc[:, 1]) / 2 * h], axis=1)


def _inside_convex(poly, w, h):
    """Pixels whose centres lie inside the convex polygon ``poly`` (counter-clockwise in x, y)."""
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    inside = np.ones((h, w), dtype=bool)
    for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True):
        cross = (b[0] - a[0]) * (ys - a[1]) - (b[1] - a[1]) * (xs - a[0])
        inside &= cross >= 0
    return inside


def _near_segments(segments, w, h, dist):
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    near = np.zeros((h, w), dtype=bool)
    for a, b in segments:
        d = b - a
        t = np.clip(((xs - a[0]) * d[0] + (ys - a[1]) * d[1]) / max(float(d @ d), 1e-9), 0, 1)
        near |= np.hypot(xs - a[0] - t * d[0], ys - a[1] - t * d[1]) <= dist
    return near


def _grow(mask, r):
    out = mask.copy()
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            out |= np.roll(np.roll(mask, dy, 0), dx, 1)
    return out


def _highlight(img):  # the outline's colour (1, 0.55, 0)
    return (img[:, :, 0] > 245) & (np.abs(img[:, :, 1].astype(int) - 140) < 6) & (img[:, :, 2] < 10)


def test_the_viewport_framebuffer_has_a_stencil_buffer(win):
    from OpenGL import GL

    vp = win.viewport
    vp.makeCurrent()
    try:
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, vp.defaultFramebufferObject())
        bits = GL.glGetFramebufferAttachmentParameteriv(
            GL.GL_FRAMEBUFFER, GL.GL_STENCIL_ATTACHMENT, GL.GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE
        )
    finally:
        vp.doneCurrent()
    assert int(bits) >= 8  # the outline's mask is marked in it


def test_selecting_a_sphere_outlines_it_and_leaves_its_inside_alone(qtbot, win, grab):
    vp = win.viewport
    scene = win.doc.scene
    blue = _node(win, "Primitive(SPHERE, 2.5, 20)")
    before = grab(win)
    _select_in_tree(qtbot, win, blue)
    assert win.selection.current[-1] == blue.id
    after = grab(win)
    assert vp.last_stats.gl_errors == []
    h, w = before.shape[:2]
    assert (w, h) == (vp.width(), vp.height())
    view, proj = vp.view_projection()
    # the tessellated sphere is convex: its silhouette is the hull of its projected vertices
    px = _to_pixels(proj @ view, fm.transform_points(scene.world_matrix(blue), blue.mesh.positions), w, h)
    hull = px[ConvexHull(px).vertices]
    inside = _inside_convex(hull[::-1], w, h)
    if not inside.any():  # the hull's orientation: y points down in pixels
        inside = _inside_convex(hull, w, h)
    assert inside.sum() > 5000
    lo, hi = scene.bounds(blue)
    corners = np.array([(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    c = _to_pixels(proj @ view, corners, w, h)
    edges = [(0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7)]
    box = _near_segments([(c[a], c[b]) for a, b in edges], w, h, 2.0)
    changed = np.any(after != before, axis=2)
    hl = _highlight(after)
    # inside the sphere only the box's lines may change pixels (an edge of the box can pass
    # in front of the sphere); the wireframe highlight drew lines all over it
    interior = ~_grow(~inside, 2) & ~box
    assert interior.sum() > 0.8 * inside.sum()
    assert not changed[interior].any(), f"{changed[interior].sum()} pixels inside the sphere changed"
    silhouette = _grow(inside, 4) & ~interior
    stray = changed & ~silhouette & ~box
    assert not stray.any(), f"{stray.sum()} pixels changed away from the silhouette and the box"
    assert hl[changed].all()  # every change is the highlight colour
    ring = _grow(inside, 2) & ~_grow(inside, 1)  # 2 pixels out from the silhouette
    assert hl[ring].mean() > 0.8, hl[ring].mean()
    assert hl[box & ~_grow(inside, 6)].sum() > 300  # the box's lines away from the sphere
    # deselecting gives the first picture back exactly
    win.selection.clear()
    assert np.array_equal(grab(win), before)
