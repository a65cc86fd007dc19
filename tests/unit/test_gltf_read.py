"""glTF import: hierarchy, transforms, shared meshes, primitives and their attributes."""

import math

import numpy as np
import pygltflib
import pytest
from gltf_assets import QUAD, QUAD_TRIS, QUAD_UV, GltfBuilder

from renderer.interchange.gltf_lead import ImportCancelled
from renderer.interchange.gltf_read import read_gltf
from renderer.scene import Camera, Geometry, Group, RenderState, Scene, Transform, load_scene, save_scene


def _world(node_path):
    m = np.eye(4)
    for n in node_path:
        m = m @ n.local_matrix
    return m


def _trs(t, q, s):
    from renderer.math.quat import Quat

    m = Quat(*q).matrix()
    m[:3, :3] *= s
    m[:3, 3] = t
    return m


def test_hierarchy_names_trs_and_matrix_transforms_are_exact(tmp_path):
    b = GltfBuilder()
    m = b.mesh(QUAD, QUAD_TRIS, name="quad")
    q = [0.1825742, 0.3651484, 0.5477226, 0.7302967]  # a general rotation (unit)
    leaf = b.node(name="leaf", mesh=m, translation=[1, 2, 3], rotation=q, scale=[2, 3, 4])
    gimbal = b.node(rotation=[0, math.sin(math.pi / 4), 0, math.cos(math.pi / 4)])  # 90 deg about y
    raw = np.array([[1, 0, 0, 5], [0, 0, -1, 6], [0, 1, 0, 7], [0, 0, 0, 1.0]])
    top = b.node(name="top", children=[leaf, gimbal], matrix=raw.T.reshape(-1).tolist())
    b.scene(top)
    r = read_gltf(b.save(tmp_path / "h.glb"))
    assert isinstance(r.root, Group) and r.root.name == "h"
    (t,) = r.root.children
    assert isinstance(t, Transform) and t.name == "top" and t.mode == "matrix"
    np.testing.assert_array_equal(t.matrix, raw)
    lt, gt = t.children
    assert (lt.name, gt.name) == ("leaf", "node 1")  # unnamed nodes: "node N"
    assert lt.mode == "components" and lt.translation == (1.0, 2.0, 3.0) and lt.scale == (2.0, 3.0, 4.0)
    np.testing.assert_allclose(lt.matrix, _trs([1, 2, 3], q, [2, 3, 4]), atol=1e-12)
    np.testing.assert_allclose(gt.matrix, _trs([0, 0, 0], [0, 0.70710678, 0, 0.70710678], [1, 1, 1]),
                               atol=1e-7)
    (geo,) = lt.children
    assert isinstance(geo, RenderState) and geo.cull == "back"  # no material: single-sided
    (geo,) = geo.children
    assert isinstance(geo, Geometry) and geo.name == "quad" and geo.mesh.triangle_count == 2
    corner = [1, 1, 0, 1]
    np.testing.assert_allclose(_world([t, lt]) @ corner, raw @ _trs([1, 2, 3], q, [2, 3, 4]) @ corner)


def test_a_mesh_used_by_several_nodes_is_one_shared_node(tmp_path):
    b = GltfBuilder()
    m = b.mesh(QUAD, QUAD_TRIS, name="wheel", material=0)
    b.gltf.materials.append(pygltflib.Material(name="rubber", doubleSided=True))
    kids = [b.node(name=f"w{i}", mesh=m, translation=[i, 0, 0]) for i in range(4)]
    b.scene(b.node(name="car", children=kids))
    r = read_gltf(b.save(tmp_path / "car.gltf"))
    (car,) = r.root.children
    shared = {id(w.children[0]) for w in car.children}
    assert len(shared) == 1
    node = car.children[0].children[0]
    assert isinstance(node, RenderState) and node.two_sided and node.cull == "none"
    assert len(node.parents) == 4 and node.children[0].material.name == "rubber"
    assert r.summary.meshes == 1 and r.summary.triangles == 2 and r.summary.materials == 1


def test_primitive_modes_expand_as_opengl_orders_them(tmp_path):
    b = GltfBuilder()
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 0, 0]], np.float32)
    prims = [b.primitive(pts, mode=mode) for mode in range(7)]
    prims.append(b.primitive(pts, [4, 3, 2, 1], mode=5))  # indexed strip
    b.gltf.meshes.append(pygltflib.Mesh(name="modes", primitives=prims))
    b.scene(b.node(mesh=0))
    r = read_gltf(b.save(tmp_path / "m.glb"))
    group = r.root.children[0].children[0]
    assert isinstance(group, Group) and group.name == "modes"
    meshes = []
    for c in group.children:
        meshes += [k.base_mesh for k in c.children] if isinstance(c, RenderState) else [c.base_mesh]
    assert [m.mode for m in meshes] == ["points", "lines", "lines", "lines", "triangles",
                                        "triangles", "triangles", "triangles"]
    assert meshes[0].indices.tolist() == [[0], [1], [2], [3], [4]]
    assert meshes[1].indices.tolist() == [[0, 1], [2, 3]]
    assert meshes[2].indices.tolist() == [[0, 1], [1, 2], [2, 3], [3, 4], [4, 0]]  # loop
    assert meshes[3].indices.tolist() == [[0, 1], [1, 2], [2, 3], [3, 4]]
    assert meshes[4].indices.tolist() == [[0, 1, 2]]
    assert meshes[5].indices.tolist() == [[0, 1, 2], [2, 1, 3], [2, 3, 4]]  # odd ones (i+1, i, i+2)
    assert meshes[6].indices.tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4]]
    assert meshes[7].indices.tolist() == [[4, 3, 2], [2, 3, 1]]
    # one RenderState for the 4 face primitives; lines and points have no faces to cull
    assert [isinstance(c, RenderState) for c in group.children] == [False] * 4 + [True]
    assert len(group.children[4].children) == 4 and group.children[4].cull == "back"


def test_attributes_colours_uvs_normals_tangents_strides_normalized_and_sparse(tmp_path):
    b = GltfBuilder()
    # interleaved position + normal, one bufferView with byteStride 24
    inter = np.hstack([QUAD, np.tile([0, 0, 1], (4, 1)).astype(np.float32)])
    v = b.view(inter.tobytes(), stride=24)
    pos = b.accessor(QUAD, view=v, offset=0)
    nrm = b.accessor(QUAD, view=v, offset=12)  # (the dtype and shape only; data from the view)
    uv = b.accessor(np.round(QUAD_UV * 65535).astype(np.uint16), normalized=True)
    col = b.accessor(np.array([[255, 0, 0, 255], [0, 255, 0, 128], [0, 0, 255, 0], [255, 255, 255, 255]],
                              np.uint8), normalized=True)
    tan = b.accessor(np.array([[1, 0, 0, 1], [1, 0, 0, -1], [1, 0, 0, 1], [1, 0, 0, 1]], np.float32))
    idx = b.accessor(np.array(QUAD_TRIS, np.uint8))
    b.gltf.meshes.append(pygltflib.Mesh(primitives=[pygltflib.Primitive(
        attributes=pygltflib.Attributes(POSITION=pos, NORMAL=nrm, TEXCOORD_0=uv, COLOR_0=col,
                                        TANGENT=tan), indices=idx)]))
    # a sparse accessor: zeros with two replaced positions (a second mesh, VEC3 colours)
    sparse_idx = b.view(np.array([1, 3], np.uint16).tobytes())
    sparse_val = b.view(np.array([[5, 5, 5], [7, 7, 7]], np.float32).tobytes())
    base = b.accessor(QUAD)
    b.gltf.accessors[base].sparse = pygltflib.Sparse(
        count=2, indices=pygltflib.AccessorSparseIndices(bufferView=sparse_idx, componentType=5123),
        values=pygltflib.AccessorSparseValues(bufferView=sparse_val))
    b.gltf.accessors[base].bufferView = None  # zeros, then the sparse values
    rgb = b.accessor(np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], np.float32))
    b.gltf.meshes.append(pygltflib.Mesh(name="sparse", primitives=[pygltflib.Primitive(
        attributes=pygltflib.Attributes(POSITION=base, COLOR_0=rgb), mode=0)]))
    b.scene(b.node(mesh=0), b.node(mesh=1))
    r = read_gltf(b.save(tmp_path / "a.gltf"))
    rs = r.root.children[0].children[0]
    assert isinstance(rs, RenderState) and rs.color_material is True  # glTF draws COLOR_0
    (g,) = rs.children
    m = g.base_mesh
    np.testing.assert_array_equal(m.positions, QUAD)
    np.testing.assert_array_equal(m.normals, np.tile([0, 0, 1], (4, 1)))
    np.testing.assert_allclose(m.uvs, [[0, 0], [1, 0], [1, 1], [0, 1]], atol=1e-7)  # t = 1 - v
    np.testing.assert_allclose(m.colors[1], [0, 1, 0, 128 / 255], atol=1e-7)
    np.testing.assert_allclose(m.colors[0], [1, 0, 0, 1])
    assert m.tangents.tolist()[1] == [1, 0, 0, -1] and not m.tangents.flags.writeable
    assert g.normals == "auto"  # the file's own normals
    pts = r.root.children[1].children[0]
    assert isinstance(pts, RenderState) and pts.cull is None and pts.color_material is True
    s = pts.children[0].base_mesh
    np.testing.assert_array_equal(s.positions, [[0, 0, 0], [5, 5, 5], [0, 0, 0], [7, 7, 7]])
    np.testing.assert_array_equal(s.colors[:, 3], 1)  # VEC3 colours: alpha 1


def test_triangles_without_normals_get_flat_normals(tmp_path):
    b = GltfBuilder()
    b.scene(b.node(mesh=b.mesh(QUAD, QUAD_TRIS)))
    g = read_gltf(b.save(tmp_path / "f.glb")).root.children[0].children[0].children[0]
    assert g.base_mesh.normals is None and g.normals == "face"
    np.testing.assert_allclose(g.mesh.normals, np.tile([0, 0, 1], (len(g.mesh.normals), 1)), atol=1e-6)


def test_progress_runs_to_one_and_cancel_stops_the_import(tmp_path):
    b = GltfBuilder()
    b.scene(*[b.node(mesh=b.mesh(QUAD + i, QUAD_TRIS)) for i in range(5)])
    path = b.save(tmp_path / "p.glb")
    seen = []
    read_gltf(path, progress=seen.append)
    assert seen[0] == 0.0 and seen[-1] == 1.0 and seen == sorted(seen) and len(seen) == 6
    polls = []

    def cancelled():
        polls.append(1)
        return len(polls) == 3

    with pytest.raises(ImportCancelled):
        read_gltf(path, cancelled=cancelled)
    assert len(polls) == 3


def test_an_imported_subtree_saves_and_loads_with_its_tangents(tmp_path):
    b = GltfBuilder()
    tan = b.accessor(np.tile(np.array([1, 0, 0, -1], np.float32), (4, 1)))
    b.scene(b.node(name="n", mesh=b.mesh(QUAD, QUAD_TRIS, TANGENT=tan), scale=[2, 2, 2]))
    r = read_gltf(b.save(tmp_path / "t.glb"))
    scene = Scene(r.root)
    save_scene(scene, tmp_path / "s.json")
    back = load_scene(tmp_path / "s.json")
    g = next(n for n in back.root.walk() if isinstance(n, Geometry))
    assert g.base_mesh.tangents.tolist() == [[1, 0, 0, -1]] * 4
    t = next(n for n in back.root.walk() if isinstance(n, Transform))
    assert t.name == "n" and t.scale == (2.0, 2.0, 2.0)


def test_a_node_scaled_to_zero_is_hidden_and_a_camera_node_holds_a_camera(tmp_path):
    b = GltfBuilder()
    b.gltf.cameras.append(pygltflib.Camera(type="perspective", name="eye",
                                           perspective=pygltflib.Perspective(yfov=0.5, znear=0.1, zfar=50)))
    b.scene(b.node(name="gone", mesh=b.mesh(QUAD, QUAD_TRIS), scale=[0, 0, 0]),
            b.node(name="cam", camera=0, translation=[0, 0, 5]))
    r = read_gltf(b.save(tmp_path / "z.glb"))
    gone, cam = r.root.children
    assert not gone.visible and np.array_equal(gone.matrix, np.eye(4))
    (camera,) = cam.children
    assert isinstance(camera, Camera) and list(r.cameras) == [camera] and camera.name == "eye"
    assert camera.fovy == pytest.approx(math.degrees(0.5)) and (camera.near, camera.far) == (0.1, 50.0)
    np.testing.assert_array_equal(camera.pose, np.eye(4))


def test_decoding_on_a_worker_thread_and_building_on_this_one(tmp_path):
    import threading

    from renderer.interchange.gltf_read import build_gltf, decode_gltf
    from renderer.scene.pool import POOL

    b = GltfBuilder()
    child = b.node(name="b", translation=[1, 0, 0])
    b.scene(b.node(name="a", mesh=b.mesh(QUAD, QUAD_TRIS), children=[child]))
    path = b.save(tmp_path / "w.glb")
    got, slots, free = [], POOL._next, len(POOL._free)
    worker = threading.Thread(target=lambda: got.append(decode_gltf(path)))
    worker.start()
    worker.join()
    # the worker made no Transform: it took no slot of the shared matrix pool
    assert POOL._next == slots and len(POOL._free) >= free
    r = build_gltf(got[0])
    assert [n.name for n in r.root.walk() if isinstance(n, Transform)] == ["a", "b"]
    assert got[0].triangles == 2 and got[0].name == "w.glb"
    with pytest.raises(ValueError, match="already built"):
        build_gltf(got[0])


def test_a_mirroring_node_culls_front_faces_with_its_own_copy_of_a_single_sided_mesh(tmp_path):
    b = GltfBuilder()
    one = b.mesh(QUAD, QUAD_TRIS)
    b.gltf.materials.append(pygltflib.Material(doubleSided=True))
    two = b.mesh(QUAD, QUAD_TRIS, material=0)
    b.scene(b.node(name="plain", mesh=one), b.node(name="mirror", mesh=one, scale=[-1, 1, 1]),
            b.node(name="flipped parent", scale=[1, 1, -1], children=[b.node(name="child", mesh=one)]),
            b.node(name="double", mesh=two), b.node(name="double mirror", mesh=two, scale=[-1, 1, 1]))
    r = read_gltf(b.save(tmp_path / "mirror.glb"))
    by = {n.name: n.children[-1] for n in r.root.walk() if isinstance(n, Transform)}
    assert by["plain"].cull == "back" and by["mirror"].cull == "front"
    assert by["child"] is by["mirror"]  # mirrored by its parent: the same mirrored copy
    assert by["mirror"] is not by["plain"] and by["mirror"].children[0] is by["plain"].children[0]
    assert by["double"] is by["double mirror"]  # double-sided: nothing to turn, one node
