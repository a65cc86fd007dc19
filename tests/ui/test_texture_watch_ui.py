"""The viewport looks at its scene's texture image files once a second (``ImageWatch``): an
image that was missing when the scene loaded is drawn once the file is back, with no reload."""

import numpy as np
import pytest
from PIL import Image

from renderer.scene import Geometry, Group, Light, Scene, Texture
from renderer.scene.texwatch import ImageWatch

from .conftest import frame

pytestmark = pytest.mark.timeout(120)


def test_a_missing_image_shows_up_in_the_viewport_when_its_file_comes_back(win, tmp_path):
    path = tmp_path / "wood.png"
    root = Group("Root")
    root.add_child(Light("Light", position=(0.3, 0.5, 1.0, 0.0)))
    tex = root.add_child(Texture("wood", image=str(path), env_mode="replace"))
    tex.add_child(Geometry("cube", "Cube", params={"size": 1.5}))
    win.doc.set_scene(Scene(root), None)
    vp = win.viewport
    assert vp._watch_timer.isActive() and vp._watch_timer.interval() == 1000
    assert tex.error is not None
    frame(win)
    t = [100.0]
    vp.image_watch = ImageWatch(clock=lambda: t[0])  # (the timer's own looks use this clock too)
    vp._watch_files()  # first look: the file is missing
    a = np.zeros((8, 8, 3), np.uint8)
    a[:] = (0, 0, 255)
    Image.fromarray(a).save(path)
    t[0] += 1.0
    vp._watch_files()
    assert tex.error is None
    img = frame(win).astype(int)
    blue = (img[:, :, 2] > 200) & (img[:, :, 0] < 60) & (img[:, :, 1] < 60)
    assert blue.mean() > 0.02  # the cube wears the image now
