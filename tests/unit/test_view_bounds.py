"""drawn_bounds lives in renderer.view (Qt-free), so it is tested without Qt."""

import ast
import pathlib

import numpy as np

from renderer.scene import Geometry, Group, Scene, Transform
from renderer.view import drawn_bounds


def test_drawn_bounds_is_in_the_renderer_and_leaves_hidden_nodes_out():
    root = Group("root")
    t1 = root.add_child(Transform(translation=(3, 0, 0)))
    t1.add_child(Geometry("cube"))
    t2 = root.add_child(Transform(translation=(-30, 0, 0)))
    t2.add_child(Geometry("cube"))
    t2.visible = False
    scene = Scene(root)
    lo, hi = drawn_bounds(scene)
    assert lo[0] > 1.0 and hi[0] < 5.0  # the hidden cube at x = -30 is not in it
    assert drawn_bounds(scene, [(root.id, t2.id)]) is None
    assert np.allclose(drawn_bounds(scene, [(root.id, t1.id)]), [lo, hi])


def test_the_camera_defines_no_bounds_of_its_own():
    src = pathlib.Path(__file__).parents[2] / "renderer" / "camera.py"
    defs = {n.name for n in ast.walk(ast.parse(src.read_text())) if isinstance(n, ast.FunctionDef)}
    assert "drawn_bounds" not in defs


def test_mip_level_count_is_the_most_levels_of_a_drawn_texture(tmp_path):
    """The mip-level legend's count: 64x64 has levels 0..6, 1024x1024 0..10; a texture that is
    not mipmapped, hidden or disabled does not add levels."""
    from PIL import Image as PILImage

    from renderer.scene import Texture
    from renderer.view import mip_level_count

    big = tmp_path / "big.png"
    PILImage.new("RGB", (1024, 1024), (10, 20, 30)).save(big)
    root = Group("root")
    scene = Scene(root)
    assert mip_level_count(scene) == 0
    plain = root.add_child(Texture("plain", image="builtin:checkerboard", min_filter="linear"))
    root.add_child(Geometry("cube"))
    assert mip_level_count(scene) == 1
    plain.min_filter = "linear_mipmap_linear"
    assert mip_level_count(scene) == 7  # 64x64
    hidden = root.add_child(Group("hidden"))
    tex = hidden.add_child(Texture("big", image=str(big), min_filter="nearest_mipmap_nearest"))
    hidden.add_child(Geometry("cube"))
    assert mip_level_count(scene) == 11  # 1024x1024
    assert mip_level_count(scene, max_size=256) == 9  # cut to GL_MAX_TEXTURE_SIZE first
    hidden.visible = False
    assert mip_level_count(scene) == 7
    hidden.visible = True
    tex.enabled = False
    assert mip_level_count(scene) == 7
    own = root.add_child(Geometry("cube"))
    own.texture = Texture("own", image=str(big), min_filter="linear_mipmap_nearest")
    assert mip_level_count(scene) == 11
