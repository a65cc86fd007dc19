"""``frustum render --texture-debug levels|texel_ratio`` writes the debug view's legend into the
image (bottom-left: the tint colour of each mip level 0 .. N, or the texels-per-pixel ramp with
its ratios); ``--no-legend`` leaves it out, and a plain render has none."""

import numpy as np
import pytest
from PIL import Image

import app.cli as cli
from renderer import imaging
from renderer.legend import BACKGROUND, TEXT, legend_layout, ramp_color

pytestmark = pytest.mark.timeout(300)
W, H = 320, 240


def _render(tmp_path, name, *extra):
    out = tmp_path / f"{name}.png"
    assert cli.main(["render", "example:mipmap", "-o", str(out), "--size", f"{W}x{H}", *extra]) == 0
    return np.asarray(Image.open(out).convert("RGB"))


def _levels_of_the_mipmap_example() -> int:
    img = imaging.builtin_image("checkerboard")
    return len(imaging.mipmap_chain(img.pixels, "box", exact=False))


def _centre(img, rect):
    x0, y0, x1, y1 = rect
    return tuple(int(v) for v in img[(y0 + y1 - 1) // 2, (x0 + x1 - 1) // 2])


@pytest.fixture(scope="module")
def images(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("legend")
    return {"levels": _render(tmp, "levels", "--texture-debug", "levels"),
            "bare": _render(tmp, "bare", "--texture-debug", "levels", "--no-legend"),
            "ratio": _render(tmp, "ratio", "--texture-debug", "texel_ratio"),
            "off": _render(tmp, "off")}


def test_levels_legend_shows_each_level_in_its_tint_colour(images):
    from renderer.gl.textures import tint_colors

    n = _levels_of_the_mipmap_example()
    assert n > 3
    lay = legend_layout(W, H, "levels", n)
    img = images["levels"]
    assert len(lay.swatches) == n  # level 0 .. N, N the highest level a texture has
    for (rect, colour), want in zip(lay.swatches, tint_colors(n), strict=True):
        assert colour == tuple(int(v) for v in want)
        assert _centre(img, rect) == colour
    x0, y0, x1, y1 = lay.box
    assert y1 <= H and x1 <= W
    box = img[y0:y1, x0:x1].reshape(-1, 3)
    assert (box == BACKGROUND).all(axis=1).mean() > 0.3  # the dark box behind it
    assert (box.min(axis=1) > 150).sum() > 20 and TEXT[0] > 150  # its text (light on dark)
    # no swatch for a level no texture has
    extra = tuple(int(v) for v in tint_colors(n + 1)[-1])
    assert not (box == extra).all(axis=1).any()


def test_no_legend_leaves_the_render_alone(images):
    n = _levels_of_the_mipmap_example()
    x0, y0, x1, y1 = legend_layout(W, H, "levels", n).box
    with_, bare = images["levels"].astype(int), images["bare"].astype(int)
    outside = np.ones((H, W), bool)
    outside[y0:y1, x0:x1] = False
    assert np.array_equal(with_[outside], bare[outside])
    assert np.abs(with_[y0:y1, x0:x1] - bare[y0:y1, x0:x1]).max() > 100
    assert not (bare[y0:y1, x0:x1].reshape(-1, 3) == BACKGROUND).all(axis=1).mean() > 0.3


def test_a_plain_render_has_no_legend(images):
    n = _levels_of_the_mipmap_example()
    lay = legend_layout(W, H, "levels", n)
    x0, y0, x1, y1 = lay.box
    img = images["off"]
    assert (img[y0:y1, x0:x1].reshape(-1, 3) == BACKGROUND).all(axis=1).mean() < 0.05
    assert [_centre(img, r) for r, _c in lay.swatches] != [c for _r, c in lay.swatches]


def test_texel_ratio_legend_is_the_shaders_ramp_with_its_ratios(images):
    # the shader's colours (texture.frag, TEX_DEBUG == 2): blue at 1/8, green at 1, red at 8
    assert ramp_color(0.125) == (26, 51, 255) == ramp_color(0.01)
    assert ramp_color(1.0) == (0, 204, 0)
    assert ramp_color(8.0) == (255, 26, 0) == ramp_color(100.0)
    lay = legend_layout(W, H, "texel_ratio", 0)
    texts = [t for _x, _y, t in lay.labels]
    assert texts[0] == "1/8" and "1" in texts and texts[-2] == "8"
    img = images["ratio"]
    for rect, colour in lay.swatches:
        got = np.array(_centre(img, rect))
        assert np.abs(got - colour).max() <= 8, (rect, colour, got)
    x0, y0, x1, y1 = lay.ramp
    row = img[(y0 + y1) // 2, x0:x1].astype(int)
    assert row[0, 2] > 200 and row[-1, 0] > 200 and row[len(row) // 2, 1] > 150  # blue..green..red


def test_no_legend_reaches_render_to_file(monkeypatch, tmp_path):
    seen = []

    class _Stats:
        draw_calls, triangles, warnings = 1, 12, ()

    monkeypatch.setattr(cli, "render_to_file", lambda *a, legend=True, **k: seen.append(legend) or _Stats())
    out = str(tmp_path / "o.png")
    assert cli.main(["render", "example:1a", "-o", out, "--texture-debug", "levels"]) == 0
    assert cli.main(["render", "example:1a", "-o", out, "--texture-debug", "levels", "--no-legend"]) == 0
    assert seen == [True, False]
