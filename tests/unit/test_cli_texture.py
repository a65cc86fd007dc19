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
        draw_calls, triangles = 1, 12

    def fake(scene, out, size, samples=0, overrides=None):
        calls.append({"scene": scene, "size": size, "samples": samples, "overrides": overrides})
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


def test_a_bad_texture_debug_value_is_one_line_naming_the_choices(tmp_path):
    out = frustum("render", "example:1a", "-o", str(tmp_path / "o.png"), "--texture-debug", "mip")
    assert out.returncode == 2 and out.stderr.count("\n") == 1
    assert out.stderr.startswith("frustum render: error: argument --texture-debug")
    assert "'mip'" in out.stderr and "levels" in out.stderr and "texel_ratio" in out.stderr
    assert not (tmp_path / "o.png").exists()
    with pytest.raises(ValueError, match="not one of off, levels, texel_ratio"):
        cli.render_overrides("mip")


def test_the_override_reaches_renderer_render(monkeypatch, tmp_path):
    """``render_to_file`` hands its overrides to ``Renderer.render`` (checked without a GL)."""
    import renderer.gl as rgl
    import renderer.offscreen as off

    seen = {}

    class _Ctx:
        def __init__(self, *a, **k):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *a):
            return False

        def read(self):
            import numpy as np

            return np.zeros((2, 2, 3), np.uint8)

    class _Renderer:
        def render(self, scene, view, proj, overrides=None):
            seen["overrides"] = overrides
            return "stats"

        def release(self):
            pass

    monkeypatch.setattr(off, "OffscreenContext", _Ctx)
    monkeypatch.setattr(rgl, "Renderer", _Renderer)
    monkeypatch.setattr(cli, "write_png", lambda img, out: None)
    from renderer.examples import build_example

    assert cli.render_to_file(build_example("1a"), tmp_path / "o.png", (2, 2), 0,
                              {"texture_debug": "levels"}) == "stats"
    assert seen["overrides"] == {"texture_debug": "levels"}
    cli.render_to_file(build_example("1a"), tmp_path / "o.png", (2, 2))
    assert seen["overrides"] is None  # no options: the renderer's defaults, as before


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
