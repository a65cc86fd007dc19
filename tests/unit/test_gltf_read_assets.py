"""glTF import of whole assets: files trimesh writes, and a multi-node, shared-mesh, textured,
lit, camera'd asset, which then saves and loads as a Frustum scene.

(The installed trimesh package bundles no .gltf/.glb sample models, so trimesh's exporter
stands in as the independent writer.)"""

import math

import numpy as np
import pygltflib
import pytest
import trimesh
from gltf_assets import QUAD, QUAD_TRIS, QUAD_UV, GltfBuilder, png_bytes

from renderer.interchange.gltf_read import read_gltf
from renderer.scene import Camera, Geometry, Light, Scene, Transform, load_scene, save_scene
from renderer.scene.model import load_model


def _by_position(mesh):
    pairs = zip(mesh.positions, mesh.uvs, strict=True)
    return {tuple(np.round(p, 5)): tuple(np.round(uv, 5)) for p, uv in pairs}


def test_a_scene_trimesh_wrote_keeps_its_nodes_transforms_and_vertices(tmp_path):
    s = trimesh.Scene()
    box = trimesh.creation.box(extents=(1, 2, 3))
    ball = trimesh.creation.icosphere(subdivisions=1)
    s.add_geometry(box, node_name="left", geom_name="box",
                   transform=trimesh.transformations.translation_matrix([2, 0, 0]))
    spin = trimesh.transformations.rotation_matrix(math.pi / 3, [0, 1, 0])
    s.add_geometry(ball, node_name="ball", geom_name="ball", parent_node_name="left", transform=spin)
    s.export(tmp_path / "tm.glb")
    r = read_gltf(tmp_path / "tm.glb")
    (left,) = [n for n in r.root.walk() if isinstance(n, Transform) and n.name == "left"]
    (ballt,) = [n for n in r.root.walk() if isinstance(n, Transform) and n.name == "ball"]
    assert ballt in left.children
    np.testing.assert_allclose(left.matrix, trimesh.transformations.translation_matrix([2, 0, 0]), atol=1e-6)
    np.testing.assert_allclose(ballt.matrix, spin, atol=1e-6)
    geos = {g.name: g.base_mesh for g in r.root.walk() if isinstance(g, Geometry)}
    assert geos["box"].triangle_count == 12 and geos["ball"].triangle_count == len(ball.faces)
    np.testing.assert_allclose(np.sort(geos["ball"].positions, 0), np.sort(ball.vertices, 0), atol=1e-6)
    assert r.summary.meshes == 2 and r.summary.triangles == 12 + len(ball.faces)


def test_texture_coordinates_agree_with_the_single_mesh_import(tmp_path):
    # a textured quad written by trimesh: the old path (trimesh's reader, load_model) and this
    # one must give every vertex the same (s, t) and the same image
    img = png_bytes([[(255, 0, 0), (0, 255, 0)], [(0, 0, 255), (255, 255, 255)]])
    (tmp_path / "tex.png").write_bytes(img)
    (tmp_path / "q.mtl").write_text("newmtl skin\nKd 1 1 1\nmap_Kd tex.png\n")
    (tmp_path / "q.obj").write_text("mtllib q.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0.25 0.75\nusemtl skin\n"
                                    "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")
    trimesh.load(tmp_path / "q.obj", force="scene").export(tmp_path / "q.glb")
    old = load_model(tmp_path / "q.glb")
    (g,) = [n for n in read_gltf(tmp_path / "q.glb").root.walk() if isinstance(n, Geometry)]
    assert _by_position(g.base_mesh) == _by_position(old.mesh)
    assert _by_position(g.base_mesh)[(0.0, 1.0, 0.0)] == (0.25, 0.75)  # the OBJ's own vt
    assert g.texture.image == old.texture.image and g.texture.data == old.texture.data
    np.testing.assert_array_equal(g.texture.resolve().pixels, old.texture.resolve().pixels)


def _asset(tmp_path):
    b = GltfBuilder()
    uv = b.accessor(QUAD_UV)
    b.image(png_bytes([[(255, 0, 0), (0, 255, 0)], [(0, 0, 255), (255, 255, 255)]]), name="tiles")
    b.gltf.textures.append(pygltflib.Texture(source=0))
    b.gltf.materials += [
        pygltflib.Material(name="tiled", pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(
            baseColorTexture=pygltflib.TextureInfo(index=0))),
        pygltflib.Material(name="glass", alphaMode="BLEND",
                           pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(
                               baseColorFactor=[0.2, 0.4, 1.0, 0.5]))]
    floor = b.mesh(QUAD, QUAD_TRIS, name="floor", material=0, TEXCOORD_0=uv)
    pane = b.mesh(QUAD, QUAD_TRIS, name="pane", material=1)
    panes = [b.node(name=f"pane {i}", mesh=pane, translation=[i, 0, 1]) for i in range(3)]
    b.gltf.cameras.append(pygltflib.Camera(type="perspective", perspective=pygltflib.Perspective(
        yfov=0.8, znear=0.1, zfar=100), name="main"))
    b.gltf.extensions = {"KHR_lights_punctual": {"lights": [{"type": "directional", "name": "sun"},
                                                            {"type": "point", "name": "lamp"}]}}
    b.gltf.extensionsUsed = ["KHR_lights_punctual"]
    sun = b.node(name="sun", rotation=[-0.3826834, 0, 0, 0.9238795],
                 extensions={"KHR_lights_punctual": {"light": 0}})
    cam = b.node(name="camera", camera=0, translation=[0, 1, 6],
                 extensions={"KHR_lights_punctual": {"light": 1}})
    room = b.node(name="room", children=[b.node(name="floor", mesh=floor), *panes])
    b.scene(room, sun, cam)
    return b.save(tmp_path / "room.glb")


def test_a_multi_node_shared_textured_lit_camerad_asset(tmp_path):
    r = read_gltf(_asset(tmp_path))
    s = r.summary
    assert (s.meshes, s.triangles, s.materials, s.textures, s.lights, s.cameras) == (2, 4, 2, 1, 2, 1)
    # the light first; the node "sun" only placed it: no empty Transform is left behind
    assert [n.name for n in r.root.children] == ["sun", "room", "camera"]
    (sun,) = [n for n in r.root.children if isinstance(n, Light)]
    assert sun.light_kind == "directional"
    (camera,) = r.cameras
    assert camera.name == "main" and [c.name for c in camera.children] == ["lamp"]
    pane_geos = {id(n) for n in r.root.walk() if isinstance(n, Geometry) and n.name == "pane"}
    assert len(pane_geos) == 1
    (pane,) = [n for n in r.root.walk() if isinstance(n, Geometry) and n.name == "pane"]
    assert len(pane.parents[0].parents) == 3 and pane.parents[0].blend is True
    assert pane.material.diffuse[3] == pytest.approx(0.5)
    assert "metallic-roughness materials shown as Blinn-Phong (the Material panel shows their " \
        "glTF values; export writes them back while unedited)" \
        in s.approximated


def test_the_imported_asset_saves_and_loads_as_a_frustum_scene(tmp_path):
    r = read_gltf(_asset(tmp_path))
    scene = Scene(r.root)
    save_scene(scene, tmp_path / "room.json")
    back = load_scene(tmp_path / "room.json")

    def outline(root):
        return sorted((type(n).__name__, n.name, n.id, len(n.parents)) for n in root.walk())

    assert outline(back.root) == outline(scene.root)
    (floor,) = [n for n in back.root.walk() if isinstance(n, Geometry) and n.name == "floor"]
    assert floor.texture.embed and floor.texture.error is None
    assert floor.texture.data == next(n for n in r.root.walk() if getattr(n, "name", "") == "floor"
                                      and isinstance(n, Geometry)).texture.data
    assert isinstance(next(n for n in back.root.walk() if isinstance(n, Camera)), Camera)
