"""The command line: examples list, headless render to PNG, bad input gives one line and exit 2."""

import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]


def frustum(*args):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


def test_examples_lists_every_course_example():
    out = frustum("examples")
    assert out.returncode == 0
    for key in ("1a", "1c", "1e", "1j", "1k", "3b", "5", "6", "6b", "colorcube"):
        assert f"example:{key} " in out.stdout


def test_render_example_to_png(tmp_path):
    png = tmp_path / "tri.png"
    out = frustum("render", "example:1a", "-o", str(png), "--size", "160x120")
    assert out.returncode == 0, out.stderr
    img = np.asarray(Image.open(png))
    assert img.shape == (120, 160, 3)
    reds = (img[:, :, 0] > 200) & (img[:, :, 1] < 80) & (img[:, :, 2] < 80)
    assert reds.any() and (img.sum(axis=2) > 0).mean() > 0.1


def test_render_a_saved_scene_and_a_mesh_file(tmp_path):
    import trimesh

    from renderer.examples import build_example
    from renderer.scene import save_scene

    save_scene(build_example("6"), tmp_path / "six.json")
    out = frustum("render", str(tmp_path / "six.json"), "-o", str(tmp_path / "six.png"), "--size", "64x64")
    assert out.returncode == 0, out.stderr
    trimesh.creation.torus(1, 0.3).export(tmp_path / "t.stl")
    out = frustum("render", str(tmp_path / "t.stl"), "-o", str(tmp_path / "t.png"), "--size", "64x64")
    assert out.returncode == 0, out.stderr
    assert (np.asarray(Image.open(tmp_path / "t.png")).sum(axis=2) > 0).mean() > 0.1


def test_bad_input_is_one_line_and_status_2(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "frustum-scene", "version": 1, "nodes": "x"}')
    for args in (["render", str(bad), "-o", str(tmp_path / "o.png")],
                 ["render", "example:99", "-o", str(tmp_path / "o.png")],
                 ["render", "example:1a", "-o", str(tmp_path / "missing" / "o.png")]):
        out = frustum(*args)
        assert out.returncode == 2
        assert out.stderr.count("\n") == 1 and out.stderr.startswith("frustum: ")
    out = frustum("render", "example:1a", "-o", "x.png", "--size", "big")
    assert out.returncode == 2 and "800x600" in out.stderr
