"""glTF import: materials, textures and samplers, alpha modes, lights and cameras."""

import math

import numpy as np
import pygltflib
import pytest
from gltf_assets import QUAD, QUAD_TRIS, QUAD_UV, GltfBuilder, png_bytes

from renderer.interchange.gltf_read import read_gltf
from renderer.scene import Camera, Geometry, Light, RenderState, Texture

RED, GREEN, BLUE, WHITE = (255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)
PICTURE = [[RED, GREEN], [BLUE, WHITE]]  # top row first, as stored


def _geometries(root):
    return [n for n in root.walk() if isinstance(n, Geometry)]


def _textured(b, material: dict, *, uri=None):
    uv = b.accessor(QUAD_UV)
    b.image(png_bytes(PICTURE), uri=uri, name="pic")
    b.gltf.samplers.append(pygltflib.Sampler(magFilter=9728, minFilter=9985, wrapS=33071, wrapT=33648))
    b.gltf.textures.append(pygltflib.Texture(source=0, sampler=0))
    b.gltf.materials.append(pygltflib.Material(**material))
    b.scene(b.node(mesh=b.mesh(QUAD, QUAD_TRIS, material=0, TEXCOORD_0=uv)))


def test_base_colour_factor_and_texture_sampler_and_embedded_image(tmp_path):
    b = GltfBuilder()
    _textured(b, dict(name="painted", emissiveFactor=[0.1, 0.2, 0.3], pbrMetallicRoughness=
                      pygltflib.PbrMetallicRoughness(baseColorFactor=[1, 0.5, 0.25, 1],
                                                     baseColorTexture=pygltflib.TextureInfo(index=0))))
    r = read_gltf(b.save(tmp_path / "tex.glb"))
    (g,) = _geometries(r.root)
    assert g.material.name == "painted"
    assert g.material.diffuse == pytest.approx((1, 0.5, 0.25, 1))
    assert g.material.emission[:3] == pytest.approx((0.1, 0.2, 0.3))
    tex = g.texture
    assert isinstance(tex, Texture) and tex.name == "pic"
    assert tex.image == str(tmp_path / "tex.glb") + "#image0" and tex.embed and tex.error is None
    assert (tex.mag_filter, tex.min_filter, tex.wrap_s, tex.wrap_t) == \
        ("nearest", "linear_mipmap_nearest", "clamp_to_edge", "mirrored_repeat")
    img = tex.resolve()
    assert tuple(img.pixels[0, 0, :3]) == BLUE and tuple(img.pixels[1, 0, :3]) == RED  # bottom row first
    # (s, t) = (0, 0) is glTF's (0, 1): the bottom-left texel, blue
    assert g.base_mesh.uvs[0].tolist() == [0.0, 0.0]
    assert r.summary.textures == 1 and r.summary.materials == 1


def test_an_image_file_beside_the_gltf_default_sampler_and_texture_transform(tmp_path):
    (tmp_path / "pic.png").write_bytes(png_bytes(PICTURE))
    b = GltfBuilder()
    info = pygltflib.TextureInfo(index=0, extensions={"KHR_texture_transform": {
        "offset": [0.5, 0.0], "scale": [2.0, 1.0]}})
    _textured(b, dict(pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(baseColorTexture=info)),
              uri="pic.png")
    b.gltf.textures[0].sampler = None
    b.gltf.extensionsUsed = ["KHR_texture_transform"]
    r = read_gltf(b.save(tmp_path / "t.gltf"))
    tex = _geometries(r.root)[0].texture
    assert tex.image == str(tmp_path / "pic.png") and not tex.embed
    assert (tex.wrap_s, tex.wrap_t, tex.mag_filter, tex.min_filter) == \
        ("repeat", "repeat", "linear", "linear_mipmap_linear")
    assert tex.matrix_mode == "matrix"
    m = np.array(tex.matrix).reshape(4, 4)
    # glTF uv (u, v) -> (0.5 + 2u, v); in OpenGL's t = 1 - v that is t -> t
    np.testing.assert_allclose(m @ [0.25, 0.75, 0, 1], [1.0, 0.75, 0, 1], atol=1e-12)


def test_a_missing_image_is_a_warning_and_the_mesh_imports_untextured(tmp_path):
    b = GltfBuilder()
    _textured(b, dict(pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(
        baseColorTexture=pygltflib.TextureInfo(index=0))), uri="gone.png")
    r = read_gltf(b.save(tmp_path / "m.gltf"))
    (g,) = _geometries(r.root)
    assert g.texture is None and g.material is not None
    assert r.warnings == ("m.gltf: images[0].uri: image file 'gone.png' does not exist; drawn untextured",)


@pytest.mark.parametrize(("material", "expected"), [
    (dict(alphaMode="BLEND"), dict(blend=True, blend_src="src_alpha", blend_dst="one_minus_src_alpha",
                                   depth_write=False, cull="back")),
    (dict(alphaMode="MASK", alphaCutoff=0.25, doubleSided=True),
     dict(alpha_test="gequal", alpha_ref=0.25, two_sided=True, cull="none", blend=None)),
    (dict(alphaMode="MASK"), dict(alpha_test="gequal", alpha_ref=0.5, cull="back")),
    (dict(), dict(cull="back", blend=None, alpha_test=None, two_sided=None, lighting=None)),
    (dict(extensions={"KHR_materials_unlit": {}}, doubleSided=True,
          pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(baseColorFactor=[0.2, 0.4, 0.6, 1])),
     dict(lighting=False, cull="none", two_sided=True)),
])
def test_alpha_mode_cutoff_and_double_sided_are_a_render_state(tmp_path, material, expected):
    b = GltfBuilder()
    b.gltf.materials.append(pygltflib.Material(**material))
    b.scene(b.node(mesh=b.mesh(QUAD, QUAD_TRIS, material=0)))
    rs = read_gltf(b.save(tmp_path / "a.glb")).root.children[0].children[0]
    assert isinstance(rs, RenderState) and isinstance(rs.children[0], Geometry)
    assert {k: getattr(rs, k) for k in expected} == expected
    if "extensions" in material:  # unlit: OpenGL shows the current colour, the base colour
        assert rs.children[0].color == pytest.approx((0.2, 0.4, 0.6, 1.0))


def _lit(b, light: dict, **node):
    b.gltf.extensionsUsed = ["KHR_lights_punctual"]
    lights = b.gltf.extensions.setdefault("KHR_lights_punctual", {"lights": []})["lights"]
    lights.append(light)
    return b.node(extensions={"KHR_lights_punctual": {"light": len(lights) - 1}}, **node)


def test_lights_go_to_the_import_root_with_their_world_placement(tmp_path):
    b = GltfBuilder()
    down = [-math.sin(math.pi / 4), 0, 0, math.cos(math.pi / 4)]  # -90 deg about x: -z becomes -y
    point = _lit(b, {"type": "point", "color": [1, 0.5, 0], "intensity": 2, "name": "bulb"},
                 translation=[0, 1, 0])
    spot = _lit(b, {"type": "spot", "spot": {"outerConeAngle": math.pi / 6}}, rotation=down)
    sun = _lit(b, {"type": "directional"}, rotation=down)
    b.scene(b.node(name="lamps", translation=[10, 0, 0], children=[point, spot, sun]))
    r = read_gltf(b.save(tmp_path / "l.glb"))
    lamps = r.root.children[-1]
    assert lamps.name == "lamps" and all(not isinstance(c, Light) for c in lamps.walk())
    bulb, cone, dirl = r.root.children[:3]
    assert list(r.lights) == [bulb, cone, dirl] and bulb.name == "bulb"
    assert bulb.position == pytest.approx((10, 1, 0, 1)) and bulb.light_kind == "point"
    assert cone.light_kind == "spot" and cone.position == pytest.approx((10, 0, 0, 1))
    assert cone.spot_direction == pytest.approx((0, -1, 0), abs=1e-9)
    assert cone.spot_cutoff == pytest.approx(30)
    assert dirl.light_kind == "directional" and dirl.position == pytest.approx((0, 1, 0, 0), abs=1e-9)
    assert r.summary.lights == 3


def test_a_light_on_a_camera_node_is_a_head_light_and_the_first_camera_comes_first(tmp_path):
    b = GltfBuilder()
    b.gltf.cameras = [
        pygltflib.Camera(type="orthographic", name="top",
                         orthographic=pygltflib.Orthographic(xmag=2, ymag=1.5, znear=0.5, zfar=9)),
        pygltflib.Camera(type="perspective", name="persp",
                         perspective=pygltflib.Perspective(yfov=1.0, aspectRatio=1.5, znear=0.1, zfar=100))]
    head = _lit(b, {"type": "point"}, camera=1, translation=[0, 0, 4])
    below = _lit(b, {"type": "point", "name": "below"}, translation=[1, 0, 0])
    b.gltf.nodes[head].children = [below]
    other = b.node(camera=0, translation=[0, 9, 0])
    b.scene(head, other)
    r = read_gltf(b.save(tmp_path / "c.glb"))
    persp, top = r.cameras
    assert (persp.name, top.name) == ("persp", "top")  # scene order
    assert persp.fovy == pytest.approx(math.degrees(1.0)) and persp.aspect == 1.5
    assert top.projection == "orthographic"
    assert (top.left, top.right, top.bottom, top.top) == (-2, 2, -1.5, 1.5)
    assert [type(c) for c in persp.children] == [Light, Light]
    on, under = persp.children
    assert on.position == pytest.approx((0, 0, 0, 1)) and under.position == pytest.approx((1, 0, 0, 1))
    assert under.name == "below" and not any(isinstance(c, Light) for c in r.root.children)
    assert isinstance(r.root.children[0].children[-1], Camera)


def test_the_texture_coordinate_set_the_base_colour_texture_names_and_what_is_left_out(tmp_path):
    b = GltfBuilder()
    uv0 = b.accessor(np.zeros((4, 2), np.float32))
    uv1 = b.accessor(QUAD_UV)
    b.image(png_bytes(PICTURE))
    b.gltf.textures.append(pygltflib.Texture(source=0))
    pbr = pygltflib.PbrMetallicRoughness(baseColorTexture=pygltflib.TextureInfo(index=0, texCoord=1))
    b.gltf.materials.append(pygltflib.Material(pbrMetallicRoughness=pbr,
                                               normalTexture=pygltflib.NormalMaterialTexture(index=0)))
    b.scene(b.node(mesh=b.mesh(QUAD, QUAD_TRIS, material=0, TEXCOORD_0=uv0, TEXCOORD_1=uv1)))
    b.gltf.animations = [pygltflib.Animation(channels=[], samplers=[])]
    b.gltf.scenes.append(pygltflib.Scene(nodes=[]))
    r = read_gltf(b.save(tmp_path / "uv1.glb"))
    (g,) = _geometries(r.root)
    assert g.base_mesh.uvs.tolist() == [[0, 0], [1, 0], [1, 1], [0, 1]]  # TEXCOORD_1, t = 1 - v
    assert g.texture is not None
    for note in ("TEXCOORD_0 not imported", "normalTexture not drawn (left out)",
                 "only the default scene imported (2 scenes in the file)",
                 "1 animation(s) not imported (the rest pose is)"):
        assert note in r.summary.approximated


def test_a_camera_with_an_infinite_far_plane_sees_the_whole_scene(tmp_path):
    b = GltfBuilder()
    big = b.node(mesh=b.mesh(QUAD, QUAD_TRIS), scale=[1000, 1000, 1], translation=[0, 0, -3000])
    b.gltf.cameras.append(pygltflib.Camera(type="perspective", perspective=pygltflib.Perspective(
        yfov=0.8, znear=0.1)))
    b.scene(big, b.node(camera=0, translation=[0, 0, 10]))
    (camera,) = read_gltf(b.save(tmp_path / "far.glb")).cameras
    # the quad's far corner is sqrt(1000^2 + 1000^2 + 3010^2) = 3325 from the camera
    assert camera.near == 0.1 and 3325 <= camera.far < 5000


def test_the_light_notes_name_the_light_not_its_json_path(tmp_path):
    b = GltfBuilder()
    red = _lit(b, {"type": "point", "color": [1, 0, 0], "range": 10, "name": "RedPt"})
    cone = _lit(b, {"type": "spot", "range": 5, "name": "Cone",
                    "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}})
    b.scene(b.node(name="lamps", children=[red, cone]))
    notes = read_gltf(b.save(tmp_path / "l.glb")).summary.approximated
    assert "light 'RedPt': range 10 is not kept (OpenGL's attenuation never reaches 0)" in notes
    assert "light 'Cone': range 5 is not kept (OpenGL's attenuation never reaches 0)" in notes
    assert [n for n in notes if n.startswith("light 'Cone': the spot's smooth cone edge")]
    assert not [n for n in notes if "KHR_lights_punctual" in n]
