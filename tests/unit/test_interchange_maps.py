"""The glTF <-> Frustum maps of renderer.interchange: materials, lights, cameras, texture matrices."""

import json
import math

import numpy as np
import pytest

from renderer.interchange.cameras import camera_from_gltf, camera_to_gltf
from renderer.interchange.pbr import (
    blinn_phong,
    material_from_gltf,
    material_to_gltf,
    roughness_from_shininess,
    shininess_from_roughness,
)
from renderer.interchange.punctual import light_from_gltf, light_to_gltf, spot_exponent_for
from renderer.interchange.texmatrix import texture_transform_from_gltf, texture_transform_to_gltf
from renderer.math import matrix as fm
from renderer.scene import Camera, Light, Material


# materials ---------------------------------------------------------------------------------
def test_a_plain_dielectric_maps_as_documented():
    m = material_from_gltf({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.1, 1.0],
                                                     "metallicFactor": 0.0, "roughnessFactor": 0.5}},
                           "red")
    assert m.diffuse == pytest.approx((0.8, 0.2, 0.1, 1.0))
    assert m.ambient == m.diffuse
    assert m.shininess == pytest.approx(30.0)  # a = 0.25: 2 / 0.0625 - 2
    assert m.specular[:3] == pytest.approx([0.04 * 0.75 * 38 / 8] * 3)
    assert json.loads(m.pbr)["roughnessFactor"] == 0.5


def test_gltf_defaults_are_a_rough_white_metal_that_still_shows_its_colour():
    m = material_from_gltf({}, "default")
    assert m.diffuse == pytest.approx((1.0, 1.0, 1.0, 1.0))  # rough metal: all of it diffuse
    assert m.shininess == 0.0 and m.specular[:3] == pytest.approx((0.0, 0.0, 0.0))


def test_the_exponent_rule_inverts():
    for n in (1.0, 5.0, 10.0, 30.0, 100.0):
        assert shininess_from_roughness(roughness_from_shininess(n)) == pytest.approx(n)
    assert shininess_from_roughness(0.0) == 128.0


@pytest.mark.parametrize("preset", ["gold", "black rubber", "pearl", "chrome"])
def test_a_frustum_material_survives_export_and_import(preset):
    src = Material.preset(preset)
    src.ambient = src.diffuse  # glTF has no ambient of its own
    d, notes = material_to_gltf(src)
    back = material_from_gltf(d, "back")
    for k in ("diffuse", "specular", "shininess"):
        got, want = np.atleast_1d(getattr(back, k)), np.clip(np.atleast_1d(getattr(src, k)), 0, None)
        assert got == pytest.approx(want, abs=1e-6), k
    assert d["extras"]["frustum"]["material"]["shininess"] == src.shininess


def test_imported_pbr_is_written_back_unchanged_until_the_colours_are_edited():
    gltf = {"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.9, 1.0], "metallicFactor": 0.7,
                                     "roughnessFactor": 0.3}, "emissiveFactor": [0.1, 0.0, 0.0]}
    m = material_from_gltf(gltf, "m")
    out, notes = material_to_gltf(m)
    assert out["pbrMetallicRoughness"] == gltf["pbrMetallicRoughness"] and notes == []
    assert out["emissiveFactor"] == [0.1, 0.0, 0.0]
    m.diffuse = (0.1, 0.9, 0.1, 1.0)
    out, _ = material_to_gltf(m)
    assert out["pbrMetallicRoughness"]["metallicFactor"] == 0.0
    assert out["pbrMetallicRoughness"]["baseColorFactor"][:3] == pytest.approx([0.1, 0.9, 0.1])


def test_bright_emission_uses_the_strength_extension_and_ambient_is_noted():
    m = Material("glow", emission=(2.0, 1.0, 0.0, 1.0), ambient=(0.3, 0.0, 0.0, 1.0))
    out, notes = material_to_gltf(m)
    assert out["emissiveFactor"] == pytest.approx([1.0, 0.5, 0.0])
    assert out["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] == 2.0
    assert any("ambient" in n for n in notes)
    back = blinn_phong(json.loads(material_from_gltf(out, "x").pbr))
    assert back["emission"][:3] == pytest.approx((2, 1, 0))


def test_bad_factors_name_the_material():
    with pytest.raises(ValueError, match=r"^materials\[2\]: a factor is not a finite number"):
        material_from_gltf({"pbrMetallicRoughness": {"metallicFactor": float("nan")}}, "x",
                           where="materials[2]")
    with pytest.raises(ValueError, match=r"^materials\[0\]: its factors must be numbers"):
        material_from_gltf({"pbrMetallicRoughness": {"baseColorFactor": ["red"] * 4}}, "x",
                           where="materials[0]")


# lights ------------------------------------------------------------------------------------
def test_a_point_light_is_placed_by_its_world_matrix_with_the_inverse_square_law():
    world = fm.translate(1.0, 2.0, 3.0)
    light, _ = light_from_gltf({"type": "point", "color": [1, 0.5, 0], "intensity": 4.0}, world, "p")
    assert light.position == (1.0, 2.0, 3.0, 1.0)
    assert (light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation) == (1, 0, 0.25)
    d = 10.0  # far from the light: 1 / (1 + d^2 / I) is close to I / d^2
    assert 1 / (1 + 0.25 * d * d) == pytest.approx(4.0 / d / d, rel=0.05)


def test_a_directional_light_points_along_the_nodes_minus_z():
    world = fm.rotate(90.0, 1.0, 0.0, 0.0)  # -Z turns to +Y: the light shines up, comes from below
    light, _ = light_from_gltf({"type": "directional", "intensity": 0.5}, world, "sun")
    assert light.position == pytest.approx((0.0, -1.0, 0.0, 0.0), abs=1e-12)
    assert light.diffuse == pytest.approx((0.5, 0.5, 0.5, 1.0))


def test_a_spot_falls_to_half_midway_between_its_cones():
    light, notes = light_from_gltf({"type": "spot", "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
                                   None, "spot")
    assert light.spot_cutoff == pytest.approx(math.degrees(0.6))
    assert math.cos(0.4) ** light.spot_exponent == pytest.approx(0.5)
    assert light.spot_direction == pytest.approx((0.0, 0.0, -1.0))
    assert spot_exponent_for(0.5, 0.5) == 0.0 and notes


@pytest.mark.parametrize("kw", [
    dict(position=(1.0, -2.0, 0.5, 1.0), quadratic_attenuation=0.1),
    dict(position=(0.3, 0.4, 2.0, 1.0), quadratic_attenuation=0.5, spot_cutoff=30.0, spot_exponent=12.0,
         spot_direction=(0.0, -0.6, -0.8)),
    dict(position=(0.0, 0.6, 0.8, 0.0)),
])
def test_a_light_survives_export_and_import(kw):
    src = Light("l", diffuse=(0.9, 0.8, 0.7, 1.0), specular=(0.9, 0.8, 0.7, 1.0), **kw)
    d, m, notes = light_to_gltf(src)
    back, _ = light_from_gltf(d, m, "l")
    assert back.position == pytest.approx(src.position)
    assert back.diffuse == pytest.approx(src.diffuse)
    if src.spot_cutoff < 180:
        assert back.spot_direction == pytest.approx(src.spot_direction)
        assert back.spot_cutoff == pytest.approx(src.spot_cutoff)
        assert back.spot_exponent == pytest.approx(src.spot_exponent, rel=1e-6)
    if src.position[3]:
        assert back.quadratic_attenuation == pytest.approx(src.quadratic_attenuation)


def test_bad_lights_name_the_light():
    with pytest.raises(ValueError, match=r"^lights\[1\]\.type: 'area' is not"):
        light_from_gltf({"type": "area"}, None, "x", where="lights[1]")
    with pytest.raises(ValueError, match=r"^lights\[0\]\.spot: need 0 <= innerConeAngle"):
        light_from_gltf({"type": "spot", "spot": {"innerConeAngle": 0.8, "outerConeAngle": 0.5}}, None, "x",
                        where="lights[0]")


# cameras -----------------------------------------------------------------------------------
def test_a_perspective_camera_and_its_projection():
    cam, notes = camera_from_gltf({"type": "perspective", "perspective": {
        "yfov": math.radians(45), "aspectRatio": 1.5, "znear": 0.1, "zfar": 100}}, "cam")
    assert cam.fovy == pytest.approx(45.0) and cam.aspect == 1.5 and notes == []
    assert np.allclose(cam.projection_matrix(), fm.perspective(45.0, 1.5, 0.1, 100.0))
    assert np.allclose(cam.pose, np.eye(4))
    d, pose, _ = camera_to_gltf(cam)
    assert d["perspective"]["yfov"] == pytest.approx(math.radians(45))


def test_an_infinite_far_plane_is_made_finite_with_a_note():
    cam, notes = camera_from_gltf({"type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.5}},
                                  "c", far_hint=50.0)
    assert cam.far == 500.0 and "infinite" in notes[0]


def test_an_orthographic_camera_reads_its_half_widths():
    cam, _ = camera_from_gltf({"type": "orthographic", "orthographic": {
        "xmag": 2.0, "ymag": 1.0, "znear": 0.0, "zfar": 10.0}}, "o")
    assert (cam.left, cam.right, cam.bottom, cam.top) == (-2.0, 2.0, -1.0, 1.0)
    d, _, _ = camera_to_gltf(cam)
    assert d["orthographic"] == {"xmag": 2.0, "ymag": 1.0, "znear": 0.0, "zfar": 10.0}


def test_bad_cameras_name_the_camera():
    with pytest.raises(ValueError, match=r"^cameras\[0\]\.perspective\.znear: 0\.0 must be"):
        camera_from_gltf({"type": "perspective", "perspective": {"yfov": 1.0, "znear": 0}}, "c",
                         where="cameras[0]")
    with pytest.raises(ValueError, match=r"^cameras\[1\]\.perspective: zfar 1 must be beyond"):
        camera_from_gltf({"type": "perspective", "perspective": {"yfov": 1.0, "znear": 2, "zfar": 1}}, "c",
                         where="cameras[1]")


def test_a_glfrustum_camera_exports_with_a_note():
    cam = Camera("f", projection="frustum", left=-1, right=1, bottom=-0.5, top=0.5, near=1, far=10)
    d, _, notes = camera_to_gltf(cam)
    assert d["perspective"]["aspectRatio"] == 2.0 and "glFrustum" in notes[0]


# texture transform -------------------------------------------------------------------------
def test_the_texture_transform_acts_in_glTFs_uv_frame():
    ext = {"offset": [0.25, 0.1], "rotation": 0.3, "scale": [2.0, 0.5]}
    m = texture_transform_from_gltf(ext)
    u, v = 0.3, 0.8
    c, s = math.cos(0.3), math.sin(0.3)
    # glTF: uv' = T R S uv, with R = [[c, s], [-s, c]]
    su, sv = 2.0 * u, 0.5 * v
    u2, v2 = c * su + s * sv + 0.25, -s * su + c * sv + 0.1
    st = m @ np.array([u, 1.0 - v, 0.0, 1.0])  # OpenGL's t = 1 - v
    assert st[:2] == pytest.approx([u2, 1.0 - v2])
    back, note = texture_transform_to_gltf(m)
    assert note is None
    assert back["offset"] == pytest.approx(ext["offset"]) and back["rotation"] == pytest.approx(0.3)
    assert back["scale"] == pytest.approx(ext["scale"])


def test_texture_matrices_glTF_cannot_say_are_refused_with_a_reason():
    assert texture_transform_to_gltf(np.eye(4)) == (None, None)
    shear = np.eye(4)
    shear[0, 1] = 0.5
    assert "shear" in texture_transform_to_gltf(shear)[1]
    proj = np.eye(4)
    proj[3, 0] = 0.5
    assert "projective" in texture_transform_to_gltf(proj)[1]


def test_a_coloured_metals_highlight_keeps_its_hue():
    m = material_from_gltf({"pbrMetallicRoughness": {"baseColorFactor": [0.78, 0.12, 0.12, 1.0],
                                                     "metallicFactor": 0.8, "roughnessFactor": 0.3}},
                           "red metal")
    r, g, b, _ = m.specular
    assert r == pytest.approx(1.0) and g == pytest.approx(b) and g < 0.3  # red, not white
