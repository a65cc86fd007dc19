"""glTF import of files Frustum wrote: ``extras.frustum`` rebuilds kinds, ids, fields, sharing.

The files are written here by hand in the shape of the issue-12 design (the exporter's own
round-trip tests go through ``write_gltf``)."""

import numpy as np
import pygltflib
from gltf_assets import QUAD, QUAD_TRIS, GltfBuilder

from renderer.interchange.gltf_read import read_gltf
from renderer.scene import Camera, Geometry, Group, Light, Material, RenderState, Switch, Transform


def _fx(node_id, kind, **fields):
    return {"frustum": {"id": node_id, "kind": kind, "fields": fields}}


def _frustum_file(tmp_path, generator="Frustum 0.9"):
    b = GltfBuilder(generator=generator)
    m = b.mesh(QUAD, QUAD_TRIS, name="quad", material=0)
    b.gltf.materials.append(pygltflib.Material(
        name="paint", doubleSided=True,
        pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(baseColorFactor=[0.5, 0.5, 0.5, 1]),
        extras={"frustum": {"material": {"ambient": [0.1, 0.2, 0.3, 1.0], "diffuse": [0.9, 0.1, 0.1, 1.0],
                                         "shininess": 77.0}}}))
    # the shared geometry "g1" is written once per path, with the same id, its mesh once
    geo_a = b.node(name="tile", mesh=m, extras=_fx("g1", "geometry", color=[1, 1, 0, 1]))
    geo_b = b.node(name="tile", mesh=m, extras=_fx("g1", "geometry", color=[1, 1, 0, 1]))
    q = [0.1825742, 0.3651484, 0.5477226, 0.7302967]  # a general rotation: its angles depend on the order
    left = b.node(name="left", translation=[-1, 0, 0], rotation=q,
                  children=[geo_a], extras=_fx("t1", "transform", rotation_order="ZYX", order="TRS"))
    right = b.node(name="right", translation=[1, 0, 0], children=[geo_b], extras=_fx("t2", "transform"))
    lamp = b.node(name="lamp", translation=[0, 0, 0], extras=_fx(
        "l1", "light", position=[0, 2, 0, 1], diffuse=[0.5, 0.5, 0.5, 1], quadratic_attenuation=0.25),
        extensions={"KHR_lights_punctual": {"light": 0}})
    b.gltf.extensions = {"KHR_lights_punctual": {"lights": [{"type": "point"}]}}
    state = b.node(name="state", children=[left, right],
                   extras=_fx("s1", "render_state", cull="front", lighting=False))
    sw = b.node(name="pick", children=[lamp, state], extras=_fx("w1", "switch", active=1))
    b.gltf.cameras.append(pygltflib.Camera(type="perspective", perspective=pygltflib.Perspective(
        yfov=0.7, znear=1, zfar=20)))
    cam = b.node(name="view", camera=0, extras=_fx("c1", "camera", eye=[0, 0, 9], fovy=40.0, far=30.0))
    top = b.node(name="Root", children=[sw, cam], extras=_fx("r1", "group"))
    b.scene(top)
    return b.save(tmp_path / "f.glb")


def test_a_frustum_file_comes_back_with_its_kinds_ids_fields_and_sharing(tmp_path):
    r = read_gltf(_frustum_file(tmp_path))
    (top,) = r.root.children
    assert isinstance(top, Group) and (top.name, top.id) == ("Root", "r1")
    sw, cam = top.children
    assert isinstance(sw, Switch) and sw.id == "w1" and sw.active == 1
    lamp, state = sw.children
    assert isinstance(lamp, Light) and lamp.id == "l1" and lamp.position == (0, 2, 0, 1)
    assert lamp.quadratic_attenuation == 0.25 and r.lights == [lamp]  # left where it was
    assert isinstance(state, RenderState) and state.cull == "front" and state.lighting is False
    left, right = state.children
    assert isinstance(left, Transform) and left.id == "t1"
    assert (left.rotation_order, left.order) == ("ZYX", "TRS")
    np.testing.assert_allclose(left.matrix[:3, 3], [-1, 0, 0])
    from renderer.math.quat import Quat

    expected = Quat(0.1825742, 0.3651484, 0.5477226, 0.7302967).matrix()
    expected[:3, 3] = (-1, 0, 0)
    np.testing.assert_allclose(left.matrix, expected, atol=1e-7)
    (g,) = left.children
    assert right.children == (g,) and isinstance(g, Geometry) and g.id == "g1"
    assert len(g.parents) == 2 and g.color == (1, 1, 0, 1) and g.children == ()
    assert isinstance(g.material, Material)
    assert g.material.diffuse == (0.9, 0.1, 0.1, 1.0) and g.material.shininess == 77.0
    assert g.material.ambient == (0.1, 0.2, 0.3, 1.0)
    assert not any(isinstance(n, RenderState) and n is not state for n in r.root.walk())
    assert isinstance(cam, Camera) and cam.id == "c1" and r.cameras == [cam]
    assert (cam.eye, cam.fovy, cam.far, cam.placement) == ((0, 0, 9), 40.0, 30.0, "look_at")


def test_the_same_extras_in_a_file_another_tool_wrote_are_ignored(tmp_path):
    r = read_gltf(_frustum_file(tmp_path, generator="Khronos glTF Blender I/O"))
    kinds = {type(n).__name__ for n in r.root.walk()}
    assert "Switch" not in kinds and "Light" in kinds
    assert all(n.id not in ("r1", "w1", "g1") for n in r.root.walk())
    assert isinstance(r.root.children[0], Light)  # glTF lights: at the import root


def test_unusable_extras_fall_back_to_the_glTF_with_a_warning(tmp_path):
    b = GltfBuilder(generator="Frustum 1.0")
    b.scene(b.node(name="odd", extras=_fx("x1", "no_such_kind")),
            b.node(name="bad", extras=_fx("x2", "transform", rotation_order="QQQ")))
    r = read_gltf(b.save(tmp_path / "w.glb"))
    odd, bad = r.root.children
    assert isinstance(odd, Transform) and isinstance(bad, Transform) and bad.rotation_order == "XYZ"
    assert r.warnings[0] == ("w.glb: nodes[0].extras.frustum: kind 'no_such_kind' cannot be rebuilt "
                             "from a glTF node; imported as glTF")
    assert r.warnings[1].startswith("w.glb: nodes[1].extras.frustum: ")
