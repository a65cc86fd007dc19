"""Issue 11 (and the CLI side of 8 and 12): bad output targets, bad --samples, unknown commands
without a display and unreadable meshes each give one line on stderr and exit status 2."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.timeout(300)


def frustum(*args, env=None):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120, env=env)


def one_line_status_2(out, *words):
    assert out.returncode == 2, (out.returncode, out.stderr)
    assert "Traceback" not in out.stderr
    assert out.stderr.count("\n") == 1 and out.stderr.endswith("\n"), out.stderr
    for w in words:
        assert w in out.stderr, out.stderr
    return out.stderr


@pytest.mark.parametrize("target, words", [
    ("{tmp}", "is a folder"),
    ("{tmp}/", "is a folder"),
    ("", "output file name is empty"),
    ("/dev/full", "is a device, not a regular file"),
    ("/proc/version", "cannot write '/proc/version'"),
    ("{tmp}/missing/o.png", "does not exist"),
])
def test_bad_output_targets(tmp_path, target, words):
    out = frustum("render", "example:6", "-o", target.format(tmp=tmp_path), "--size", "32x32")
    one_line_status_2(out, "frustum: ", words)


def test_fifo_output_is_refused_without_blocking(tmp_path):
    os.mkfifo(tmp_path / "o.png")
    one_line_status_2(frustum("render", "example:6", "-o", str(tmp_path / "o.png")),
                      "is a FIFO, not a regular file")


def test_png_is_written_through_a_temporary_file(tmp_path):
    png = tmp_path / "o.png"
    png.write_bytes(b"old")
    out = frustum("render", "example:1a", "-o", str(png), "--size", "32x24")
    assert out.returncode == 0, out.stderr
    assert png.read_bytes().startswith(b"\x89PNG")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.png"]  # no temporary left behind


@pytest.mark.parametrize("samples", ["-1", "64", "1000000", "four"])
def test_samples_out_of_range_are_refused(tmp_path, samples):
    out = frustum("render", "example:6", "-o", str(tmp_path / "o.png"), f"--samples={samples}")
    one_line_status_2(out, "--samples", "0 to 16")


def test_samples_above_the_gl_maximum_are_clamped_with_a_note(tmp_path):
    out = frustum("render", "example:6", "-o", str(tmp_path / "o.png"), "--size", "32x32",
                  "--samples", "16")
    assert out.returncode == 0, out.stderr
    assert "framebuffer incomplete" not in out.stderr
    if out.stderr:
        assert "lowered to" in out.stderr and out.stderr.count("\n") == 1


def _no_display():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    return env


def test_unknown_command_without_a_display_is_one_line():
    out = frustum("nosuchcommand", env=_no_display())
    one_line_status_2(out, "unknown command or file 'nosuchcommand'")


def test_gui_without_a_display_says_so():
    out = frustum("example:6", env=_no_display())
    one_line_status_2(out, "no display")


def test_usage_errors_are_one_line():
    one_line_status_2(frustum("--no-such-option"), "unrecognized arguments")
    one_line_status_2(frustum("render"), "required")


def test_unreadable_meshes_are_one_line(tmp_path):
    os.mkfifo(tmp_path / "pipe.obj")
    one_line_status_2(frustum("render", str(tmp_path / "pipe.obj"), "-o", str(tmp_path / "o.png")),
                      "is a FIFO, not a regular file")
    (tmp_path / "m.obj").write_text("mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    os.mkfifo(tmp_path / "pipe.mtl")
    one_line_status_2(frustum("render", str(tmp_path / "m.obj"), "-o", str(tmp_path / "o.png")),
                      "material file 'pipe.mtl' is a FIFO")
    (tmp_path / "d.stl").mkdir()
    one_line_status_2(frustum("render", str(tmp_path / "d.stl"), "-o", str(tmp_path / "o.png")),
                      "is a folder")


def test_a_device_or_fifo_named_as_the_scene_is_refused(tmp_path):
    one_line_status_2(frustum("render", "/dev/zero", "-o", str(tmp_path / "o.png")), "is a device")
    os.mkfifo(tmp_path / "s.json")
    one_line_status_2(frustum("render", str(tmp_path / "s.json"), "-o", str(tmp_path / "o.png")),
                      "is a FIFO, not a regular file")


def _far_scene(tmp_path, with_camera):
    import json

    kids = ["g", "c"] if with_camera else ["g"]
    nodes = [{"id": "r", "kind": "group", "children": ["a"]},
             {"id": "a", "kind": "transform", "translation": [1e308, 0, 0], "children": ["b"]},
             {"id": "b", "kind": "transform", "translation": [1e308, 0, 0], "children": kids},
             {"id": "g", "kind": "geometry", "primitive": "cube"}]
    if with_camera:
        nodes.append({"id": "c", "kind": "camera", "name": "Far cam"})
    p = tmp_path / "far.json"
    p.write_text(json.dumps({"format": "frustum-scene", "version": 1, "root": "r", "nodes": nodes,
                             "active_camera": "c" if with_camera else None}))
    return p


def test_a_scene_beyond_double_precision_renders_or_is_one_line(tmp_path):
    # found following numpy overflow warnings in the undo soak: a translation of 1e308 (a valid
    # number) under another made the framing camera infinite: warnings on stderr, then a look_at error
    out = frustum("render", str(_far_scene(tmp_path, False)), "-o", str(tmp_path / "o.png"),
                  "--size", "32x24")
    assert out.returncode == 0 and out.stderr == "", out.stderr
    out = frustum("render", str(_far_scene(tmp_path, True)), "-o", str(tmp_path / "o2.png"),
                  "--size", "32x24")
    one_line_status_2(out, "frustum: camera 'Far cam'", "not a finite")
    assert not (tmp_path / "o2.png").exists()
