"""OBJ export names: OBJ and MTL split lines on whitespace, so a space in the file name or a
tab/newline in a material name must not break ``mtllib`` or add an MTL line; OBJ objects are
named after a named Transform whose only child is the geometry (as Blender does)."""

import numpy as np

from renderer.interchange.export import export_file
from renderer.interchange.obj_read import read_obj
from renderer.scene import Geometry, Group, Material, Scene, Texture, Transform


def _objects(path):
    return [line[2:] for line in path.read_text().splitlines() if line.startswith("o ")]


def _materials(root):
    out, stack = [], [root]
    while stack:
        n = stack.pop()
        if isinstance(n, Material):
            out.append(n)
        stack.extend(n.children)
    return out


def test_a_space_in_the_file_name_and_control_characters_in_a_material_name(tmp_path):
    root = Group("root")
    m = root.add_child(Material("a\tb\nKd 1 0 0", diffuse=(0.0, 0.0, 1.0, 1.0)))
    t = m.add_child(Texture("tex", image="builtin:checkerboard"))
    t.add_child(Geometry("cube", "cube"))
    path = tmp_path / "my model.obj"
    export_file(Scene(root), path)
    lines = path.read_text().splitlines()
    assert lines[1] == "mtllib my_model.mtl"
    mtl = (tmp_path / "my_model.mtl").read_text().splitlines()
    assert [x for x in mtl if x.startswith("Kd")] == ["Kd 0 0 1"]
    assert "newmtl a_b_Kd_1_0_0_0" in mtl
    assert "map_Kd my_model_checkerboard.png" in mtl
    assert (tmp_path / "my_model_checkerboard.png").is_file()
    back = read_obj(path)
    mats = _materials(back.root)
    assert len(mats) == 1 and np.allclose(mats[0].diffuse[:3], (0.0, 0.0, 1.0))
    assert back.summary.line().endswith("1 material, 1 texture")


def test_objects_are_named_after_a_transform_whose_only_child_is_the_geometry(tmp_path):
    root = Group("root")
    lamp = root.add_child(Transform(name="Desk lamp", translation=(1.0, 0.0, 0.0)))
    cube = lamp.add_child(Geometry("cube", "shade"))
    pair = root.add_child(Transform(name="Pair", translation=(0.0, 2.0, 0.0)))
    pair.add_child(Geometry("sphere", "left"))
    pair.add_child(Geometry("cube", "right"))
    plain = root.add_child(Transform(translation=(0.0, 0.0, 3.0)))  # unnamed: "Transform"
    plain.add_child(Geometry("cone", "cone"))
    again = root.add_child(Transform(translation=(5.0, 0.0, 0.0)))
    again.add_child(lamp)  # the lamp drawn a second time
    path = tmp_path / "names.obj"
    export_file(Scene(root), path)
    assert _objects(path) == ["Desk_lamp", "left", "right", "cone", "Desk_lamp#2"]
    assert cube.name == "shade"
