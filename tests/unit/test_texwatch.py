"""A texture's image file that appears (it was missing: the placeholder was shown) or changes on
disk is loaded again by ``ImageWatch.refresh``, which looks at most once a second and then makes
one ``os.stat`` per image path; unchanged files are never read again."""

import os

import numpy as np
from PIL import Image

from renderer.scene import Geometry, Group, Scene, Texture, load_scene, save_scene
from renderer.scene.texwatch import ImageWatch


def _png(path, color, size=(4, 4)):
    a = np.zeros((size[1], size[0], 3), np.uint8)
    a[:] = color
    Image.fromarray(a).save(path)
    st = os.stat(path)  # a new mtime even when the test is quicker than the clock's resolution
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 10_000_000))


def _colour(tex):
    px = tex.resolve().pixels
    return tuple(int(v) for v in px[0, 0, :3])


def _scene(tex):
    root = Group("Root")
    root.add_child(tex).add_child(Geometry("cube", "Cube"))
    return Scene(root)


def test_a_missing_image_that_appears_is_loaded(tmp_path):
    path = tmp_path / "wood.png"
    tex = Texture("wood", image=str(path))
    scene = _scene(tex)
    assert tex.error is not None  # the placeholder
    watch = ImageWatch()
    assert watch.refresh(scene, now=0.0) == []
    _png(path, (200, 100, 50))
    assert watch.refresh(scene, now=0.5) == []  # not yet: once a second
    v = tex.version
    assert watch.refresh(scene, now=1.0) == [tex]
    assert tex.error is None and _colour(tex) == (200, 100, 50)
    assert tex.version > v  # the renderer uploads it again


def test_a_changed_image_is_reloaded_and_an_unchanged_one_is_not(tmp_path):
    path = tmp_path / "wood.png"
    _png(path, (10, 20, 30))
    tex = Texture("wood", image=str(path))
    own = Texture("own", image=str(path))
    scene = _scene(tex)
    scene.root.add_child(Geometry("cube", "Cube 2")).texture = own
    watch = ImageWatch()
    assert _colour(tex) == (10, 20, 30)
    assert watch.refresh(scene, now=0.0) == []  # first look: what is there is what is shown
    stats = watch.stats
    assert stats == 1  # one stat for the one path both textures use
    for t in (1.0, 1.3, 2.0, 3.0):
        assert watch.refresh(scene, now=t) == []
    assert watch.stats == stats + 3  # one per second, nothing read
    data = tex.data
    _png(path, (90, 80, 70), size=(8, 8))
    assert set(watch.refresh(scene, now=4.0)) == {tex, own}
    assert _colour(tex) == _colour(own) == (90, 80, 70) and tex.error is None
    assert tex.data is not data and tex.resolve().pixels.shape[:2] == (8, 8)
    assert watch.refresh(scene, now=5.0) == [] and watch.reloads == 2


def test_a_scene_loaded_without_its_image_picks_it_up(tmp_path):
    path = tmp_path / "img" / "wood.png"
    path.parent.mkdir()
    _png(path, (1, 2, 3))
    save_scene(_scene(Texture("wood", image=str(path))), tmp_path / "s.json")
    os.unlink(path)
    warnings = []
    scene = load_scene(tmp_path / "s.json", warnings=warnings)
    tex = next(n for n in scene.root.walk() if isinstance(n, Texture))
    assert warnings and tex.error is not None
    watch = ImageWatch()
    assert watch.refresh(scene, now=10.0) == []
    _png(path, (7, 8, 9))
    assert watch.refresh(scene, now=11.0) == [tex]
    assert tex.error is None and _colour(tex) == (7, 8, 9)


def test_a_corrupt_rewrite_shows_the_placeholder_until_the_file_is_good_again(tmp_path):
    path = tmp_path / "wood.png"
    _png(path, (10, 20, 30))
    tex = Texture("wood", image=str(path))
    scene = _scene(tex)
    watch = ImageWatch()
    watch.refresh(scene, now=0.0)
    path.write_bytes(b"not a png")
    assert watch.refresh(scene, now=1.0) == [tex] and tex.error is not None
    assert watch.refresh(scene, now=2.0) == []  # still broken, not read again
    _png(path, (40, 50, 60))
    assert watch.refresh(scene, now=3.0) == [tex] and tex.error is None
    assert _colour(tex) == (40, 50, 60)


def test_embedded_and_builtin_images_are_not_watched(tmp_path):
    path = tmp_path / "wood.png"
    _png(path, (10, 20, 30))
    tex = Texture("wood", embed=True)
    tex.set_image(str(path))
    scene = _scene(tex)
    scene.root.add_child(Texture("builtin"))
    watch = ImageWatch()
    watch.refresh(scene, now=0.0)
    _png(path, (90, 80, 70))
    assert watch.refresh(scene, now=1.0) == [] and watch.stats == 0
    assert _colour(tex) == (10, 20, 30)
