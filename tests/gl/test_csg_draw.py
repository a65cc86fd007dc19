"""CSG nodes as the renderer draws them: only the result (the operands are hidden), a drilled
hole shows the background through it, moving the drill moves the hole, and a refused node draws
nothing and breaks nothing."""

import numpy as np

from renderer.examples import build_example
from renderer.geometry import MeshData, build
from renderer.scene import CSG, Camera, Geometry, Group, Light, Scene, Transform

BG = np.array([0, 0, 0])


def _drilled(drill_at=(0.0, 0.0)):
    """A 2x2x2 box minus a cylinder of radius 0.4 along z, seen head-on in a 4x4 ortho view."""
    root = Group("Root")
    scene = Scene(root)
    cam = root.add_child(Camera("Camera", projection="orthographic", left=-2, right=2, bottom=-2, top=2,
                                near=0.1, far=20, eye=(0, 0, 5)))
    scene.active_camera = cam
    root.add_child(Light("Light", position=(0.0, 0.0, 1.0, 0.0)))
    csg = root.add_child(CSG("difference", "Drilled"))
    csg.add_child(Geometry("cube", "Block", params={"size": 2.0}))
    drill = csg.add_child(Transform(translation=(*drill_at, -2.0), name="drill place"))
    drill.add_child(Geometry("cylinder", "Drill", params={"radius": 0.4, "height": 4.0, "slices": 32}))
    return scene, csg, drill


def _px(img, x, y):
    """The pixel at world (x, y) of the 4x4 view."""
    h = img.shape[0]
    return img[int((2 - y) / 4 * h), int((x + 2) / 4 * h)]


def test_the_hole_shows_the_background_and_only_the_result_is_drawn(draw):
    scene, csg, _ = _drilled()
    img = draw(scene)
    assert draw.stats.draw_calls == 1  # the result alone: the block and the drill are not drawn
    assert draw.stats.triangles == csg.mesh.triangle_count
    assert (_px(img, 0, 0) == BG).all()  # through the hole
    assert _px(img, 0.7, 0.7).sum() > 150  # the lit front face of the block
    assert (_px(img, 1.5, 0) == BG).all()  # beside the block


def test_moving_the_drill_moves_the_hole(draw):
    scene, csg, drill = _drilled()
    draw(scene)
    drill.translation = (0.5, 0.5, -2.0)
    img = draw(scene)
    assert _px(img, 0, 0).sum() > 150  # the old hole is solid now
    assert (_px(img, 0.5, 0.5) == BG).all()  # the new one is open


def test_a_refused_csg_draws_nothing_without_gl_errors(draw):
    cube = build("cube", size=2.0)
    open_box = MeshData(cube.positions, cube.indices[:-2], normals=cube.normals, name="open box")
    root = Group("Root")
    scene = Scene(root)
    scene.active_camera = root.add_child(Camera("Camera", eye=(2, 3, 5)))
    root.add_child(Light("Light"))
    plain = root.add_child(Geometry(mesh=open_box, name="Open box"))
    assert (draw(scene) != BG).any()  # drawn as itself, the open box shows
    plain.visible = False
    csg = root.add_child(CSG("union", "Body", children=[Geometry(mesh=open_box, name="Open box")]))
    img = draw(scene)
    assert csg.error.startswith("CSG 'Body': operand 'Open box' is not a closed manifold solid")
    assert (img == BG).all()


def test_the_example_draws_one_lit_result(draw):
    scene = build_example("csg")
    img = draw(scene)
    assert draw.stats.draw_calls == 1
    lit = (img.sum(axis=2) > 150).mean()
    assert 0.1 < lit < 0.6  # the solid fills a good part of the frame, not all of it
