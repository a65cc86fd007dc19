"""Textured mesh import: UVs in OpenGL's convention (origin bottom left) from OBJ, PLY and glTF
(whose origin is top left), and the base-colour image as the geometry's own texture."""

import json
import struct

import numpy as np
import pytest
from PIL import Image

from renderer.geometry.load import load_mesh
from renderer.scene import Geometry, Group, Scene, load_scene, save_scene
from renderer.scene.model import load_model

# a unit quad in z = 0; each corner's texture coordinate in OpenGL's convention (t up)
CORNERS = {(0.0, 0.0): (0.0, 0.0), (1.0, 0.0): (1.0, 0.0), (1.0, 1.0): (1.0, 1.0),
           (0.0, 1.0): (0.25, 0.75)}
BOTTOM_LEFT, TOP_LEFT = (0, 0, 255), (255, 0, 0)  # texel colours as the picture shows them


def _png(path):
    # as stored: row 0 is the top of the picture (red, green), row 1 the bottom (blue, white)
    Image.fromarray(np.array([[TOP_LEFT, (0, 255, 0)], [BOTTOM_LEFT, (255, 255, 255)]],
                             np.uint8)).save(path)
    return path


def _textured_obj(folder, image="tex.png"):
    _png(folder / "tex.png")
    (folder / "quad.mtl").write_text(f"newmtl skin\nKd 1 1 1\nmap_Kd {image}\n")
    (folder / "quad.obj").write_text(
        "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0.25 0.75\nusemtl skin\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")
    return folder / "quad.obj"


def _uv_by_corner(mesh):
    return {(round(float(p[0]), 6), round(float(p[1]), 6)): tuple(round(float(x), 6) for x in uv)
            for p, uv in zip(mesh.positions, mesh.uvs, strict=True)}


def _texel(image, uv):
    """The texel OpenGL samples at ``uv`` (nearest): the image rows are bottom-up."""
    x = min(int(uv[0] * image.width), image.width - 1)
    y = min(int(uv[1] * image.height), image.height - 1)
    return tuple(int(c) for c in image.pixels[y, x, :3])


def test_obj_with_map_kd_gives_uvs_as_written_and_the_image_file_as_the_own_texture(tmp_path):
    model = load_model(_textured_obj(tmp_path))
    assert _uv_by_corner(model.mesh) == CORNERS  # OBJ's vt is already OpenGL's convention
    tex = model.texture
    assert tex.image == str(tmp_path / "tex.png") and not tex.embed
    assert tex.data == (tmp_path / "tex.png").read_bytes() and tex.error is None
    img = tex.resolve()
    assert _texel(img, (0.0, 0.0)) == BOTTOM_LEFT and _texel(img, (0.0, 0.99)) == TOP_LEFT
    assert model.warnings == ()
    assert load_mesh(tmp_path / "quad.obj").uvs is not None  # load_mesh: the mesh alone


def _glb_texcoords(data: bytes) -> np.ndarray:
    (length,) = struct.unpack_from("<I", data, 12)
    tree = json.loads(data[20:20 + length])
    binary = data[20 + length + 8:]
    acc = tree["accessors"][tree["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"]]
    view = tree["bufferViews"][acc["bufferView"]]
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    return np.frombuffer(binary, np.float32, acc["count"] * 2, start).reshape(-1, 2)


def test_glb_uvs_are_flipped_from_top_left_and_the_embedded_image_is_kept_as_bytes(tmp_path):
    import trimesh

    trimesh.load(_textured_obj(tmp_path), force="scene").export(tmp_path / "quad.glb")
    raw = _glb_texcoords((tmp_path / "quad.glb").read_bytes())
    assert sorted(map(tuple, raw.round(6).tolist())) == sorted((u, 1 - v) for u, v in CORNERS.values())
    model = load_model(tmp_path / "quad.glb")
    assert _uv_by_corner(model.mesh) == CORNERS  # v = 1 - v: back to OpenGL's convention
    tex = model.texture
    assert tex.image == str(tmp_path / "quad.glb") + "#image0" and tex.embed
    img = tex.resolve()
    assert tex.error is None and _texel(img, (0.0, 0.0)) == BOTTOM_LEFT
    assert tex.data[:8] == b"\x89PNG\r\n\x1a\n"  # the file's own image bytes

    # it saves and loads: the mesh from the GLB, the texture from its embedded bytes
    (tmp_path / "tex.png").unlink()
    root = Group("Root")
    g = root.add_child(Geometry(mesh=model.mesh, source=str(tmp_path / "quad.glb"), texture=tex))
    save_scene(Scene(root), tmp_path / "s.json")
    warnings = []
    g2 = load_scene(tmp_path / "s.json", warnings=warnings).find(g.id)
    assert warnings == [] and g2.texture.data == tex.data and g2.texture.image == tex.image
    assert g2.texture.embed and g2.texture.error is None
    assert _uv_by_corner(g2.mesh) == CORNERS


def test_gltf_with_an_image_file_or_an_image_in_an_external_buffer(tmp_path):
    import trimesh

    files = trimesh.load(_textured_obj(tmp_path), force="scene").export(file_type="gltf")
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    model = load_model(tmp_path / "model.gltf")  # the image in a bufferView of a .bin file
    assert _uv_by_corner(model.mesh) == CORNERS
    assert model.texture.embed and model.texture.image.endswith("model.gltf#image0")
    assert _texel(model.texture.resolve(), (0, 0)) == BOTTOM_LEFT

    tree = json.loads(files["model.gltf"])
    tree["images"] = [{"uri": "tex.png"}]
    (tmp_path / "byfile.gltf").write_text(json.dumps(tree))
    model = load_model(tmp_path / "byfile.gltf")
    assert model.texture.image == str(tmp_path / "tex.png") and not model.texture.embed
    assert _uv_by_corner(model.mesh) == CORNERS


def test_ply_texture_coordinates_and_texture_file(tmp_path):
    _png(tmp_path / "tex.png")
    (tmp_path / "quad.ply").write_text(
        "ply\nformat ascii 1.0\ncomment TextureFile tex.png\nelement vertex 4\n"
        "property float x\nproperty float y\nproperty float z\nproperty float s\nproperty float t\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0.25 0.75\n3 0 1 2\n3 0 2 3\n")
    model = load_model(tmp_path / "quad.ply")
    assert _uv_by_corner(model.mesh) == CORNERS
    assert model.texture.image == str(tmp_path / "tex.png")


def test_a_missing_or_corrupt_image_leaves_the_mesh_untextured_with_a_note(tmp_path):
    obj = _textured_obj(tmp_path, image="gone.png")
    model = load_model(obj)  # a missing map is skipped (as before), and now said
    assert model.mesh.uvs is not None and model.texture is None
    assert len(model.warnings) == 1 and "'gone.png' does not exist" in model.warnings[0]
    _textured_obj(tmp_path)
    (tmp_path / "tex.png").write_bytes(b"\x89PNG but not really")
    model = load_model(obj)
    assert model.texture is None and len(model.warnings) == 1
    assert "quad.obj" in model.warnings[0] and "\n" not in model.warnings[0]


def test_meshes_without_uvs_have_no_texture(tmp_path):
    import trimesh

    trimesh.creation.box().export(tmp_path / "box.stl")
    model = load_model(tmp_path / "box.stl")
    assert model.mesh.uvs is None and model.texture is None and model.warnings == ()


@pytest.mark.timeout(120)
def test_frustum_render_of_a_textured_obj_textures_the_geometry(tmp_path, monkeypatch):
    import app.cli as cli

    seen = []
    monkeypatch.setattr(cli, "render_to_file", lambda scene, *a, **k: seen.append(scene) or
                        type("S", (), {"draw_calls": 1, "triangles": 2, "warnings": ()})())
    assert cli.main(["render", str(_textured_obj(tmp_path)), "-o", str(tmp_path / "o.png")]) == 0
    # (issue 12: the OBJ's material is a Material node with its map_Kd as a Texture node)
    from renderer.scene import Texture

    tex = next(n for n in seen[0].root.walk() if isinstance(n, Texture))
    assert tex.image == str(tmp_path / "tex.png")
    assert any(isinstance(n, Geometry) for n in tex.children)
