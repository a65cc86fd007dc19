"""``frustum render --texture-debug`` reaches the renderer as the ``texture_debug`` override; a
bad value is one usage line; a broken texture image renders with one warning line."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

import app.cli as cli

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.timeout(300)


def frustum(*args):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


@pytest.fixture
def captured(monkeypatch):
    """``render_to_file`` replaced by a recorder (no GL): what the CLI asked to render."""
    calls = []

    class _Stats:
        draw_calls, triangles, warnings = 1, 12, ()

    def fake(scene, out, size, samples=0, overrides=None, time=0.0, legend=True, compare=False):
        calls.append({"scene": scene, "size": size, "samples": samples, "overrides": overrides,
                      "legend": legend, "compare": compare})
        return _Stats()

    monkeypatch.setattr(cli, "render_to_file", fake)
    return calls


@pytest.mark.parametrize("value, overrides", [
    (None, {}), ("off", {}), ("levels", {"texture_debug": "levels"}),
    ("texel_ratio", {"texture_debug": "texel_ratio"}),
])
def test_texture_debug_is_passed_as_the_override(value, overrides, captured, tmp_path, capsys):
    args = ["render", "example:1a", "-o", str(tmp_path / "o.png"), "--size", "32x24"]
    if value is not None:
        args += ["--texture-debug", value]
    assert cli.main(args) == 0
    assert captured[-1]["overrides"] == overrides and captured[-1]["size"] == (32, 24)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("args, overrides, compare", [
    ((), {}, False),
    (("--hidden-surface", "zbuffer"), {}, False),
    (("--hidden-surface", "depth-sort"), {"hidden_surface": "depth_sort"}, False),
    (("--hidden-surface", "bsp", "--depth-view", "linear"), {"hidden_surface": "bsp", "depth_view": "linear"},
     False),
    (("--hidden-surface", "compare"), {}, True),
    (("--depth-view", "raw"), {"depth_view": "raw"}, False),
])
def test_hidden_surface_and_depth_view_are_passed_on(args, overrides, compare, captured, tmp_path):
    assert cli.main(["render", "example:cyclic-overlap", "-o", str(tmp_path / "o.png"), *args]) == 0
    assert captured[-1]["overrides"] == overrides and captured[-1]["compare"] is compare


def test_a_bad_hidden_surface_is_one_line_naming_the_choices(tmp_path):
    out = frustum("render", "example:1a", "-o", str(tmp_path / "o.png"), "--hidden-surface", "raytrace")
    assert out.returncode == 2 and out.stderr.count("\n") == 1
    assert "'raytrace'" in out.stderr and "depth-sort" in out.stderr and "bsp" in out.stderr


def test_examples_name_the_hidden_surface_figures(tmp_path):
    out = frustum("examples")
    lines = {ln.split()[0]: ln for ln in out.stdout.splitlines()}
    assert "figure 2.12" in lines["example:cyclic-overlap"]
    assert "figure 2.11" in lines["example:zbuffer"]


def test_a_bad_texture_debug_value_is_one_line_naming_the_choices(tmp_path):
    out = frustum("render", "example:1a", "-o", str(tmp_path / "o.png"), "--texture-debug", "mip")
    assert out.returncode == 2 and out.stderr.count("\n") == 1
    assert out.stderr.startswith("frustum render: error: argument --texture-debug")
    assert "'mip'" in out.stderr and "levels" in out.stderr and "texel_ratio" in out.stderr
    assert not (tmp_path / "o.png").exists()
    with pytest.raises(ValueError, match="not one of off, levels, texel_ratio"):
        cli.render_overrides("mip")


def test_the_override_reaches_the_renderer(tmp_path):
    """The real renderer, headless: example 7 with --texture-debug levels and texel_ratio
    differs from its plain rendering, and off is the plain rendering."""
    import numpy as np
    from PIL import Image

    from renderer.examples import build_example

    imgs = {}
    for mode in ("off", "levels", "texel_ratio"):
        out = tmp_path / f"{mode}.png"
        stats = cli.render_to_file(build_example("7"), out, (120, 90), 0, cli.render_overrides(mode))
        assert stats.gl_errors == []
        imgs[mode] = np.asarray(Image.open(out).convert("RGB")).astype(np.int16)
    for mode in ("levels", "texel_ratio"):
        assert (np.abs(imgs[mode] - imgs["off"]).max(axis=2) > 40).mean() > 0.02, mode


def test_a_missing_texture_image_renders_with_one_warning_line(tmp_path, captured, capsys):
    doc = {"format": "frustum-scene", "version": 2, "root": "r", "nodes": [
        {"id": "r", "kind": "group", "name": "Root", "children": ["t"]},
        {"id": "t", "kind": "texture", "name": "Bricks", "image": "gone.png", "children": ["g"]},
        {"id": "g", "kind": "geometry", "primitive": "cube"}]}
    (tmp_path / "s.json").write_text(json.dumps(doc))
    assert cli.main(["render", str(tmp_path / "s.json"), "-o", str(tmp_path / "o.png")]) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("frustum: warning: ")
    assert "(Bricks) texture" in err and "gone.png" in err and "does not exist" in err
    assert captured[-1]["scene"].find("t").error
