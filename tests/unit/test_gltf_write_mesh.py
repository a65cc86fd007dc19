"""OBJ/MTL, STL and PLY exports (world transforms baked) read back with trimesh, export_file's
dispatch and refusals, and ``frustum export`` on the command line."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from app.cli import main
from renderer.examples import build_example
from renderer.interchange.export import export_file
from renderer.interchange.mesh_export import drawn_instances
from renderer.scene import Geometry, Group, Material, RenderState, Scene, Switch, Texture, Transform


def _scene():
    """A shared cube under a translated, a rotated-and-scaled and a mirrored transform, and a
    hidden sphere (not exported)."""
    root = Group("Root")
    cube = Geometry("cube", "cube")
    red = root.add_child(Material("red", ambient=(0.5, 0, 0, 1), diffuse=(1.0, 0.0, 0.0, 1.0),
                                  specular=(0.2, 0.2, 0.2, 1), shininess=64.0))
    red.add_child(Transform(name="moved", translation=(5.0, 0.0, 0.0))).add_child(cube)
    red.add_child(Transform(name="turned", rotation=(0.0, 0.0, 90.0), scale=(2.0, 1.0, 1.0),
                            translation=(0.0, 4.0, 0.0))).add_child(cube)
    red.add_child(Transform(name="mirrored", scale=(-1.0, 1.0, 1.0), translation=(0, 0, -3))).add_child(cube)
    root.add_child(Geometry("sphere", "hidden", visible=False))
    return Scene(root), cube


def _expected(scene) -> np.ndarray:
    """Every drawn vertex in world coordinates, from the scene's own world matrices."""
    out = []
    for geometry, w, *_ in drawn_instances(scene):
        p = geometry.mesh.positions.astype(np.float64)
        out.append(p @ w[:3, :3].T + w[:3, 3])
    return np.concatenate(out)


def _same_points(a, b, tol=1e-5):
    a = np.unique(np.round(np.asarray(a, dtype=np.float64) / tol).astype(np.int64), axis=0)
    b = np.unique(np.round(np.asarray(b, dtype=np.float64) / tol).astype(np.int64), axis=0)
    return a.shape == b.shape and (a == b).all()


def test_drawn_instances_bake_world_matrices_and_skip_hidden():
    scene, cube = _scene()
    found = drawn_instances(scene)
    assert [g.name for g, *_ in found] == ["cube", "cube", "cube"]
    for (_g, w, mat, _t, _s), path in zip(found, scene.paths(cube), strict=True):
        assert np.allclose(w, scene.world_matrix(cube, scene.paths(cube).index(path)))
        assert mat.name == "red"


@pytest.mark.parametrize("suffix", [".stl", ".ply", ".obj"])
def test_baked_vertices_read_back(tmp_path, suffix):
    scene, _ = _scene()
    path = tmp_path / f"out{suffix}"
    export_file(scene, path)
    mesh = trimesh.load(path, force="mesh", process=False)
    assert _same_points(mesh.vertices, _expected(scene))
    assert len(mesh.faces) == 3 * 12
    # the cube at (5, 0, 0): its corners span 4.5 .. 5.5 in x
    assert mesh.bounds[1][0] == pytest.approx(5.5) and mesh.bounds[0][2] == pytest.approx(-3.5)


def test_mirrored_instance_keeps_outward_faces(tmp_path):
    scene, _ = _scene()
    path = tmp_path / "m.stl"
    export_file(scene, path)
    mesh = trimesh.load(path, force="mesh", process=True)
    parts = mesh.split(only_watertight=False)
    assert len(parts) == 3
    assert all(p.volume > 0 for p in parts)  # every cube's normals point out


def test_obj_objects_materials_and_texture(tmp_path):
    root = Group("Root")
    tex = root.add_child(Texture("bricks", image="builtin:bricks"))
    lit = tex.add_child(Material("tan", ambient=(0.4, 0.3, 0.2, 1), diffuse=(0.8, 0.6, 0.4, 0.5),
                                 specular=(0.1, 0.1, 0.1, 1), shininess=32.0))
    lit.add_child(Geometry("cube", "box"))
    flat = root.add_child(RenderState("flat", lighting=False))
    flat.add_child(Geometry("sphere", "ball", color=(0.0, 0.5, 1.0, 1.0)))
    path = tmp_path / "scene.obj"
    assert export_file(Scene(root), path) == []
    text = path.read_text()
    assert "mtllib scene.mtl" in text and "o box" in text and "o ball" in text
    mtl = (tmp_path / "scene.mtl").read_text().split("newmtl ")[1:]
    box = next(m for m in mtl if m.startswith("tan"))
    assert "Kd 0.8 0.6 0.4" in box and "Ka 0.4 0.3 0.2" in box and "Ns 250" in box
    assert "d 0.5" in box and "illum 2" in box and "map_Kd scene_bricks.png" in box
    assert (tmp_path / "scene_bricks.png").read_bytes()[:4] == b"\x89PNG"
    ball = next(m for m in mtl if m.startswith("OpenGL_default"))
    assert "illum 0" in ball and "Kd 0 0.5 1" in ball
    loaded = trimesh.load(path, process=False)
    assert len(loaded.geometry) == 2


def test_switch_draws_only_its_active_child(tmp_path):
    root = Group("Root")
    sw = root.add_child(Switch("pick", active=1))
    sw.add_child(Geometry("sphere", "not shown"))
    sw.add_child(Geometry("cube", "shown"))
    assert [g.name for g, *_ in drawn_instances(Scene(root))] == ["shown"]


def test_subtree_in_world_coordinates(tmp_path):
    scene, _ = _scene()
    moved = next(n for n in scene.nodes if n.name == "moved")
    path = tmp_path / "one.ply"
    export_file(scene, path, node=moved)
    mesh = trimesh.load(path, force="mesh", process=False)
    assert np.allclose(mesh.bounds, [[4.5, -0.5, -0.5], [5.5, 0.5, 0.5]])


def test_export_file_refusals(tmp_path):
    scene = build_example("6")
    (tmp_path / "d.obj").mkdir()
    for bad, why in [(tmp_path / "x.fbx", "must end in"), (tmp_path / "no" / "x.obj", "does not exist"),
                     (tmp_path / "d.obj", "folder"), ("", "no file name")]:
        with pytest.raises(ValueError, match=why) as exc:
            export_file(scene, bad)
        assert "\n" not in str(exc.value)
    empty = Scene(Group("Root"))
    with pytest.raises(ValueError, match="nothing"):
        export_file(empty, tmp_path / "e.stl")
    assert [p.name for p in tmp_path.iterdir()] == ["d.obj"]


def test_cli_export(tmp_path, capsys):
    out = tmp_path / "six.glb"
    assert main(["export", "example:6", "-o", str(out)]) == 0
    assert out.stat().st_size > 0 and "wrote" in capsys.readouterr().out
    obj = tmp_path / "six.obj"
    assert main(["export", "example:6", "-o", str(obj), "--node", "Primitive(SPHERE, 1.0, 36)"]) == 0
    assert trimesh.load(obj, force="mesh").vertices.shape[0] > 0
    for args, msg in [(["-o", str(tmp_path / "x.fbx")], "must end in"),
                      (["-o", str(tmp_path / "x.glb"), "--node", "nope"], "no node named 'nope'"),
                      (["-o", str(tmp_path / "missing" / "x.glb")], "does not exist")]:
        assert main(["export", "example:6", *args]) == 2
        err = capsys.readouterr().err.strip()
        assert msg in err and len(err.splitlines()) == 1
    assert main(["export", "no-such-scene.json", "-o", str(tmp_path / "y.glb")]) == 2
    assert not (tmp_path / "x.glb").exists() and not (tmp_path / "y.glb").exists()


def test_cli_export_converts_a_model_as_it_is(tmp_path, capsys):
    """``frustum export in.glb -o out.glb`` adds no framing camera or head-light (as opening the
    file to look at it does): the output has the input's nodes, and no camera or light."""
    import json
    import struct

    box = trimesh.creation.box((1.0, 1.0, 1.0))
    s = trimesh.Scene()
    s.add_geometry(box, node_name="Crate", geom_name="crate")
    src = tmp_path / "theirs.glb"
    s.export(src)
    out = tmp_path / "ours.glb"
    assert main(["export", str(src), "-o", str(out)]) == 0
    data = out.read_bytes()
    (n,) = struct.unpack_from("<I", data, 12)
    doc = json.loads(data[20:20 + n])
    assert not doc.get("cameras") and "KHR_lights_punctual" not in doc.get("extensions", {})
    assert "Crate" in [nd.get("name") for nd in doc["nodes"]]
