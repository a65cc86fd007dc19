"""The texture examples (course section 3.2): what each sets up, and that every example saves and
loads back equal (texture nodes, own textures and inline UVs included)."""

import numpy as np
import pytest

from renderer.examples import EXAMPLES, build_example
from renderer.scene import Geometry, Texture, dumps, load_scene, save_scene

TEXTURE_KEYS = ["7", "7-texgen-a", "7-texgen-b", "7-texgen-c", "7-eye-linear", "7-sphere-map",
                "mipmap", "textured-model"]


def _textured(scene):
    """``(geometry, the texture that applies to it)`` for each drawn geometry: its own, else
    the nearest ``Texture`` node above it."""
    out = []

    def visit(node, current):
        if isinstance(node, Texture):
            current = node
        if isinstance(node, Geometry):
            out.append((node, node.texture or current))
        for c in node.children_to_draw():
            visit(c, current)

    visit(scene.root, None)
    return out


@pytest.mark.parametrize("key", sorted(EXAMPLES))
def test_every_example_saves_and_loads_back_equal(key, tmp_path):
    scene = build_example(key)
    save_scene(scene, tmp_path / "ex.json")
    warnings = []
    again = load_scene(tmp_path / "ex.json", warnings=warnings)
    assert warnings == []
    assert dumps(again, tmp_path) == dumps(scene, tmp_path)
    for (g, t), (g2, t2) in zip(_textured(scene), _textured(again), strict=True):
        assert g.id == g2.id and (t is None) == (t2 is None)
        if t is not None:
            assert t2.error is None and t2.resolve().pixels.shape == t.resolve().pixels.shape


@pytest.mark.parametrize("key", TEXTURE_KEYS)
def test_texture_examples_texture_every_geometry_with_a_usable_image(key):
    ex = EXAMPLES[key]
    assert ex.section.startswith("3.2")
    pairs = _textured(build_example(key))
    assert pairs and all(t is not None and t.enabled and t.error is None for _, t in pairs)


def test_example_7_cube_per_vertex_sphere_object_linear():
    pairs = dict((g.name, t) for g, t in _textured(build_example("7")))
    cube = next(t for name, t in pairs.items() if "Cube" in name)
    sphere = next(t for name, t in pairs.items() if "Sphere" in name)
    assert cube.texgen_s == cube.texgen_t == "off"  # the cube's own glTexCoord2f per vertex
    assert (cube.wrap_s, cube.wrap_t, cube.mag_filter, cube.min_filter, cube.env_mode) == \
        ("repeat", "repeat", "linear", "linear", "modulate")  # the course's glTexParameteri
    assert sphere.texgen_s == sphere.texgen_t == "object_linear"
    assert sphere.object_plane_s == (0.25, 0.0, 0.0, 0.0)
    assert sphere.object_plane_t == (0.0, 0.5, 0.0, 0.0)
    geoms = {g.name: g for g, _ in _textured(build_example("7"))}
    assert next(g for n, g in geoms.items() if "Cube" in n).mesh.uvs is not None
    assert next(g for n, g in geoms.items() if "Sphere" in n).primitive == "course_sphere"


@pytest.mark.parametrize("key, mode, s_plane, t_plane", [
    ("7-texgen-a", "object_linear", (0.25, 0, 0, 0), (0, 0.25, 0, 0)),
    ("7-texgen-b", "object_linear", (0.125, 0, 0, 0), (0, 0.125, 0, 0)),
    ("7-texgen-c", "object_linear", (0.125, 0.125, 0, 0), (0, 0.125, 0.125, 0)),
    ("7-eye-linear", "eye_linear", (0.125, 0, 0, 0), (0, 0.125, 0, 0)),
    ("7-sphere-map", "sphere_map", None, None),
])
def test_figures_3_3_and_3_4_texgen_modes_and_planes(key, mode, s_plane, t_plane):
    ((_, t),) = _textured(build_example(key))
    assert t.texgen_s == t.texgen_t == mode
    if mode == "object_linear":
        assert (t.object_plane_s, t.object_plane_t) == (s_plane, t_plane)
    elif mode == "eye_linear":
        assert (t.eye_plane_s, t.eye_plane_t) == (s_plane, t_plane)


def test_figure_3_5_two_receding_planes_without_and_with_mipmaps():
    scene = build_example("mipmap")
    pairs = _textured(scene)
    assert [t.min_filter for _, t in pairs] == ["linear", "linear_mipmap_linear"]
    assert all(g.primitive == "plane" and t.wrap_s == "repeat" and t.scale[1] > 8 for g, t in pairs)
    eye = np.array(scene.active_camera.eye)
    for g, _ in pairs:  # the planes recede: far more depth than width, seen from one end
        assert g.params["depth"] >= 10 * g.params["width"]
        z = scene.world_matrices(g)[0][2, 3]
        assert z - g.params["depth"] / 2 < eye[2] - 40


def test_the_textured_model_has_uvs_and_its_own_texture(tmp_path):
    scene = build_example("textured-model")
    ((g, t),) = _textured(scene)
    assert g.primitive is None and g.texture is t and g.mesh.uvs is not None
    uv = g.mesh.uvs
    assert uv.min() == 0.0 and uv.max() == 1.0 and len(uv) == g.mesh.vertex_count
    save_scene(scene, tmp_path / "m.json")
    g2 = load_scene(tmp_path / "m.json").find(g.id)
    assert np.array_equal(g2.mesh.uvs, uv) and g2.texture.image == t.image
