"""STL/PLY/OFF import as one Geometry; 3MF multi-object files as subtrees through trimesh's scene
graph (names, transforms, one shared Geometry for a mesh placed twice); the dispatch."""

import numpy as np
import pytest
import trimesh

from renderer.interchange.importers import import_scene
from renderer.scene import Geometry, Group, Scene, Transform


def _three_mf(tmp_path):
    s = trimesh.Scene()
    s.add_geometry(trimesh.creation.box(), node_name="Box", geom_name="boxmesh",
                   transform=trimesh.transformations.translation_matrix([2, 0, 0]))
    s.add_geometry(trimesh.creation.icosphere(), node_name="Ball", geom_name="ballmesh")
    s.graph.update(frame_to="Box2", frame_from=s.graph.base_frame, geometry="boxmesh",
                   matrix=trimesh.transformations.translation_matrix([-2, 0, 0]))
    path = tmp_path / "multi.3mf"
    path.write_bytes(trimesh.exchange.threemf.export_3MF(s))
    return path


def test_3mf_multi_object_subtree(tmp_path):
    got = import_scene(_three_mf(tmp_path))
    root = got.root
    assert isinstance(root, Group) and root.name == "multi"
    names = [(n.kind, n.name) for n in root.children]
    assert names == [("transform", "Box"), ("geometry", "Ball"), ("transform", "Box2")]
    box, ball, box2 = root.children
    assert np.allclose(box.matrix[:3, 3], [2, 0, 0]) and np.allclose(box2.matrix[:3, 3], [-2, 0, 0])
    # the mesh placed twice is one Geometry with two parents
    assert box.children[0] is box2.children[0] and len(box.children[0].parents) == 2
    assert box.children[0].name == "boxmesh" and box.children[0].mesh.triangle_count == 12
    s = got.summary
    assert (s.meshes, s.triangles, s.nodes) == (2, 12 + 1280, 5)
    # world placement as the file says: the scene's bounds span both boxes
    scene = Scene(Group("Root", children=[root]))
    lo, hi = scene.bounds()
    assert np.allclose(lo[0], -2.5) and np.allclose(hi[0], 2.5)


@pytest.mark.parametrize("suffix", [".stl", ".ply", ".off"])
def test_single_mesh_formats(tmp_path, suffix):
    path = tmp_path / f"box{suffix}"
    data = trimesh.creation.box().export(file_type=suffix[1:])
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    got = import_scene(path)
    (geo,) = got.root.children
    assert isinstance(geo, Geometry) and geo.name == "box" and geo.mesh.triangle_count == 12
    assert geo.source == str(path.resolve())
    assert got.summary.meshes == 1 and got.summary.triangles == 12


def test_dae_through_the_scene_graph(tmp_path):
    path = tmp_path / "box.dae"
    path.write_bytes(trimesh.creation.box().export(file_type="dae"))
    got = import_scene(path)
    geos = [n for n in got.root.walk() if isinstance(n, Geometry)]
    assert len(geos) == 1 and geos[0].mesh.triangle_count == 12


def test_bad_3mf_is_one_line(tmp_path):
    path = tmp_path / "bad.3mf"
    path.write_bytes(b"not a zip at all")
    with pytest.raises(ValueError, match=r"'bad\.3mf' is not a valid zip") as e:
        import_scene(path)
    assert "\n" not in str(e.value)


def test_transform_is_exact(tmp_path):
    m = trimesh.transformations.rotation_matrix(0.3, [0, 1, 0]) @ np.diag([2.0, 1, 1, 1])
    s = trimesh.Scene()
    s.add_geometry(trimesh.creation.box(), node_name="Turned", geom_name="b", transform=m)
    path = tmp_path / "t.3mf"
    path.write_bytes(trimesh.exchange.threemf.export_3MF(s))
    (node,) = import_scene(path).root.children
    assert isinstance(node, Transform) and np.allclose(node.matrix, m)


def test_dae_material_by_the_gltf_rule(tmp_path):
    from renderer.interchange.pbr import material_from_gltf

    box = trimesh.creation.box()
    box.visual = trimesh.visual.TextureVisuals(material=trimesh.visual.material.PBRMaterial(
        baseColorFactor=[200, 30, 30, 255], roughnessFactor=0.5))
    path = tmp_path / "red.dae"
    path.write_bytes(box.export(file_type="dae"))
    (geo,) = [n for n in import_scene(path).root.walk() if isinstance(n, Geometry)]
    mat = geo.material
    assert mat.diffuse[:3] == pytest.approx((200 / 255, 30 / 255, 30 / 255))
    # the same material as a glTF with these factors (trimesh hands a DAE effect over as one)
    want = material_from_gltf({"pbrMetallicRoughness": {
        "baseColorFactor": [200 / 255, 30 / 255, 30 / 255, 1.0], "metallicFactor": 0.0,
        "roughnessFactor": 0.5}}, "x")
    for got, expected in zip(mat.values(), want.values(), strict=True):
        assert np.allclose(got, expected, atol=1e-6)
