"""View > Hidden surfaces and View > Depth buffer, in the viewport (the course's 2.6)."""

import numpy as np

from renderer.examples_hsr import RED


def _colour_share(img, rgb, tol=40):
    return (np.abs(img.astype(np.int16) - np.array(rgb)).max(axis=2) < tol).mean()


def test_depth_sort_and_compare_views_of_the_cyclic_overlap(qtbot, win, grab, tmp_path):
    win.open_example("cyclic-overlap")
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None)
    zbuf = grab(win)
    win.actions["hidden_surface_depth_sort"].trigger()
    assert win.viewport.overrides["hidden_surface"] == "depth_sort"
    painted = grab(win)
    # the depth sort paints one of the three crossings wrong (figure 2.12, right)
    assert (np.abs(painted.astype(np.int16) - zbuf).max(axis=2) > 60).mean() > 0.001
    assert win.viewport.last_stats.gl_errors == []
    win.actions["hidden_surface_compare"].trigger()
    both = grab(win)
    labels = [lab for lab in win.viewport.pane_titles.labels if lab.isVisible()]
    assert [lab.text() for lab in labels] == ["z-buffer", "depth sort", "BSP order"]
    w = both.shape[1]
    for k in range(3):  # every pane shows the three polygons
        pane = both[:, k * w // 3:(k + 1) * w // 3]
        assert _colour_share(pane, [int(255 * c) for c in RED[:3]]) > 0.005
    # a click in a pane picks in that pane's own view: a red pixel of pane 3 is polygon A
    ys, xs = np.nonzero(np.abs(both[:, 2 * w // 3:].astype(np.int16) - [230, 38, 25]).max(axis=2) < 40)
    k = len(ys) // 2
    dpr = win.viewport.devicePixelRatioF()
    hit = win.viewport.pick_at((2 * w // 3 + xs[k]) / dpr, ys[k] / dpr)
    assert hit is not None and hit.node.name == "Polygon A"
    win.actions["hidden_surface_zbuffer"].trigger()
    assert "hidden_surface" not in win.viewport.overrides
    assert not any(lab.isVisible() for lab in win.viewport.pane_titles.labels)
    again = grab(win)
    assert (np.abs(again.astype(np.int16) - zbuf).max(axis=2) > 2).mean() < 0.001


def test_depth_buffer_view_shows_near_dark_and_far_light(qtbot, win, grab):
    win.open_example("zbuffer")
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None)
    win.actions["depth_view_linear"].trigger()
    img = grab(win).astype(np.int16)
    assert (np.abs(img[..., 0] - img[..., 2]) <= 1).all()  # grey
    h = img.shape[0]
    # the floor recedes upward in the picture: its lower rows are nearer, so darker
    assert img[int(0.9 * h), :, 0].mean() < img[int(0.55 * h), :, 0].mean()
    win.actions["depth_view_raw"].trigger()
    raw = grab(win).astype(np.int16)
    assert raw[..., 0].mean() > img[..., 0].mean()  # perspective depth crowds towards 1
    win.actions["depth_view_off"].trigger()
    colour = grab(win).astype(np.int16)
    assert (np.abs(colour[..., 0] - colour[..., 2]) > 20).mean() > 0.05


def test_a_screenshot_of_translucent_objects_is_what_the_window_shows(qtbot, win, tmp_path):
    """Saved screenshots of blended pixels came out see-through and washed out: Qt took the
    framebuffer's alpha as premultiplied and divided by it."""
    from PIL import Image

    from app.cli import render_to_file
    from renderer.examples import build_example

    win.open_example("blend")
    qtbot.waitUntil(lambda: win.viewport.last_stats is not None)
    shot = tmp_path / "shot.png"
    assert win.viewport.screenshot(320, 240).save(str(shot))
    got = np.asarray(Image.open(shot).convert("RGBA")).astype(np.int16)
    assert (got[..., 3] == 255).all()
    render_to_file(build_example("blend"), tmp_path / "cli.png", (320, 240))
    want = np.asarray(Image.open(tmp_path / "cli.png").convert("RGB")).astype(np.int16)
    assert (np.abs(got[..., :3] - want).max(axis=2) > 8).mean() < 0.01


def test_a_screenshot_of_the_compare_view_has_the_three_panes(qtbot, win):
    """Save screenshot while comparing raised "hidden_surface must be one of ..."."""
    win.open_example("cyclic-overlap")
    win.actions["hidden_surface_compare"].trigger()
    img = win.viewport.screenshot(600, 200)
    assert (img.width(), img.height()) == (600, 200)
    px = np.frombuffer(img.constBits(), np.uint8).reshape(200, img.bytesPerLine())[:, :600 * 3]
    px = px.reshape(200, 600, 3).astype(np.int16)
    for k in range(3):  # (each pane shows the whole 3:1 view, letterboxed: the bars are small)
        assert _colour_share(px[:, 200 * k:200 * (k + 1)], [int(255 * c) for c in RED[:3]]) > 0.001


def test_the_compare_view_follows_the_culling_toggle(qtbot, win, grab):
    win.open_example("6")
    vp = win.viewport
    vp.camera.look_from(np.array([0.0, 0.0, 3.0]), np.array([-30.0, 0.0, 3.0]))  # away from most
    vp.look_through = None
    win.actions["hidden_surface_compare"].trigger()
    grab(win)
    assert vp.last_stats.culled_geometry > 0
    win.actions["culling"].trigger()  # off
    grab(win)
    assert vp.last_stats.culled_geometry == 0
