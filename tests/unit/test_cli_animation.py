"""``frustum render --time T`` poses animation nodes; ``--frames N --fps F`` writes a sequence."""

import numpy as np
import pytest
from PIL import Image

from app.cli import main
from app.sequence import check_pattern, frame_paths
from renderer.scene import Geometry, Group, Keyframes, Scene, save_scene
from renderer.scene.keys import Key


def _png(path):
    return np.asarray(Image.open(path).convert("RGB")).astype(np.int16)


def _render(tmp_path, name, *args):
    out = tmp_path / name
    assert main(["render", "example:1a", "-o", str(out), "--size", "96x96", *args]) == 0
    return out


def test_time_twice_gives_the_same_png_and_other_times_differ(tmp_path):
    a = _render(tmp_path, "a.png", "--time", "1.25")
    b = _render(tmp_path, "b.png", "--time", "1.25")
    c = _render(tmp_path, "c.png", "--time", "2.5")
    assert a.read_bytes() == b.read_bytes()
    assert (np.abs(_png(a) - _png(c)).max(axis=2) > 60).mean() > 0.02


def test_frames_writes_n_files_each_the_image_of_its_time(tmp_path, capsys):
    pattern = str(tmp_path / "out_%04d.png")
    assert main(["render", "example:colorcube", "-o", pattern, "--size", "64x64",
                 "--frames", "4", "--fps", "2", "--time", "0.5"]) == 0
    files = sorted(tmp_path.glob("out_*.png"))
    assert [f.name for f in files] == [f"out_{i:04d}.png" for i in range(4)]
    err = capsys.readouterr().err
    assert "4/4 100%" in err  # the progress bar
    # frame 3 is the scene at 0.5 + 3 / 2 = 2 seconds
    still = tmp_path / "still.png"
    assert main(["render", "example:colorcube", "-o", str(still), "--size", "64x64", "--time", "2"]) == 0
    assert still.read_bytes() == files[3].read_bytes()
    assert files[0].read_bytes() != files[1].read_bytes()


def test_a_saved_keyframed_scene_renders_at_its_time(tmp_path):
    root = Group("Root")
    k = root.add_child(Keyframes("Mover", keys=[Key(0.0, (-0.2, 0, 0)), Key(1.0, (0.2, 0, 0))]))
    k.add_child(Geometry("cube", "cube", params={"size": 1.0}))
    s = Scene(root)
    # no camera: the view frames the scene at time 0 and stays put, so the motion shows
    s.settings.lighting = False
    f = tmp_path / "s.json"
    save_scene(s, f)
    imgs = {}
    for t in ("0", "1"):
        out = tmp_path / f"k{t}.png"
        assert main(["render", str(f), "-o", str(out), "--size", "80x80", "--time", t]) == 0
        imgs[t] = _png(out).sum(axis=2) > 0
    cols0, cols1 = np.flatnonzero(imgs["0"].any(axis=0)), np.flatnonzero(imgs["1"].any(axis=0))
    assert abs(cols0.mean() - 39.5) < 3  # framed at 0 s: in the middle ...
    assert cols1.mean() > cols0.mean() + 5  # ... and 0.4 to the right at 1 s


@pytest.mark.parametrize("args,message", [
    (["--frames", "3"], "-o needs one frame number field"),
    (["--frames", "0"], "--frames 0 must be from 1"),
    (["--frames", "many"], "--frames 'many' must be a whole number"),
    (["--frames", "2", "--fps", "0"], "--fps '0' must be above 0"),
    (["--frames", "2", "--fps", "inf"], "--fps 'inf' must be above 0"),
    (["--fps", "24"], "--fps is the frame rate of --frames N"),
])
def test_bad_sequence_options_are_one_line_errors(tmp_path, capsys, args, message):
    out = str(tmp_path / ("x%d.png" if args[0] == "--frames" and args[1] != "3" else "x.png"))
    try:
        code = main(["render", "example:1a", "-o", out, *args])
    except SystemExit as e:  # argparse's own refusals
        code = e.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err
    assert not list(tmp_path.iterdir())


def test_patterns():
    assert check_pattern("f_%03d.png") == "f_%03d.png"
    assert [p.name for p in frame_paths("a%d.png", 3)] == ["a0.png", "a1.png", "a2.png"]
    assert frame_paths("100%%_%02d.png", 1)[0].name == "100%_00.png"
    for bad in ("a.png", "a%d_%d.png", "a%s%d.png"):
        with pytest.raises(ValueError):
            check_pattern(bad)
