"""Ray picking through the scene's instances, and deep copies with fresh ids."""

import numpy as np

from renderer import math as fm
from renderer.scene import Geometry, Group, Scene, Transform, dumps
from renderer.scene.copy import clone
from renderer.spatial import pick, ray_from_pixel


def test_ray_from_pixel_goes_through_the_centre():
    view = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(60, 1, 1, 10)
    o, d = ray_from_pixel(view, proj, 49.5, 49.5, 100, 100)
    assert np.allclose(d, (0, 0, -1), atol=1e-9) and np.isclose(o[2], 4)


def test_pick_nearest_instance_and_path():
    root = Group("root")
    ball = Geometry("sphere", "ball", params={"radius": 1})
    near = root.add_child(Transform(translation=(0, 0, 2), name="near"))
    near.add_child(ball)
    far = root.add_child(Transform(translation=(0, 0, -2), name="far"))
    far.add_child(ball)  # shared
    side = root.add_child(Transform(translation=(3, 0, 0))).add_child(Geometry("cube", "box"))
    scene = Scene(root)
    hit = pick(scene, (0, 0, 10), (0, 0, -1))
    assert hit.node is ball and hit.path[1] is near
    assert np.isclose(hit.distance, 7, atol=0.05) and np.isclose(hit.point[2], 3, atol=0.05)
    near.visible = False
    hit = pick(scene, (0, 0, 10), (0, 0, -1))
    assert hit.path[1] is far
    assert pick(scene, (3, 0, 10), (0, 0, -1)).node is side
    assert pick(scene, (10, 10, 10), (0, 0, -1)) is None


def test_clone_has_new_ids_and_keeps_inner_sharing():
    root = Group("root")
    car = root.add_child(Group("car"))
    wheel = Geometry("cylinder", "wheel")
    wheel.get_material().diffuse = (0.1, 0.2, 0.3, 1)
    for x in (-1, 1):
        car.add_child(Transform(translation=(x, 0, 0))).add_child(wheel)
    car.add_child(Transform(fm.rotate(30, 0, 1, 0), name="raw"))
    Scene(root)
    copy = clone(car)
    ids = {n.id for n in car.walk()}
    assert not ids & {n.id for n in copy.walk()}
    wheels = [t.children[0] for t in copy.children if t.children]
    assert wheels[0] is wheels[1] and wheels[0] is not wheel  # shared inside the copy
    assert wheels[0].material.diffuse == (0.1, 0.2, 0.3, 1)
    assert np.allclose(copy.children[2].matrix, fm.rotate(30, 0, 1, 0))
    root.add_child(copy)
    assert dumps(root.scene)  # the copy lives in the scene like any node
