"""The scene graph without GL: traversal order, DAG sharing, cycles, caches, bounds, events."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.scene import (
    Camera,
    Geometry,
    Group,
    Light,
    Material,
    RenderState,
    Scene,
    StackVisitor,
    Switch,
    Transform,
    Visitor,
    traverse,
)


class Dummy(Group):
    """The course's DummyObject: update() reports the node."""

    log: list = []

    def update(self, dt):
        Dummy.log.append(f"Updating {self.name} scene object")


def test_example_4_depth_first_update_order():
    Dummy.log = []
    root = Dummy("Dummy Root")
    a, b = root.add_child(Dummy("Dummy A")), root.add_child(Dummy("Dummy B"))
    a.add_child(Dummy("Dummy AA"))
    ab = a.add_child(Dummy("Dummy AB"))
    a.add_child(Dummy("Dummy AC"))
    ab.add_child(Dummy("Dummy ABA"))
    assert b.parents == (root,)
    Scene(root).update(0.0)
    assert Dummy.log == [f"Updating Dummy {n} scene object"
                         for n in ("Root", "A", "AA", "AB", "ABA", "AC", "B")]


def test_visitor_pre_and_post_order():
    root = Group("R")
    a = root.add_child(Group("A"))
    a.add_child(Group("A1"))
    root.add_child(Group("B"))
    seen = []

    class V(Visitor):
        def pre(self, node, path):
            seen.append("+" + node.name)

        def post(self, node, path):
            seen.append("-" + node.name)

    traverse(root, V())
    assert seen == ["+R", "+A", "+A1", "-A1", "-A", "+B", "-B", "-R"]


def test_dag_sharing_one_wheel_four_times():
    root = Group("Car")
    wheel = Geometry("cylinder", "Wheel")
    mounts = []
    for x, z in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        t = root.add_child(Transform(translation=(x, 0, z), name=f"mount {x},{z}"))
        t.add_child(wheel)
        mounts.append(t)
    scene = Scene(root)
    assert len(wheel.parents) == 4
    ws = scene.world_matrices(wheel)
    assert ws.shape == (4, 4, 4)
    assert sorted(map(tuple, ws[:, :3, 3].round(6))) == sorted(
        [(1, 0, 1), (1, 0, -1), (-1, 0, 1), (-1, 0, -1)])
    assert [p[-2] for p in scene.paths(wheel)] == mounts
    assert len(scene.nodes) == 6  # every node once
    with pytest.raises(ValueError, match="already a child"):
        mounts[0].add_child(wheel)


def test_cycles_are_refused_with_a_reason_and_nothing_changes():
    root = Group("root")
    a = root.add_child(Group("a"))
    b = a.add_child(Group("b"))
    with pytest.raises(ValueError, match="cycle"):
        b.add_child(root)
    with pytest.raises(ValueError, match="cycle"):
        a.add_child(a)
    assert root.parents == () and a.children == (b,)


def test_world_matrices_are_cached_and_only_dirty_subtrees_recomputed():
    root = Group("root")
    t1 = root.add_child(Transform(translation=(1, 0, 0)))
    t2 = root.add_child(Transform(translation=(0, 1, 0)))
    g1 = t1.add_child(Geometry("cube"))
    g2 = t2.add_child(Geometry("cube"))
    scene = Scene(root)
    scene.cache.update()
    assert scene.cache.update() == 0  # nothing changed: nothing recomputed
    t1.translation = (5, 0, 0)
    assert scene.cache.update() == 2  # t1 and g1 only
    assert np.allclose(scene.world_matrix(g1)[:3, 3], (5, 0, 0))
    assert np.allclose(scene.world_matrix(g2)[:3, 3], (0, 1, 0))
    rebuilds = scene.cache.rebuilds
    t2.rotation = (0, 90, 0)
    scene.cache.update()
    assert scene.cache.rebuilds == rebuilds  # a matrix change does not re-flatten the graph
    w = scene.world_matrix(g1)
    assert not w.flags.writeable


def test_nested_transforms_compose_like_the_matrix_stack():
    root = Group("root")
    t = root.add_child(Transform(translation=(0, 0, -5), rotation=(0, 30, 0), scale=(2, 2, 2)))
    inner = t.add_child(Transform(fm.rotate(45, 1, 1, 0)))
    g = inner.add_child(Geometry("sphere"))
    scene = Scene(root)
    view = fm.look_at((0, 0, 10), (0, 0, 0), (0, 1, 0))
    v = StackVisitor(view)
    traverse(root, v)
    assert np.allclose(v.ctm[(root.id, t.id, inner.id, g.id)], view @ scene.world_matrix(g))
    assert np.allclose(t.matrix, fm.translate(0, 0, -5) @ fm.euler_matrix((0, 30, 0)) @ fm.scale(2))


def test_transform_modes_order_and_components():
    t = Transform(translation=(1, 2, 3), rotation=(0, 0, 90), scale=(2, 2, 2), order="SRT")
    assert np.allclose(t.matrix, fm.scale(2) @ fm.rotate_z(90) @ fm.translate(1, 2, 3))
    t.matrix = fm.translate(4, 5, 6) @ fm.rotate_y(30)
    assert t.mode == "matrix"
    t.mode = "components"  # adopts the raw matrix without a jump
    assert np.allclose(t.matrix, fm.translate(4, 5, 6) @ fm.rotate_y(30))
    assert np.allclose(t.translation, (4, 5, 6)) and t.order == "TRHS"
    t.matrix = fm.translate(1, 0, 0) @ fm.scale(3)
    t.translation = (7, 0, 0)  # one component of a raw matrix: the rest come from the matrix
    assert t.mode == "components"
    assert np.allclose(t.matrix, fm.translate(7, 0, 0) @ fm.scale(3))
    with pytest.raises(ValueError, match="at most once"):
        t.order = "TTR"
    with pytest.raises(ValueError, match="NaN"):
        t.translation = (np.nan, 0, 0)
    with pytest.raises(ValueError, match="4x4"):
        t.matrix = np.eye(3)
    kept = t.matrix.copy()
    with pytest.raises(ValueError, match="singular"):
        t.matrix = np.diag([1.0, 1.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="singular"):
        t.scale = (1, 0, 1)
    with pytest.raises(ValueError, match="singular"):
        t.set_components(scale=(0, 0, 0))
    assert np.array_equal(t.matrix, kept)  # every refused edit left the matrix as it was
    with pytest.raises(ValueError, match="not a component"):
        t.set_components(translation=(0, 0, 0), colour=1)
    assert np.allclose(t.translation, (7, 0, 0))  # the bad batch changed nothing


def test_switch_and_visibility_limit_the_draw_traversal():
    root = Group("root")
    sw = root.add_child(Switch("sw", active=1))
    a, b = sw.add_child(Geometry("cube", "a")), sw.add_child(Geometry("sphere", "b"))
    hidden = root.add_child(Geometry("cone", "hidden", visible=False))
    seen = []

    class V(Visitor):
        def pre(self, node, path):
            seen.append(node.name)

    traverse(root, V(), drawn_only=True)
    assert seen == ["root", "sw", "b"]
    sw.active = -1
    seen.clear()
    traverse(root, V(), drawn_only=True)
    assert seen == ["root", "sw"]
    assert a and b and hidden


def test_bounds_per_node_and_for_shared_nodes():
    root = Group("root")
    t = root.add_child(Transform(translation=(10, 0, 0)))
    s = Geometry("sphere", params={"radius": 2})
    t.add_child(s)
    root.add_child(s)  # shared: drawn at the origin and at x = 10
    scene = Scene(root)
    lo, hi = scene.bounds(s)
    assert np.allclose(lo, (-2, -2, -2), atol=1e-6) and np.allclose(hi, (12, 2, 2), atol=1e-6)
    assert np.allclose(scene.bounds(t), [[8, -2, -2], [12, 2, 2]], atol=1e-6)
    c, r = scene.bounding_sphere(t)
    assert np.allclose(c, (10, 0, 0)) and np.isclose(r, 2 * np.sqrt(3), atol=1e-5)
    t.translation = (20, 0, 0)
    assert np.allclose(scene.bounds()[1], (22, 2, 2), atol=1e-6)
    assert Scene(Group("empty")).bounds() is None


def test_events_come_in_before_after_pairs():
    scene = Scene()
    events = []
    scene.subscribe(lambda e: events.append((e.kind, e.node.name if e.node else None, e.index)))
    g = scene.root.add_child(Group("g"))
    g.name = "renamed"
    scene.root.remove_child(g)
    assert events == [("about_to_insert", "g", 0), ("inserted", "g", 0),
                      ("changed", "renamed", None), ("about_to_remove", "renamed", 0),
                      ("removed", "renamed", 0)]
    assert g.scene is None and g not in scene


def test_a_node_belongs_to_one_scene_and_ids_are_unique():
    s1, s2 = Scene(), Scene()
    g = s1.root.add_child(Group("g"))
    with pytest.raises(ValueError, match="another scene"):
        s2.root.add_child(g)
    with pytest.raises(ValueError, match="already in the scene"):
        s1.root.add_child(Group("twin", id=g.id))
    assert s1.find(g.id) is g
    with pytest.raises(ValueError, match="no node"):
        s1.find("nope")


def test_state_field_validation_and_consistency_rollback():
    m = Material()
    assert m.ambient == (0.11, 0.06, 0.11, 1.0) and m.shininess == 10  # the course's defaults
    with pytest.raises(ValueError, match="outside"):
        m.shininess = 200
    light = Light()
    assert light.light_kind == "directional" and light.diffuse == (1, 1, 1, 1)  # GL_LIGHT0
    light.set_kind("spot")
    assert light.light_kind == "spot" and light.position[3] == 1 and light.spot_cutoff == 45
    with pytest.raises(ValueError, match="spot cutoff"):
        light.spot_cutoff = 120
    light.linear_attenuation = 0.5
    light.constant_attenuation = 0.0
    with pytest.raises(ValueError, match="attenuation"):
        light.linear_attenuation = 0.0  # would leave 1 / 0
    assert light.linear_attenuation == 0.5
    light.set_kind("ambient")
    assert light.light_kind == "ambient"
    cam = Camera(near=1, far=10)
    with pytest.raises(ValueError, match="near must be > 0"):
        cam.near = 0
    assert cam.near == 1  # rolled back
    with pytest.raises(ValueError, match="same point"):
        cam.center = cam.eye
    rs = RenderState(polygon_mode="line")
    assert rs.overrides() == {"polygon_mode": "line"}
    with pytest.raises(ValueError, match="not one of"):
        rs.shading = "toon"


def test_camera_pose_and_head_light_follow_the_eye():
    root = Group("root")
    cam = root.add_child(Camera(eye=(0, 0, 5)))
    head = cam.add_child(Light("head"))
    scene = Scene(root)
    view = fm.invert(scene.world_matrix(cam))
    assert np.allclose(view, fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0)))
    assert np.allclose(view @ scene.world_matrix(head), np.eye(4))  # the eye frame itself
    cam.eye = (5, 0, 0)
    view = fm.invert(scene.world_matrix(cam))
    assert np.allclose(view @ scene.world_matrix(head), np.eye(4))
    assert np.allclose(cam.projection_matrix(2.0), fm.perspective(60, 2.0, 1, 20))


def test_geometry_primitive_parameters_and_material():
    g = Geometry("course_sphere", params={"radius": 0.75, "step": 10})
    first = g.mesh
    assert g.mesh is first  # built once
    g.set_params(step=20)
    assert g.mesh is not first and g.mesh.vertex_count < first.vertex_count
    with pytest.raises(ValueError, match="step"):
        g.set_params(step=0)
    with pytest.raises(ValueError, match="unknown parameter"):
        g.set_params(slices=3)
    assert g.params == {"radius": 0.75, "step": 20.0}
    v = g.version
    g.get_material().diffuse = (0.18, 0.81, 0.31, 1.0)  # the course's green
    assert g.version > v  # an edit of the own material is an edit of the geometry
    with pytest.raises(ValueError, match="unknown primitive"):
        Geometry("teapot")
