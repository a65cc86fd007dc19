"""``frustum export-mesh``: a CSG node's result (or any geometry's mesh) written as a mesh file."""

from __future__ import annotations

import pytest
import trimesh

from app.cli import main
from renderer.examples import build_example
from renderer.scene import CSG, Geometry, Group, Scene, save_scene
from renderer.scene.csg import mesh_volume


def test_export_mesh_of_the_example_is_watertight_with_the_result_volume(tmp_path, capsys):
    out = tmp_path / "csg.stl"
    assert main(["export-mesh", "example:csg", "--node", "(A - B) U (C n D)", "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    m = trimesh.load(out, force="mesh")
    top = next(n for n in build_example("csg").nodes if isinstance(n, CSG) and n.operation == "union")
    assert m.is_watertight
    assert m.volume == pytest.approx(mesh_volume(top.mesh), rel=1e-5)


def test_export_mesh_world_coordinates_move_the_mesh(tmp_path):
    out = tmp_path / "cd.ply"
    assert main(["export-mesh", "example:csg", "--node", "C n D", "-o", str(out), "--world"]) == 0
    m = trimesh.load(out, force="mesh")
    assert m.bounds[:, 0].mean() == pytest.approx(1.7, abs=1e-3)  # under "C n D at (1.7, 0, 0)"


@pytest.mark.parametrize("args, message", [
    (["--node", "Nope", "-o", "{d}/x.stl"], "no node named 'Nope'"),
    (["--node", "Camera", "-o", "{d}/x.stl"], "is a camera, not a geometry"),
    (["--node", "A - B", "-o", "{d}/x.txt"], "must end in .stl, .obj, .ply"),
    (["--node", "A - B", "-o", "{d}/missing/x.stl"], "does not exist"),
])
def test_export_mesh_bad_input_is_one_line_and_status_2(tmp_path, capsys, args, message):
    args = [a.format(d=tmp_path) for a in args]
    assert main(["export-mesh", "example:csg", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_export_mesh_of_a_refused_csg_says_why(tmp_path, capsys):
    root = Group("Root")
    root.add_child(CSG("union", "Body", children=[Geometry("plane", "Floor")]))
    save_scene(Scene(root), tmp_path / "s.json")
    out = tmp_path / "b.stl"
    assert main(["export-mesh", str(tmp_path / "s.json"), "--node", "Body", "-o", str(out)]) == 2
    assert "CSG 'Body': operand 'Floor' is not a closed manifold solid" in capsys.readouterr().err
    assert not (tmp_path / "b.stl").exists()
