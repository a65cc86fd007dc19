"""glTF import of files Frustum wrote: ``extras.frustum`` rebuilds kinds, ids, fields, sharing.

The files are written here by hand in the shape ``gltf_write`` gives them (the issue-12
design; the exporter's round-trip tests go through ``write_gltf`` itself)."""

import numpy as np
import pygltflib
from gltf_assets import QUAD, QUAD_TRIS, QUAD_UV, GltfBuilder, png_bytes

from renderer.interchange.gltf_read import read_gltf
from renderer.math.quat import Quat
from renderer.scene import (
    Camera,
    Geometry,
    Group,
    Light,
    Material,
    RenderState,
    Switch,
    Texture,
    Transform,
)

Q = [0.1825742, 0.3651484, 0.5477226, 0.7302967]  # a general rotation: its angles depend on the order


def _fx(node_id, kind, fields=None, **more):
    d = {"id": node_id, "kind": kind, **more}
    if fields:
        d["fields"] = fields
    return {"frustum": d}


def _frustum_file(tmp_path, generator="Frustum 0.9"):
    b = GltfBuilder(generator=generator)
    uv = b.accessor(QUAD_UV)
    b.image(png_bytes([[(255, 0, 0), (0, 255, 0)], [(0, 0, 255), (255, 255, 255)]]), name="bricks")
    b.gltf.textures.append(pygltflib.Texture(source=0))
    b.gltf.materials.append(pygltflib.Material(
        name="paint", doubleSided=True, extras={"frustum": {"id": "m1"}},
        pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(baseColorFactor=[0.9, 0.1, 0.1, 1])))
    own = {"ambient": [0.1, 0.2, 0.3, 1.0], "diffuse": [0.9, 0.1, 0.1, 1.0], "shininess": 77.0}
    m = b.mesh(QUAD, QUAD_TRIS, name="quad", material=0, TEXCOORD_0=uv)
    g1 = _fx("g1", "geometry", {"color": [1, 1, 0, 1]}, material=own,
             texture={"wrap_s": "clamp_to_edge"}, texture_index=0)
    geo_a = b.node(name="tile", mesh=m, extras=g1)
    left = b.node(name="left", translation=[-1, 0, 0], rotation=Q, children=[geo_a],
                  extras=_fx("t1", "transform", {"rotation_order": "ZYX", "order": "TRS"}))
    # a Transform whose only child, a sphere primitive, the writer merged into its node's mesh
    ball = b.mesh(QUAD, QUAD_TRIS, name="ball")
    b.gltf.meshes[ball].extras = _fx("g2", "geometry", {"visible": False}, primitive="sphere",
                                     params={"radius": 0.5, "slices": 8, "stacks": 6})
    right = b.node(name="right", translation=[1, 0, 0], mesh=ball, extras=_fx("t2", "transform"))
    lamp = b.node(name="lamp", extras=_fx("l1", "light", {
        "position": [0, 2, 0, 1], "diffuse": [0.5, 0.5, 0.5, 1], "quadratic_attenuation": 0.25}),
        extensions={"KHR_lights_punctual": {"light": 0}})
    b.gltf.extensions = {"KHR_lights_punctual": {"lights": [{"type": "point"}]}}
    state = b.node(name="state", children=[left, right],
                   extras=_fx("s1", "render_state", {"cull": "front", "lighting": False}))
    sw = b.node(name="pick", children=[lamp, state], extras=_fx("w1", "switch", {"active": 1}))
    wood = b.node(name="wood", extras=_fx("x1", "texture", {"env_mode": "decal"}, texture=0))
    b.gltf.cameras.append(pygltflib.Camera(type="perspective", perspective=pygltflib.Perspective(
        yfov=0.7, znear=1, zfar=20)))
    cams = [b.node(name=n, camera=0, extras=_fx(n, "camera", {"eye": [0, 0, 9], "fovy": f, "far": 30.0}))
            for n, f in (("c1", 40.0), ("c2", 50.0))]
    top = b.node(name="Root", children=[sw, wood, *cams], extras=_fx("r1", "group"))
    b.scene(top)
    b.gltf.scenes[0].extras = {"frustum": {"root": "r1", "active_camera": "c2",
                                           "settings": {"cull": "back", "clear_color": [0.1, 0.2, 0.3, 1.0],
                                                        "no_such": 1}}}
    return b.save(tmp_path / "f.glb")


def test_a_frustum_file_comes_back_with_its_kinds_ids_fields_and_sharing(tmp_path):
    r = read_gltf(_frustum_file(tmp_path))
    # the exported scene root is unwrapped: its children are the import root's
    assert [n.id for n in r.root.children] == ["w1", "x1", "c1", "c2"]
    sw, wood, c1, c2 = r.root.children
    assert isinstance(sw, Switch) and sw.active == 1
    lamp, state = sw.children
    assert isinstance(lamp, Light) and lamp.id == "l1" and lamp.position == (0, 2, 0, 1)
    assert lamp.quadratic_attenuation == 0.25 and list(r.lights) == [lamp]  # left where it was
    assert isinstance(state, RenderState) and state.cull == "front" and state.lighting is False
    left, right = state.children
    assert isinstance(left, Transform) and left.id == "t1"
    assert (left.rotation_order, left.order) == ("ZYX", "TRS")
    expected = Quat(*Q).matrix()
    expected[:3, 3] = (-1, 0, 0)
    np.testing.assert_allclose(left.matrix, expected, atol=1e-7)
    (g,) = left.children
    assert isinstance(g, Geometry) and g.id == "g1" and g.name == "tile" and g.children == ()
    assert len(g.parents) == 1 and g.color == (1, 1, 0, 1)
    assert isinstance(g.material, Material) and g.material.name == "paint"
    assert (g.material.diffuse, g.material.shininess) == ((0.9, 0.1, 0.1, 1.0), 77.0)
    assert g.material.ambient == (0.1, 0.2, 0.3, 1.0)
    assert isinstance(g.texture, Texture) and g.texture.wrap_s == "clamp_to_edge"
    assert g.texture.embed and g.texture.image.endswith("f.glb#image0") and g.texture.error is None
    (ball,) = right.children
    assert ball.id == "g2" and ball.primitive == "sphere" and ball.params["slices"] == 8
    assert not ball.visible and ball.material is None and ball.texture is None
    assert isinstance(wood, Texture) and wood.env_mode == "decal" and wood.name == "wood"
    assert wood.data == g.texture.data
    assert not any(isinstance(n, RenderState) and n is not state for n in r.root.walk())
    assert [c.id for c in r.cameras] == ["c2", "c1"]  # the active camera first
    assert isinstance(c1, Camera)
    assert (c1.eye, c1.fovy, c1.far, c1.placement) == ((0, 0, 9), 40.0, 30.0, "look_at")
    assert r.settings == {"cull": "back", "clear_color": (0.1, 0.2, 0.3, 1.0)}
    assert r.warnings == ("f.glb: scenes.extras.frustum.settings: 'no_such' is not a setting (left out)",)


def test_copies_of_a_shared_node_are_one_node_again(tmp_path):
    b = GltfBuilder(generator="Frustum 1.0")
    m = b.mesh(QUAD, QUAD_TRIS, name="wheel")
    wheels = [b.node(name="wheel", mesh=m, extras=_fx("w", "geometry")) for _ in range(4)]
    hubs = [b.node(name=f"hub {i}", translation=[i, 0, 0], children=[wheels[i]],
                   extras=_fx(f"h{i % 2}", "transform")) for i in range(4)]
    # the shared group "axle" (two hubs) is itself written twice
    axles = [b.node(name="axle", children=hubs[2 * k:2 * k + 2], extras=_fx("axle", "group"))
             for k in range(2)]
    b.scene(b.node(name="car", children=axles, extras=_fx("car", "group")))
    r = read_gltf(b.save(tmp_path / "car.glb"))
    (car,) = r.root.children  # (no scene extras: not unwrapped)
    assert car.id == "car" and len(car.children) == 1  # the two copies of "axle": one child
    (axle,) = car.children
    assert [h.id for h in axle.children] == ["h0", "h1"]
    (wheel,) = {id(h.children[0]): h.children[0] for h in axle.children}.values()
    assert wheel.id == "w" and len(wheel.parents) == 2


def test_the_same_extras_in_a_file_another_tool_wrote_are_ignored(tmp_path):
    r = read_gltf(_frustum_file(tmp_path, generator="Khronos glTF Blender I/O"))
    kinds = {type(n).__name__ for n in r.root.walk()}
    assert "Switch" not in kinds and "Light" in kinds
    assert all(n.id not in ("r1", "w1", "g1") for n in r.root.walk())
    assert isinstance(r.root.children[0], Light)  # glTF lights: at the import root
    assert r.settings == {}


def test_unusable_extras_fall_back_to_the_glTF_with_a_warning(tmp_path):
    b = GltfBuilder(generator="Frustum 1.0")
    b.scene(b.node(name="odd", extras=_fx("x1", "no_such_kind")),
            b.node(name="bad", extras=_fx("x2", "transform", {"rotation_order": "QQQ"})))
    r = read_gltf(b.save(tmp_path / "w.glb"))
    odd, bad = r.root.children
    assert isinstance(odd, Transform) and isinstance(bad, Transform) and bad.rotation_order == "XYZ"
    assert r.warnings[0] == ("w.glb: nodes[0].extras.frustum: kind 'no_such_kind' cannot be rebuilt "
                             "from a glTF node; imported as glTF")
    assert r.warnings[1].startswith("w.glb: nodes[1].extras.frustum: ")
    assert isinstance(r.root, Group)
