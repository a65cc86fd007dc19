"""Export notes: what a format drops is said, one line per case, never silently.  OBJ, STL and
PLY have no lights or cameras, STL and PLY no materials or textures; glTF's material has only
src_alpha/one_minus_src_alpha blending, filled polygons and back-face culling."""

import pytest

from renderer.interchange.export import export_file
from renderer.scene import Camera, Geometry, Group, Light, Material, RenderState, Scene, Texture


def _lit_scene(lights=2, cameras=1):
    root = Group("root")
    for k in range(lights):
        root.add_child(Light(f"lamp {k}", position=(0, 1, 0, 0)))
    for k in range(cameras):
        root.add_child(Camera(f"eye {k}", eye=(0, 0, 5)))
    red = root.add_child(Material("red", diffuse=(0.8, 0.1, 0.1, 1.0)))
    tex = red.add_child(Texture("tex", image="builtin:checkerboard"))
    tex.add_child(Geometry("cube", "box"))
    return Scene(root)


@pytest.mark.parametrize("suffix", [".obj", ".stl", ".ply"])
def test_mesh_formats_say_lights_and_cameras_are_not_written(tmp_path, suffix):
    notes = export_file(_lit_scene(), tmp_path / f"out{suffix}")
    fmt = suffix[1:].upper()
    assert f"2 lights and 1 camera are not written ({fmt} has none)" in notes
    said = f"materials and textures are not written ({fmt} holds triangles only)" in notes
    assert said == (suffix != ".obj")


def test_one_light_alone_and_a_bare_scene(tmp_path):
    assert "1 light is not written (OBJ has none)" in export_file(_lit_scene(1, 0), tmp_path / "a.obj")
    root = Group("root")
    root.add_child(Geometry("cube", "box"))
    assert export_file(Scene(root), tmp_path / "b.stl") == []


def _state_scene(**state):
    root = Group("root")
    rs = root.add_child(RenderState("look", **state))
    rs.add_child(Geometry("cube", "glow"))
    rs.add_child(Geometry("sphere", "glow 2"))
    return Scene(root)


@pytest.mark.parametrize(("state", "note"), [
    ({"blend": True, "blend_src": "one", "blend_dst": "one"},
     "geometry 'glow': blend function one/one is written as glTF's alpha BLEND "
     "(src_alpha/one_minus_src_alpha)"),
    ({"polygon_mode": "line"},
     "geometry 'glow': polygon mode line is written as filled triangles (glTF has no polygon mode)"),
    ({"cull": "front"},
     "geometry 'glow': cull front is written single-sided (glTF can only cull back faces)"),
    ({"cull": "front_and_back"},
     "geometry 'glow': cull front_and_back is written single-sided (glTF can only cull back faces)"),
])
def test_gltf_notes_the_state_its_material_cannot_carry(tmp_path, state, note):
    notes = export_file(_state_scene(**state), tmp_path / "out.glb")
    assert notes.count(note) == 1  # (once, though two geometries have it)


def test_gltf_says_nothing_of_what_it_carries(tmp_path):
    notes = export_file(_state_scene(blend=True, blend_src="src_alpha", blend_dst="one_minus_src_alpha",
                                     cull="back"), tmp_path / "out.glb")
    assert not [n for n in notes if "blend" in n or "cull" in n or "polygon" in n]
