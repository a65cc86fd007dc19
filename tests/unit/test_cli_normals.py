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
