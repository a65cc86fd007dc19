"""``frustum render --normals / --recompute-normals``: the normals' lines over the image, and
every geometry's normals recomputed before it is drawn."""

import numpy as np

from app.cli import main
from renderer.normals_overlay import COLORS
from renderer.scene import Geometry, Group, Light, Scene, save_scene


def _png(path):
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(np.int16)


def _magenta(img):
    tip = np.array(COLORS["face"][:3]) * 255
    return (np.abs(img - tip).max(axis=2) < 40).sum()


def _scene_file(tmp_path):
    root = Group("root")
    root.add_child(Light("sun", position=(1, 1, 1, 0)))
    root.add_child(Geometry("torus"))
    f = tmp_path / "s.json"
    save_scene(Scene(root), f)
    return f


def test_normals_lines_and_recomputed_normals_change_the_image(tmp_path, capsys):
    f = _scene_file(tmp_path)
    out = {k: tmp_path / f"{k}.png" for k in ("plain", "lines", "flat")}
    assert main(["render", str(f), "-o", str(out["plain"]), "--size", "120x90"]) == 0
    assert main(["render", str(f), "-o", str(out["lines"]), "--size", "120x90", "--normals", "face"]) == 0
    assert main(["render", str(f), "-o", str(out["flat"]), "--size", "120x90",
                 "--recompute-normals", "face"]) == 0
    plain, lines, flat = (_png(out[k]) for k in ("plain", "lines", "flat"))
    assert _magenta(plain) == 0 and _magenta(lines) > 50
    assert (np.abs(flat - plain).max(axis=2) > 8).mean() > 0.01  # facets instead of smooth


def test_a_bad_normals_length_is_one_line_and_exit_2(tmp_path, capsys):
    f = _scene_file(tmp_path)
    code = main(["render", str(f), "-o", str(tmp_path / "x.png"), "--normals", "vertex",
                 "--normals-length", "3"])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--normals-length" in err[0]
    assert not (tmp_path / "x.png").exists()


def test_the_lines_follow_the_pose_at_time(tmp_path):
    """``--time 1 --normals`` draws the normals of the geometry where it is at 1 s (they were
    drawn at its time-0 pose; found in review): the torus moves right out of the left half."""
    from renderer.scene import Camera, Keyframes
    from renderer.scene.keys import Key

    root = Group("root")
    root.add_child(Light("sun", position=(1, 1, 1, 0)))
    cam = root.add_child(Camera("cam", eye=(0, 0, 12), far=50.0))
    k = root.add_child(Keyframes("mover", keys=[Key(0.0, (-3, 0, 0)), Key(1.0, (3, 0, 0))]))
    k.add_child(Geometry("torus"))
    scene = Scene(root)
    scene.active_camera = cam
    f = tmp_path / "moving.json"
    save_scene(scene, f)
    out = tmp_path / "t1.png"
    assert main(["render", str(f), "-o", str(out), "--size", "160x120", "--time", "1",
                 "--normals", "face"]) == 0
    img = _png(out)
    assert _magenta(img[:, 80:]) > 5 and _magenta(img[:, :70]) == 0
