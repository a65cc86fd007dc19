"""Issue 12's round trips: every built-in example exported to glTF and imported back has the
same structure (node kinds, names, sharing) and renders within 2/255 on at least 99% of the
pixels of the original, through the original's camera."""

from __future__ import annotations

import numpy as np
import pytest

from renderer.examples import EXAMPLES, build_example
from renderer.interchange.gltf_read import read_gltf
from renderer.interchange.gltf_write import write_gltf
from renderer.scene import Group, RenderState, Scene
from renderer.view import scene_camera_matrices

# what glTF (and our extras) cannot carry, by example: the look may differ there
NOT_CARRIED: dict[str, str] = {}


def _shape(nodes, seen=None, ids=None):
    """A nested description of ``nodes``: (kind, name, children), with a node met again (a DAG
    instance) described by the index it was first given."""
    seen = {} if seen is None else seen
    out = []
    for n in nodes:
        if n.id in seen:
            out.append(("shared", seen[n.id]))
            continue
        seen[n.id] = len(seen)
        out.append((n.kind, n.name, _shape(n.children, seen)))
    return out


def _roundtrip(scene, tmp_path, suffix):
    path = tmp_path / f"scene{suffix}"
    write_gltf(scene, path)
    imported = read_gltf(path)
    settings = RenderState.defaults()
    for k, v in imported.settings.items():
        setattr(settings, k, v)
    back = Scene(Group("root", children=list(imported.root.children)), settings=settings)
    return back, imported


def _close(a, b):
    diff = np.abs(a - b).max(axis=2)
    return float((diff <= 2).mean())


@pytest.mark.parametrize("key", sorted(EXAMPLES))
def test_every_example_comes_back_with_its_structure_and_look(key, tmp_path, draw):
    scene = build_example(key)
    scene.seek(0.0)
    back, imported = _roundtrip(scene, tmp_path, ".glb")
    assert _shape(back.root.children) == _shape(scene.root.children)
    view, proj = scene_camera_matrices(scene, 1.0)
    want = draw(scene, view, proj)
    got = draw(back, view, proj)
    if key in NOT_CARRIED:
        pytest.skip(NOT_CARRIED[key])
    assert _close(got, want) >= 0.99, key


def test_a_gltf_with_separate_files_comes_back_the_same(tmp_path, draw):
    scene = build_example("textured-model")
    back, _ = _roundtrip(scene, tmp_path, ".gltf")
    assert (tmp_path / "scene.bin").exists()
    view, proj = scene_camera_matrices(scene, 1.0)
    assert _close(draw(back, view, proj), draw(scene, view, proj)) >= 0.99


def _trimesh_models():
    """glTF files written by another tool: trimesh's exporter, with a hierarchy, one mesh
    instanced twice, PBR materials, vertex colours and a texture."""
    import trimesh
    from PIL import Image

    box = trimesh.creation.box((1.0, 1.0, 1.0))
    box.visual = trimesh.visual.TextureVisuals(
        uv=np.c_[box.vertices[:, 0] + 0.5, box.vertices[:, 1] + 0.5],
        material=trimesh.visual.material.PBRMaterial(
            baseColorTexture=Image.fromarray(
                (np.indices((8, 8)).sum(axis=0) % 2 * 255).astype(np.uint8)).convert("RGB"),
            metallicFactor=0.0, roughnessFactor=0.6))
    ball = trimesh.creation.icosphere(subdivisions=2, radius=0.6)
    ball.visual = trimesh.visual.TextureVisuals(material=trimesh.visual.material.PBRMaterial(
        baseColorFactor=(200, 40, 40, 255), metallicFactor=0.2, roughnessFactor=0.4))
    cone = trimesh.creation.cone(0.4, 1.0)
    cone.visual.vertex_colors = np.c_[(cone.vertices[:, :3] + 1) * 120, np.full(len(cone.vertices), 255)]
    s = trimesh.Scene()
    s.add_geometry(box, node_name="crate", geom_name="box",
                   transform=trimesh.transformations.translation_matrix((-1.2, 0, 0)))
    s.add_geometry(ball, node_name="ball_a", geom_name="ball",
                   transform=trimesh.transformations.translation_matrix((1.2, 0, 0)))
    s.add_geometry(ball, node_name="ball_b", geom_name="ball", parent_node_name="ball_a",
                   transform=trimesh.transformations.translation_matrix((0, 1.2, 0)))
    s.add_geometry(cone, node_name="cone", geom_name="cone",
                   transform=trimesh.transformations.rotation_matrix(0.5, (1, 0, 0)))
    return {"trimesh-scene": s}


@pytest.mark.parametrize("name", ["trimesh-scene"])
def test_another_tools_gltf_survives_our_export_and_import(name, tmp_path, draw):
    first_path = tmp_path / "theirs.glb"
    _trimesh_models()[name].export(first_path)
    first = read_gltf(first_path)
    a = Scene(Group("root", children=list(first.root.children)))
    kinds = [n.kind for n in a.nodes]
    assert kinds.count("geometry") == 4 and kinds.count("transform") == 4  # ball_b under ball_a
    back, _ = _roundtrip(a, tmp_path, ".glb")
    assert _shape(back.root.children) == _shape(a.root.children)
    view, proj = scene_camera_matrices(a, 1.0)
    assert _close(draw(back, view, proj), draw(a, view, proj)) >= 0.99
