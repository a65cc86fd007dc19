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
