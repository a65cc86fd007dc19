"""OBJ/MTL import as a subtree (issue 12): one Geometry per o/g part, one shared Material per
MTL material with the MTL's values (Ka/Kd/Ks/Ns/d/Tr/illum/map_Kd), names in file order, file
safety and bad input."""

import os

import numpy as np
import pytest
from PIL import Image

from renderer.interchange.importers import import_scene
from renderer.interchange.mtl import parse_mtl, shininess_from_ns
from renderer.interchange.obj_read import obj_parts, read_obj
from renderer.interchange.result import ImportCancelled
from renderer.scene import Geometry, Material, RenderState, Texture

QUAD = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 3 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"


def _write(tmp_path, obj: str, mtl: str | None = None, image=True):
    (tmp_path / "m.obj").write_text(obj)
    if mtl is not None:
        (tmp_path / "m.mtl").write_text(mtl)
    if image:
        Image.new("RGB", (4, 4), (200, 100, 50)).save(tmp_path / "tex.png")
    return tmp_path / "m.obj"


def _kinds(node, depth=0):
    out = [(depth, node.kind, node.name)]
    for c in node.children:
        out += _kinds(c, depth + 1)
    return out


TWO = ("mtllib m.mtl\n" + QUAD + "o Left\nusemtl red\nf 1/1 2/2 3/3 4/4\n"
       "o Right\nusemtl glass\nf 5 6 7\n")
TWO_MTL = ("newmtl red\nKa 0.1 0 0\nKd 0.8 0.1 0.1\nKs 0.5 0.4 0.3\nNs 500\nillum 2\nmap_Kd tex.png\n"
           "newmtl glass\nKd 0.2 0.3 0.9\nKs 1 1 1\nd 0.25\nillum 1\n")


def test_two_objects_two_materials(tmp_path):
    got = read_obj(_write(tmp_path, TWO, TWO_MTL))
    assert _kinds(got.root) == [
        (0, "group", "m"),
        (1, "material", "red"), (2, "texture", "red texture"), (3, "geometry", "Left"),
        (1, "material", "glass"), (2, "render_state", "glass state"), (3, "geometry", "Right")]
    red, glass = got.root.children
    assert red.ambient == (0.1, 0.0, 0.0, 1.0) and red.diffuse == (0.8, 0.1, 0.1, 1.0)
    assert red.specular == (0.5, 0.4, 0.3, 1.0)
    assert red.shininess == pytest.approx(64.0)  # Ns 500 of 1000 -> 64 of 128
    tex = red.children[0]
    assert tex.image == os.path.abspath(tmp_path / "tex.png") and tex.resolve().width == 4
    left = tex.children[0]
    assert left.mesh.triangle_count == 2 and left.mesh.uvs is not None
    # d 0.25 -> diffuse alpha and a blending state; illum 1 -> no highlight
    assert glass.diffuse == (0.2, 0.3, 0.9, 0.25) and glass.specular == (0.0, 0.0, 0.0, 1.0)
    state = glass.children[0]
    assert state.overrides() == {"blend": True, "blend_src": "src_alpha",
                                 "blend_dst": "one_minus_src_alpha", "depth_write": False}
    s = got.summary
    assert (s.nodes, s.meshes, s.triangles, s.materials, s.textures) == (7, 2, 3, 2, 1)
    assert got.warnings == () and s.approximated == ()


def test_shared_material_is_one_node(tmp_path):
    obj = ("mtllib m.mtl\n" + QUAD + "o A\nusemtl red\nf 1 2 3\ng B\nf 1 3 4\no C\nusemtl blue\n"
           "f 5 6 7\nusemtl red\nf 4 5 6\n")
    mtl = "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n"
    got = read_obj(_write(tmp_path, obj, mtl, image=False))
    mats = [n for n in got.root.children if isinstance(n, Material)]
    assert [m.name for m in mats] == ["red", "blue"]
    # parts in file order under the material they use; C's two materials give two Geometries
    assert [g.name for g in mats[0].children] == ["A", "B", "C"]
    assert [g.name for g in mats[1].children] == ["C"]
    assert got.summary.meshes == 4 and got.summary.materials == 2


def test_tr_illum0_and_defaults(tmp_path):
    obj = "mtllib m.mtl\n" + QUAD + "usemtl flat\nf 1 2 3\nusemtl plain\nf 5 6 7\n"
    mtl = "newmtl flat\nKd 0.5 0.6 0.7\nTr 0.75\nillum 0\nnewmtl plain\n"
    got = read_obj(_write(tmp_path, obj, mtl, image=False))
    flat, plain = got.root.children
    assert flat.diffuse[3] == pytest.approx(0.25)  # Tr is 1 - d
    state = flat.children[0]
    assert isinstance(state, RenderState) and state.lighting is False and state.blend is True
    geo = state.children[0]
    assert geo.color == pytest.approx((0.5, 0.6, 0.7, 0.25))  # unlit: drawn in Kd
    # what the library does not say is OpenGL's default material
    assert plain.values() == Material.opengl_default().values()[:4] + (0.0,)
    assert isinstance(plain.children[0], Geometry)


def test_ns_mapping_and_parse():
    assert shininess_from_ns(0) == 0 and shininess_from_ns(1000) == 128
    assert shininess_from_ns(5000) == 128 and shininess_from_ns(-3) == 0
    mats = parse_mtl("newmtl a b\nKd 0.5\nd -halo 0.3\nKs x y z\nillum 7\nmap_Kd -s 2 2 1 my tex.png\n"
                     "map_Bump n.png\n")
    a = mats["a b"]
    assert a.colour("Kd") == (0.5, 0.5, 0.5) and a.d == 0.3 and a.illum == 7
    assert a.map_candidates() == ["-s 2 2 1 my tex.png", "tex.png"]
    assert any("Ks" in n for n in a.notes) and any("map_Bump" in n for n in a.notes)
    assert any("map_Kd options -s" in n for n in a.notes)


def test_approximations_and_warnings(tmp_path):
    obj = "mtllib m.mtl\nmtllib gone.mtl\n" + QUAD + "usemtl glassy\nf 1 2 3\nusemtl nowhere\nf 5 6 7\n"
    mtl = "newmtl glassy\nillum 7\nmap_Kd missing.png\nbump b.png\n"
    got = read_obj(_write(tmp_path, obj, mtl, image=False))
    assert any("illum 7 is drawn as illum 2" in a for a in got.summary.approximated)
    assert any("bump is not imported" in a for a in got.summary.approximated)
    text = "\n".join(got.warnings)
    assert "'gone.mtl' does not exist" in text
    assert "missing.png" in text and "'nowhere' is not defined" in text
    assert [n.name for n in got.root.children] == ["glassy", "nowhere"]
    assert all("\n" not in w for w in got.warnings)


def test_faces_before_any_statement_and_groups(tmp_path):
    obj = QUAD + "f 1 2 3\ng wheel\nf 5 6 7\ng\nf 1 3 4\n"
    got = read_obj(_write(tmp_path, obj, image=False))
    # a "g" with no name goes back to the object (here none: the file's name)
    assert [g.name for g in got.root.children] == ["m", "wheel"]
    assert [g.mesh.triangle_count for g in got.root.children] == [2, 1]


def test_parts_rewrite_keeps_names_with_underscores():
    text, parts = obj_parts(b"o my_obj\r\nusemtl a_b\nf 1 2 3\ng g_1\nf 1 2 3\n")
    assert parts == [(None, None), ("my_obj", None), ("my_obj", "a_b"), ("g_1", "a_b")]
    assert b"usemtl" not in text and text.count(b"\no P") == 3


def test_vertices_match_file(tmp_path):
    got = read_obj(_write(tmp_path, "v 0 0 0\nv 2 0 0\nv 0 3 0\no T\nf 1 2 3\n", image=False))
    pos = got.root.children[0].mesh.positions
    assert np.allclose(np.sort(pos, axis=0), np.sort(np.array([[0, 0, 0], [2, 0, 0], [0, 3, 0]]), axis=0))


def test_bad_input_is_one_line(tmp_path):
    p = _write(tmp_path, "v 0 0 0\nv 1 0 0\no A\nf 1 2 9\n", image=False)
    with pytest.raises(ValueError, match=r"'m\.obj'") as e:
        read_obj(p)
    assert "\n" not in str(e.value)
    (tmp_path / "e.obj").write_text("# nothing\n")
    with pytest.raises(ValueError, match="contains no triangles|cannot read"):
        read_obj(tmp_path / "e.obj")
    os.mkfifo(tmp_path / "f.obj")
    with pytest.raises(ValueError, match="FIFO"):
        read_obj(tmp_path / "f.obj")
    with pytest.raises(ValueError, match="unknown type .xyz"):
        import_scene(tmp_path / "a.xyz")


def test_material_library_outside_the_folder_is_refused(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "evil.mtl").write_text("newmtl x\nKd 1 0 0\n")
    (tmp_path / "sub" / "m.obj").write_text("mtllib ../evil.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                            "usemtl x\nf 1 2 3\n")
    with pytest.raises(ValueError, match="outside the folder"):
        read_obj(tmp_path / "sub" / "m.obj")


def test_cancel_and_progress(tmp_path):
    p = _write(tmp_path, TWO, TWO_MTL)
    seen = []
    read_obj(p, progress=seen.append)
    assert seen[-1] == 1.0 and seen == sorted(seen)
    with pytest.raises(ImportCancelled):
        read_obj(p, cancelled=lambda: True)


def test_dispatch_obj(tmp_path):
    got = import_scene(_write(tmp_path, TWO, TWO_MTL))
    assert got.root.name == "m" and got.summary.meshes == 2
    assert isinstance(got.root.children[0].children[0], Texture)


def test_an_imported_obj_saves_and_loads(tmp_path):
    from renderer.scene import Group, Scene, load_scene, save_scene

    got = read_obj(_write(tmp_path, TWO, TWO_MTL))
    scene = Scene(Group("Root", children=[got.root]))
    save_scene(scene, tmp_path / "saved.json")
    again = load_scene(tmp_path / "saved.json")
    assert _kinds(again.root) == _kinds(scene.root)
    for a, b in zip(scene.root.walk(), again.root.walk(), strict=True):
        if isinstance(a, Material):
            assert a.values() == b.values()
        if isinstance(a, Geometry):
            assert np.array_equal(a.mesh.positions, b.mesh.positions) and a.source is None
        if isinstance(a, RenderState):
            assert a.overrides() == b.overrides()
        if isinstance(a, Texture):
            assert b.image == a.image and b.resolve().width == 4
