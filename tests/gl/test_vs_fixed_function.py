"""Frustum's shaders against Mesa's own fixed-function pipeline: the same scene, the same pixels
(within a couple of levels out of 255) on the course's lit examples and every light setting."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.examples import build_example
from renderer.scene import Geometry, Group, Light, Material, RenderState, Scene, Transform


def _compare(ours, ref, tol=2, frac=0.998):
    diff = np.abs(ours - ref).max(axis=2)
    close = (diff <= tol).mean()
    drawn = (ref.sum(axis=2) != ref[0, 0].sum()).mean()
    assert drawn > 0.02, "the reference drew (almost) nothing: the test would prove nothing"
    assert close >= frac, f"only {close:.4f} of pixels within {tol} levels (max diff {diff.max()})"


@pytest.mark.parametrize("key", ["1j", "1k", "6", "6b", "1a", "1e", "colorcube", "1c", "3b", "5"])
@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_course_examples_match_fixed_function(draw, draw_legacy, key, shading):
    scene = build_example(key)
    scene.settings.shading = shading
    _compare(draw(scene), draw_legacy(scene))


def _lit_sphere(**settings):
    root = Group("Root")
    scene = Scene(root)
    for k, v in settings.pop("state", {}).items():
        setattr(scene.settings, k, v)
    light = root.add_child(Light("L", **settings))
    mat = root.add_child(Material("m", ambient=(0.2, 0.1, 0.1, 1), diffuse=(0.7, 0.6, 0.3, 1),
                                  specular=(0.9, 0.9, 0.9, 1), shininess=30))
    t = mat.add_child(Transform(translation=(0.3, -0.2, 0), rotation=(20, 30, 0)))
    t.add_child(Geometry("sphere", params={"radius": 1.0, "slices": 48, "stacks": 48},
                         color=(0.2, 0.5, 0.9, 1)))
    view = fm.look_at((0, 0.5, 4), (0, 0, 0), (0, 1, 0))
    return scene, light, view, fm.perspective(50, 1, 1, 10)


LIGHTS = {
    "directional": dict(position=(1, 1, 1, 0)),
    "point": dict(position=(-1.5, 1.0, 2.0, 1.0), ambient=(0.1, 0.1, 0.1, 1)),
    "attenuated": dict(position=(-1.5, 1.0, 2.0, 1.0), constant_attenuation=0.3,
                       linear_attenuation=0.2, quadratic_attenuation=0.1),
    "spot": dict(position=(0, 0, 3, 1), spot_direction=(0.1, 0, -1), spot_cutoff=18, spot_exponent=10),
    "coloured": dict(position=(2, -1, 1, 0), diffuse=(1, 0.3, 0.2, 1), specular=(0.2, 0.2, 1, 1)),
    "local_viewer": dict(position=(1, 2, 2, 0), state={"local_viewer": True}),
    "color_material": dict(position=(1, 1, 1, 0), state={"color_material": True}),
    "two_sided": dict(position=(1, 1, 1, 0), state={"two_sided": True, "cull": "front"}),
    "global_ambient": dict(position=(1, 1, 1, 0), state={"global_ambient": (0.6, 0.1, 0.1, 1)}),
    "fog_linear": dict(position=(1, 1, 1, 0), state={"fog_mode": "linear", "fog_start": 3, "fog_end": 5,
                                                      "fog_color": (0.5, 0.5, 0.5, 1)}),
    "fog_exp": dict(position=(1, 1, 1, 0), state={"fog_mode": "exp", "fog_density": 0.3,
                                                   "fog_color": (0.2, 0.3, 0.4, 1)}),
    "fog_exp2": dict(position=(1, 1, 1, 0), state={"fog_mode": "exp2", "fog_density": 0.25,
                                                    "fog_color": (0.2, 0.3, 0.4, 1)}),
    "unlit": dict(position=(1, 1, 1, 0), state={"lighting": False}),
    "wireframe": dict(position=(1, 1, 1, 0), state={"polygon_mode": "line"}),
}


@pytest.mark.parametrize("name", LIGHTS)
@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_light_and_state_settings_match_fixed_function(draw, draw_legacy, name, shading):
    scene, _light, view, proj = _lit_sphere(**dict(LIGHTS[name]))
    scene.settings.shading = shading
    _compare(draw(scene, view, proj), draw_legacy(scene, view, proj))


def test_eight_lights_match_fixed_function(draw, draw_legacy):
    scene, light, view, proj = _lit_sphere(position=(1, 0, 1, 0), diffuse=(0.2, 0.2, 0.2, 1))
    rng = np.random.default_rng(1)
    for i in range(7):
        scene.root.add_child(Light(f"L{i}", position=(*rng.normal(size=3) * 2, float(i % 2)),
                                   diffuse=(*rng.uniform(0, 0.4, 3), 1), specular=(0.3, 0.3, 0.3, 1)))
    _compare(draw(scene, view, proj), draw_legacy(scene, view, proj))


def test_render_state_subtree_matches_push_attrib(draw, draw_legacy):
    scene, _l, view, proj = _lit_sphere(position=(1, 1, 1, 0))
    rs = scene.root.add_child(RenderState("wire", polygon_mode="line", lighting=False))
    rs.add_child(Transform(translation=(-1.2, 0.8, 0))).add_child(
        Geometry("torus", color=(1, 1, 0, 1), params={"inner": 0.15, "outer": 0.5}))
    _compare(draw(scene, view, proj), draw_legacy(scene, view, proj))


@pytest.mark.parametrize("name", ["point", "spot", "local_viewer", "fog_exp", "directional", "two_sided"])
@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_non_rigid_views_and_sheared_instances_match_fixed_function(draw, draw_legacy, name, shading):
    """A view with scale in it keeps lighting in OpenGL's eye space, and instances with
    non-uniform scale and shear use their inverse-transpose normals: both still match GL."""
    scene, _light, view, proj = _lit_sphere(**dict(LIGHTS[name]))
    scene.settings.shading = shading
    t = next(n for n in scene.nodes if n.kind == "transform")
    t.set_components(scale=(1.3, 0.7, 1.0), shear=(0.3, 0.0, 0.1))
    squash = fm.scale(1.15, 0.9, 1.0) @ view
    from renderer.gl.renderer import _is_rigid

    assert _is_rigid(view) and not _is_rigid(squash)
    _compare(draw(scene, squash, proj), draw_legacy(scene, squash, proj))
    _compare(draw(scene, view, proj), draw_legacy(scene, view, proj))
