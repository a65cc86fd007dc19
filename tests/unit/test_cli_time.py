"""``frustum render --time``: animated textures rendered some seconds in."""

import numpy as np

from app.cli import main
from renderer.scene import Geometry, Group, Scene, Texture, save_scene


def _png(path):
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(np.int16)


def test_time_moves_a_scrolling_texture_and_bad_times_are_refused(tmp_path, capsys):
    root = Group("root")
    root.add_child(Texture("t", image="builtin:checkerboard", scroll=(0.25, 0.0), env_mode="replace",
                           mag_filter="nearest")).add_child(Geometry("cube"))
    scene = Scene(root)
    scene.settings.lighting = False
    f = tmp_path / "s.json"
    save_scene(scene, f)
    assert main(["render", str(f), "-o", str(tmp_path / "a.png"), "--size", "96x96"]) == 0
    assert main(["render", str(f), "-o", str(tmp_path / "b.png"), "--size", "96x96", "--time", "0.3"]) == 0
    a, b = _png(tmp_path / "a.png"), _png(tmp_path / "b.png")
    assert (np.abs(a - b).max(axis=2) > 60).mean() > 0.02
    for bad in ("soon", "nan", "1e9"):
        capsys.readouterr()
        try:
            code = main(["render", str(f), "-o", str(tmp_path / "c.png"), "--time", bad])
        except SystemExit as exc:
            code = exc.code
        assert code == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) <= 2 and "--time" in err[-1]
