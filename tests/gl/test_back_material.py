"""Two-sided materials: a Material's ``face`` (glMaterial(GL_FRONT / GL_BACK / GL_FRONT_AND_BACK))
and the back material on back faces with two-sided lighting, against Mesa's fixed function; and
a back material's colours are uniform-only edits (drawn without a list rebuild)."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.geometry import MeshData, build
from renderer.scene import Geometry, Group, Light, Material, Scene, Transform

VIEW = fm.look_at((1.2, 0.9, -3.2), (0, 0, 0), (0, 1, 0))  # looking into the open side
PROJ = fm.perspective(50.0, 1.0, 1.0, 10.0)
FRONT = dict(ambient=(0.3, 0.1, 0.1, 1), diffuse=(0.8, 0.3, 0.2, 1), specular=(0.9, 0.9, 0.9, 1),
             shininess=40.0)
BACK = dict(ambient=(0.05, 0.1, 0.3, 1), diffuse=(0.2, 0.4, 0.9, 1), specular=(0.3, 0.9, 0.3, 1),
            emission=(0.0, 0.1, 0.0, 1), shininess=8.0)


def _open_box():
    cube = build("cube", size=2.0)  # its last two triangles are the -z face: left open
    return MeshData(cube.positions, cube.indices[:-2], normals=cube.normals, uvs=cube.uvs,
                    name="open box")


def _scene(two_sided=True, lights=("directional",), **settings):
    root = Group("Root")
    scene = Scene(root)
    scene.settings.set_fields(two_sided=two_sided, **settings)
    if "directional" in lights:
        root.add_child(Light("sun", position=(0.5, 1.0, -1.0, 0.0)))
    if "point" in lights:
        root.add_child(Light("bulb", position=(0.3, 0.2, -0.4, 1.0), diffuse=(0.9, 0.8, 0.6, 1),
                             linear_attenuation=0.3))
    if "spot" in lights:
        root.add_child(Light("spot", position=(0.0, 0.0, -2.5, 1.0), spot_direction=(0, 0, 1),
                             spot_cutoff=25.0, spot_exponent=4.0))
    front = root.add_child(Material("front", face="front", **FRONT))
    back = front.add_child(Material("back", face="back", **BACK))
    t = back.add_child(Transform(rotation=(10, 20, 0)))
    g = t.add_child(Geometry(mesh=_open_box(), name="box", color=(0.9, 0.8, 0.1, 1)))
    return scene, front, back, g


def _compare(ours, ref, tol=2, frac=0.997):
    diff = np.abs(ours - ref).max(axis=2)
    assert (ref.sum(axis=2) != ref[0, 0].sum()).mean() > 0.05, "the reference drew almost nothing"
    close = (diff <= tol).mean()
    assert close >= frac, f"only {close:.4f} of pixels within {tol} levels (max diff {diff.max()})"


def _colours(img):
    return {tuple(c) for c in img.reshape(-1, 3)[::97]}


@pytest.mark.parametrize("lights", [("directional",), ("point",), ("spot", "directional")])
@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_back_faces_use_the_back_material_as_fixed_function_does(draw, draw_legacy, lights, shading):
    scene, *_ = _scene(lights=lights, shading=shading)
    ours = draw(scene, VIEW, PROJ)
    _compare(ours, draw_legacy(scene, VIEW, PROJ))
    # the inside (back faces) is blue-ish, the outside (front faces, lit by the sun) red-ish
    px = ours.reshape(-1, 3)
    lit = px[px.sum(axis=1) > 30]
    assert (lit[:, 2] > lit[:, 0] + 20).mean() > 0.1
    if "directional" in lights:
        assert (lit[:, 0] > lit[:, 2] + 20).mean() > 0.1


def test_without_two_sided_lighting_the_back_material_is_not_used(draw, draw_legacy):
    scene, *_ = _scene(two_sided=False)
    ours = draw(scene, VIEW, PROJ)
    _compare(ours, draw_legacy(scene, VIEW, PROJ))
    px = ours.reshape(-1, 3)
    lit = px[px.sum(axis=1) > 30]
    assert (lit[:, 2] > lit[:, 0] + 20).mean() < 0.01  # nothing blue: front material everywhere


def test_colour_material_with_a_back_material_matches(draw, draw_legacy):
    scene, *_ = _scene(color_material=True, lights=("directional", "point"))
    _compare(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))


def test_a_geometrys_own_back_material_beats_the_one_in_scope(draw, draw_legacy):
    scene, front, back, g = _scene()
    g.material = Material("own back", face="back", ambient=(0.2, 0.2, 0.0, 1),
                          diffuse=(0.9, 0.9, 0.1, 1), specular=(0, 0, 0, 1))
    ours = draw(scene, VIEW, PROJ)
    _compare(ours, draw_legacy(scene, VIEW, PROJ))
    px = ours.reshape(-1, 3)
    lit = px[px.sum(axis=1) > 30]
    assert ((lit[:, 1] > lit[:, 2] + 40) & (lit[:, 0] > lit[:, 2] + 40)).mean() > 0.05  # yellow inside


def test_front_and_back_material_sets_both_as_before(draw, draw_legacy):
    scene, front, back, g = _scene()
    back.face = "front_and_back"
    ours = draw(scene, VIEW, PROJ)
    assert draw.stats.rebuilt  # the face decides which materials are in scope
    _compare(ours, draw_legacy(scene, VIEW, PROJ))


def test_a_back_material_colour_edit_is_drawn_without_a_rebuild(draw, draw_legacy):
    scene, front, back, g = _scene()
    before = draw(scene, VIEW, PROJ)
    draw(scene, VIEW, PROJ)
    back.diffuse = (0.9, 0.1, 0.9, 1.0)
    after = draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt
    assert (np.abs(after - before).max(axis=2) > 20).mean() > 0.03
    _compare(after, draw_legacy(scene, VIEW, PROJ))


def test_phong_lights_back_faces_with_the_back_material(draw, draw_legacy):
    """Per fragment the same numbers: the box's faces are flat and the light and viewer are at
    infinity, so Phong shading equals fixed-function Gouraud shading here."""
    scene, *_ = _scene(shading="phong")
    ours = draw(scene, VIEW, PROJ)
    scene.settings.shading = "gouraud"
    _compare(ours, draw_legacy(scene, VIEW, PROJ))


def test_the_two_sided_example_is_gold_outside_and_blue_inside_as_fixed_function_draws_it(draw, draw_legacy):
    from renderer.examples import build_example
    from renderer.view import scene_camera_matrices

    scene = build_example("two-sided")
    view, proj = scene_camera_matrices(scene, 1.0)
    img = draw(scene, view, proj)
    inside, outside = img[200 * 70 // 400, 100], img[200 * 250 // 400, 100]  # rows of the 200 px image
    assert inside[2] > 150 and inside[0] < 60, inside  # blue: the back material
    assert outside[0] > 120 and outside[1] > 80 and outside[2] < 60, outside  # gold: the front
    ref = draw_legacy(scene, view, proj)
    assert (np.abs(img - ref).max(axis=2) <= 2).mean() > 0.995
    scene.settings.two_sided = False  # one-sided: the inside takes the front (gold) material
    off = draw(scene, view, proj)[200 * 70 // 400, 100]
    assert off[2] < 60 and off[0] > off[2], off
