"""CSG nodes (the course's 2.3): volumes against analytic ones, live re-evaluation, caching,
refusal of non-manifold operands, files, export."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from renderer.examples import EXAMPLES, build_example
from renderer.geometry import MeshData, build
from renderer.scene import CSG, Geometry, Group, Scene, Switch, Transform, dumps, loads
from renderer.scene.csg import evaluate, export_mesh, mesh_volume
from renderer.spatial.visibility import visibility


def _scene(*nodes):
    root = Group("Root")
    for n in nodes:
        root.add_child(n)
    return Scene(root)


def box(size=2.0, at=(0.0, 0.0, 0.0), name="Box"):
    t = Transform(translation=at, name=f"{name} at {at}")
    t.add_child(Geometry("cube", name, params={"size": size}))
    return t


def ball(r=1.0, at=(0.0, 0.0, 0.0), n=48, name="Ball"):
    t = Transform(translation=at, name=f"{name} at {at}")
    t.add_child(Geometry("sphere", name, params={"radius": r, "slices": n, "stacks": n}))
    return t


def vol(node) -> float:
    return mesh_volume(node.mesh)


# volumes ----------------------------------------------------------------------------------------
def test_box_minus_sphere_inside_is_box_minus_the_tessellated_sphere():
    r = 0.8
    c = CSG("difference", "Body", children=[box(2.0), ball(r)])
    _scene(c)
    sphere_mesh = build("sphere", radius=r, slices=48, stacks=48)
    tess = mesh_volume(sphere_mesh)  # the volume of the very sphere that was cut out
    assert vol(c) == pytest.approx(8.0 - tess, rel=1e-9)
    # and the analytic volume, within what the tessellation loses
    analytic = 8.0 - 4.0 / 3.0 * math.pi * r**3
    assert abs(vol(c) - analytic) <= abs(tess - 4.0 / 3.0 * math.pi * r**3) + 1e-9
    assert abs(tess - 4.0 / 3.0 * math.pi * r**3) < 0.01  # (the sphere is a fine one)


def test_sphere_and_half_space_box_is_half_the_sphere():
    # the box covers z >= 0 of the sphere; the glut sphere has a ring at z = 0 (even stacks)
    c = CSG("intersection", "Dome", children=[ball(1.0), box(4.0, at=(0.0, 0.0, 2.0))])
    _scene(c)
    whole = mesh_volume(build("sphere", radius=1.0, slices=48, stacks=48))
    assert vol(c) == pytest.approx(whole / 2, rel=1e-9)
    assert abs(vol(c) - 2.0 / 3.0 * math.pi) < 0.01


def test_union_of_disjoint_boxes_is_the_sum():
    c = CSG("union", children=[box(1.0), box(2.0, at=(5, 0, 0)), box(3.0, at=(0, 9, 0))])
    _scene(c)
    assert vol(c) == pytest.approx(1 + 8 + 27, rel=1e-9)


def test_union_of_overlapping_boxes_is_inclusion_exclusion():
    # two 2x2x2 boxes, one moved by (1, 1, 0): they share a 1x1x2 block
    c = CSG("union", children=[box(2.0), box(2.0, at=(1, 1, 0))])
    i = CSG("intersection", children=[box(2.0), box(2.0, at=(1, 1, 0))])
    d = CSG("difference", children=[box(2.0), box(2.0, at=(1, 1, 0))])
    _scene(c, i, d)
    assert vol(i) == pytest.approx(2.0, rel=1e-9)
    assert vol(c) == pytest.approx(8 + 8 - vol(i), rel=1e-9)
    assert vol(d) == pytest.approx(8 - vol(i), rel=1e-9)


def test_difference_is_first_minus_all_the_rest_and_a_child_with_several_solids_is_united():
    cutters = Group("cutters", children=[box(1.0, at=(1, 0, 0)), box(1.0, at=(-1, 0, 0))])
    d = CSG("difference", children=[box(2.0), cutters])
    _scene(d)
    assert vol(d) == pytest.approx(8 - 2 * 0.5, rel=1e-9)  # each cutter takes half of its cube


def test_mirrored_and_scaled_operands_keep_their_volume():
    t = Transform(scale=(-1.0, 2.0, 1.0), name="mirror and stretch")
    t.add_child(Geometry("cube", "unit", params={"size": 1.0}))
    c = CSG("union", children=[t])
    _scene(c)
    assert vol(c) == pytest.approx(2.0, rel=1e-9)


def test_nothing_in_common_is_an_empty_result_not_an_error():
    c = CSG("intersection", "Apart", children=[box(1.0), box(1.0, at=(5, 0, 0))])
    _scene(c)
    assert c.mesh.triangle_count == 0 and c.error is None


def test_the_result_has_unit_normals_pointing_outwards():
    c = CSG("difference", children=[box(2.0), ball(0.7)])
    _scene(c)
    m = c.mesh
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-4)
    # the outer faces of the box: normals point away from the centre
    far = np.abs(m.positions).max(axis=1) > 0.999
    assert (np.einsum("ij,ij->i", m.normals[far], m.positions[far]) > 0).all()


# the example --------------------------------------------------------------------------------------
def test_example_is_the_course_tree_a_minus_b_union_c_and_d():
    ex = EXAMPLES["csg"]
    assert ex.section == "2.3 Constructive Solid Geometry (CSG)" and ex.figure == "figure 2.6"
    s = build_example("csg")
    top = [n for n in s.root.children if isinstance(n, CSG)]
    assert len(top) == 1 and top[0].operation == "union"
    csgs = [n for n in top[0].walk() if isinstance(n, CSG) and n is not top[0]]
    assert sorted(n.operation for n in csgs) == ["difference", "intersection"]
    diff = next(n for n in csgs if n.operation == "difference")
    inter = next(n for n in csgs if n.operation == "intersection")
    kinds = lambda n: [g.primitive for g in n.walk() if isinstance(g, Geometry) and g is not n]  # noqa: E731
    assert kinds(diff) == ["cube", "sphere"]
    assert sorted(kinds(inter)) == ["cylinder", "sphere"]
    assert s.active_camera is not None and any(n.kind == "light" for n in s.root.children)
    assert top[0].material is not None and top[0].error is None
    v = mesh_volume(top[0].mesh)  # the union is less than the parts (they overlap) but more than each
    assert max(mesh_volume(diff.mesh), mesh_volume(inter.mesh)) < v < mesh_volume(diff.mesh) + mesh_volume(
        inter.mesh)
    # only the root of the CSG tree is drawn
    vis = visibility(s.cache) if s.cache.update() is not None else None
    drawn = [s.cache.nodes[i] for i in np.flatnonzero(vis) if s.cache.nodes[i].kind == "geometry"]
    assert drawn == [top[0]]


# live re-evaluation and caching ---------------------------------------------------------------------
def test_moving_a_child_transform_re_evaluates_and_nothing_else_does_not():
    cutter = ball(0.5)
    c = CSG("difference", "Body", children=[box(2.0), cutter])
    s = _scene(c)
    inside = vol(c)
    assert c.evaluations == 1
    _ = c.mesh, vol(c), s.bounds(c)
    assert c.evaluations == 1  # the same inputs: the cached result
    before = s.state_version
    cutter.translation = (1.0, 0.0, 0.0)  # half of the ball now sticks out of the box
    assert s.state_version > before  # renderers rebuild their lists and ask for the mesh again
    moved = vol(c)
    assert c.evaluations == 2 and moved > inside
    half = mesh_volume(build("sphere", radius=0.5, slices=48, stacks=48)) / 2
    assert moved == pytest.approx(8.0 - half, rel=1e-6)
    # bounds: a box moved out past the box grows the union's bounds
    u = CSG("union", children=[box(1.0)])
    s.root.add_child(u)
    far = u.add_child(box(1.0, at=(0, 0, 0)))
    assert s.bounds(u)[1][0] == pytest.approx(0.5)
    far.translation = (3.0, 0.0, 0.0)
    assert u.mesh.aabb[1][0] == pytest.approx(3.5)
    assert s.bounds(u)[1][0] == pytest.approx(3.5)


def test_changing_a_primitive_parameter_or_the_operation_re_evaluates():
    b = box(2.0)
    c = CSG("union", children=[b, box(2.0, at=(1, 1, 0))])
    _scene(c)
    assert vol(c) == pytest.approx(14.0)
    b.children[0].set_params(size=1.0)
    assert vol(c) == pytest.approx(8 + 1 - 0.5 * 0.5 * 1.0)  # overlap x, y in [0, .5], z in [-.5, .5]
    c.operation = "intersection"
    assert vol(c) == pytest.approx(0.25)
    assert c.evaluations == 3


def test_a_hidden_operand_is_left_out():
    cutter = ball(0.5)
    c = CSG("difference", children=[box(2.0), cutter])
    _scene(c)
    assert vol(c) < 8.0
    cutter.visible = False
    assert vol(c) == pytest.approx(8.0)


def test_nested_csg_change_reaches_the_outer_node():
    inner_cutter = box(1.0, at=(0, 0, 0))
    inner = CSG("difference", "inner", children=[box(2.0), inner_cutter])
    outer = CSG("union", "outer", children=[inner, box(1.0, at=(5, 0, 0))])
    s = _scene(outer)
    assert vol(outer) == pytest.approx(8 - 1 + 1)
    v0 = s.state_version
    inner_cutter.translation = (10.0, 0.0, 0.0)  # the cutter leaves the box
    assert s.state_version > v0
    assert vol(outer) == pytest.approx(8 + 1)
    assert inner.evaluations == 2 and outer.evaluations == 2


def test_adding_and_removing_an_operand_re_evaluates():
    c = CSG("union", children=[box(1.0)])
    s = _scene(c)
    assert vol(c) == pytest.approx(1.0)
    extra = c.add_child(box(1.0, at=(3, 0, 0)))
    assert vol(c) == pytest.approx(2.0)
    c.remove_child(extra)
    assert vol(c) == pytest.approx(1.0)
    assert s is c.scene


# refusal -----------------------------------------------------------------------------------------
def _open_box() -> MeshData:
    cube = build("cube", size=1.0)
    return MeshData(cube.positions, cube.indices[:-2], name="open box")  # one face missing


def test_non_manifold_operand_is_refused_naming_the_node_and_nothing_changes():
    teapot = Geometry(mesh=_open_box(), name="Teapot")
    c = CSG("union", "Body", children=[box(1.0)])
    s = _scene(c)
    good = c.mesh
    assert good.triangle_count > 0
    c.add_child(teapot)
    text = dumps(s)
    m = c.mesh  # refused: the last good result stays
    assert c.error == "CSG 'Body': operand 'Teapot' is not a closed manifold solid (open edges: 4 edges " \
                      "with one triangle)"
    assert m is good
    assert dumps(s) == text  # the document is as it was
    n = c.evaluations
    _ = c.mesh
    assert c.evaluations == n  # the refusal is cached too
    c.remove_child(teapot)
    assert c.mesh is good and c.error is None  # the inputs of the good result again: no evaluation
    assert c.evaluations == n


def test_refusals_say_what_is_wrong():
    plane = Geometry("plane", "Floor")
    c = CSG("union", "Body", children=[plane])
    _scene(c)
    assert c.mesh.triangle_count == 0
    assert c.error.startswith("CSG 'Body': operand 'Floor' is not a closed manifold solid (open edges")
    lines = Geometry(mesh=MeshData(np.eye(3), [[0, 1], [1, 2]], mode="lines"), name="Wire")
    c.remove_child(plane)
    c.add_child(lines)
    _ = c.mesh
    assert c.error == "CSG 'Body': operand 'Wire' is not a solid (it has no triangles)"


def test_a_refused_nested_csg_refuses_its_parent_with_the_reason():
    inner = CSG("union", "inner", children=[Geometry("plane", "Floor")])
    outer = CSG("difference", "outer", children=[box(2.0), inner])
    _scene(outer)
    _ = outer.mesh
    assert outer.error.startswith("CSG 'outer': operand 'inner' has no result (CSG 'inner': operand 'Floor'")


def test_evaluate_refuses_an_unknown_operation():
    with pytest.raises(ValueError, match="unknown operation 'xor'"):
        evaluate("xor", [], "Body")
    with pytest.raises(ValueError, match="is not one of union, intersection, difference"):
        CSG("xor")


def test_a_csg_node_has_no_primitive_of_its_own():
    c = CSG("union", "Body")
    for call in (lambda: c.set_params(size=1), lambda: c.set_primitive("cube"),
                 lambda: c.set_mesh(build("cube"))):
        with pytest.raises(ValueError, match="CSG 'Body'"):
            call()


# visibility ----------------------------------------------------------------------------------------
def test_operands_are_not_drawn_but_a_switch_still_chooses():
    c = CSG("union", "Body", children=[box(1.0)])
    sw = Switch("sw", active=1, children=[Geometry("cube", "zero"), Geometry("cube", "one")])
    s = _scene(c, sw)
    s.cache.update()
    vis = visibility(s.cache)
    drawn = {s.cache.nodes[i].name for i in np.flatnonzero(vis)}
    assert {"Root", "Body", "sw", "one"} <= drawn
    assert not drawn & {"Box", "zero"}


# files ---------------------------------------------------------------------------------------------
def test_save_and_load_round_trip_keeps_operations_and_tree_and_re_evaluates():
    s = build_example("csg")
    text = dumps(s)
    assert '"kind": "csg"' in text and "positions" not in text  # the result is not saved
    s2 = loads(text)
    a = [n for n in s.nodes if isinstance(n, CSG)]
    b = [n for n in s2.nodes if isinstance(n, CSG)]
    assert [(n.id, n.name, n.operation, [k.id for k in n.children]) for n in a] == \
           [(n.id, n.name, n.operation, [k.id for k in n.children]) for n in b]
    assert b[0].material.diffuse == a[0].material.diffuse
    assert mesh_volume(b[0].mesh) == pytest.approx(mesh_volume(a[0].mesh), rel=1e-9)
    assert dumps(s2) == text


def test_a_file_without_csg_nodes_loads_as_before_and_a_bad_operation_is_refused():
    old = ('{"format": "frustum-scene", "version": 1, "root": "r", "nodes": ['
           '{"id": "r", "kind": "group", "name": "Root", "children": ["g"]},'
           '{"id": "g", "kind": "geometry", "primitive": "cube", "params": {"size": 1}}]}')
    assert [n.kind for n in loads(old).nodes] == ["group", "geometry"]
    bad = ('{"format": "frustum-scene", "version": 2, "root": "r", "nodes": ['
           '{"id": "r", "kind": "csg", "name": "Body", "operation": "xor", "children": []}]}')
    with pytest.raises(ValueError, match="Body.*'xor' is not one of union"):
        loads(bad)


# export --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("suffix", [".stl", ".obj", ".ply"])
def test_export_writes_a_watertight_mesh_with_the_volume(tmp_path, suffix):
    c = CSG("difference", "Body", children=[box(2.0), ball(0.8, at=(0.5, 0, 0))])
    _scene(c)
    out = tmp_path / f"body{suffix}"
    export_mesh(c.mesh, out)
    m = trimesh.load(out, force="mesh", process=True)
    assert m.is_watertight
    assert m.volume == pytest.approx(vol(c), rel=1e-5)


def test_export_refuses_a_bad_path_or_an_empty_mesh(tmp_path):
    c = CSG("union", "Body", children=[box(1.0)])
    _scene(c)
    with pytest.raises(ValueError, match="must end in .stl, .obj, .ply"):
        export_mesh(c.mesh, tmp_path / "body.txt")
    with pytest.raises(ValueError, match="body.stl"):
        export_mesh(c.mesh, tmp_path / "missing" / "body.stl")
    empty = CSG("intersection", children=[box(1.0), box(1.0, at=(4, 0, 0))])
    _scene(empty)
    with pytest.raises(ValueError, match="no triangles"):
        export_mesh(empty.mesh, tmp_path / "e.stl")


def test_copy_node_copies_the_fields_and_own_material_not_the_children():
    from renderer.scene import Material

    c = CSG("difference", "Body", color=(1, 0, 0, 1), children=[box(1.0)])
    c.material = Material("m", diffuse=(0.1, 0.2, 0.3, 1.0))
    d = c.copy_node()
    assert d.id != c.id and (d.name, d.operation, d.color) == ("Body", "difference", (1, 0, 0, 1))
    assert d.material is not c.material and d.material.diffuse == (0.1, 0.2, 0.3, 1.0)
    assert d.children == () and d.result is None


def test_a_background_result_is_installed_only_for_the_current_inputs():
    """What a host does with finished jobs, in the worst order: the newer job ends first."""
    cutter = ball(0.5)
    c = CSG("difference", "Body", children=[box(2.0), cutter])
    s = _scene(c)
    old_job = c.job()
    cutter.translation = (1.0, 0.0, 0.0)
    new_job = c.job()
    assert new_job.key != old_job.key
    v = s.state_version
    assert c.finish(new_job, new_job.run())
    assert s.state_version > v  # renderers hear of the new result
    newest = c.result
    assert not c.finish(old_job, old_job.run())  # stale: dropped
    assert c.result is newest
    assert mesh_volume(c.mesh) == pytest.approx(8.0 - mesh_volume(cutter.children[0].mesh) / 2, rel=1e-6)
    assert c.evaluations == 1  # (the installed job; the cached result serves ``mesh``)
    # a refusal for the current inputs is installed too, keeping the last good result
    bad = c.add_child(Geometry("plane", "Floor"))
    job = c.job()
    with pytest.raises(ValueError) as err:
        job.run()
    assert c.finish(job, error=str(err.value))
    assert c.error.startswith("CSG 'Body': operand 'Floor'") and c.result is newest
    c.remove_child(bad)
    assert c.mesh is newest and c.error is None


class _Host:
    """A scene's ``csg_host`` as the app's is: it takes jobs above a triangle count and hears
    every outcome of the evaluations done in place (jobs are run by the test, in any order)."""

    def __init__(self, threshold):
        self.threshold, self.jobs, self.reports = threshold, [], []

    def schedule(self, node, job):
        if job.triangles <= self.threshold:
            return False
        self.jobs.append((node, job))
        return True

    def report(self, node, error):
        self.reports.append((node.name, error))


def test_a_host_takes_big_jobs_and_the_last_result_stays_meanwhile():
    cutter = ball(0.5)
    c = CSG("difference", "Body", children=[box(2.0), cutter])
    s = _scene(c)
    s.csg_host = host = _Host(threshold=1_000)  # the ball has 48 x 48 quads: 4,000+ triangles
    assert c.mesh.triangle_count == 0 and c.pending and len(host.jobs) == 1
    node, job = host.jobs.pop()
    node.finish(job, job.run())
    first = c.mesh
    assert not c.pending and first.triangle_count > 0
    cutter.translation = (1.0, 0.0, 0.0)
    assert c.mesh is first and c.pending  # the last good result while the new one is made
    node, job = host.jobs.pop()
    node.finish(job, job.run())
    assert c.mesh is not first and not c.pending
    host.threshold = 10**9  # small again: evaluated in place, and reported
    cutter.translation = (0.0, 0.0, 0.0)
    _ = c.mesh
    assert host.reports == [("Body", None)] and not host.jobs


def test_picking_hits_the_result_not_the_operands():
    from renderer.spatial.picking import pick

    drill = Transform(translation=(0.0, 0.0, -2.0), name="drill place")
    drill.add_child(Geometry("cylinder", "Drill", params={"radius": 0.4, "height": 4.0, "slices": 32}))
    c = CSG("difference", "Drilled", children=[box(2.0), drill])
    s = _scene(c)
    down = np.array([0.0, 0.0, -1.0])
    assert pick(s, np.array([0.0, 0.0, 5.0]), down) is None  # through the hole
    hit = pick(s, np.array([0.7, 0.7, 5.0]), down)
    assert hit is not None and hit.node is c and hit.distance == pytest.approx(4.0, abs=1e-5)


def test_own_texture_and_colour_round_trip(tmp_path):
    from renderer.scene import Texture, load_scene, save_scene

    c = CSG("intersection", "Body", color=(0.2, 0.4, 0.6, 1.0), children=[box(2.0), ball(1.2)])
    c.texture = Texture("checks", image="builtin:checkerboard")
    s = _scene(c)
    save_scene(s, tmp_path / "s.json")
    c2 = next(n for n in load_scene(tmp_path / "s.json").nodes if isinstance(n, CSG))
    assert (c2.operation, c2.color, c2.texture.image) == ("intersection", (0.2, 0.4, 0.6, 1.0),
                                                          "builtin:checkerboard")
    assert c2.texture.name == "checks"
    assert mesh_volume(c2.mesh) == pytest.approx(vol(c), rel=1e-9)


def test_coplanar_faces_are_robust():
    # two unit cubes sharing a face, and a cube minus one that shares its top face
    u = CSG("union", children=[box(1.0), box(1.0, at=(1.0, 0, 0))])
    d = CSG("difference", children=[box(2.0), box(1.0, at=(0, 0, 0.5))])  # a pocket from the top face
    _scene(u, d)
    assert vol(u) == pytest.approx(2.0, rel=1e-9)
    assert vol(d) == pytest.approx(8.0 - 1.0, rel=1e-9)  # the pocket: z from 0 to 1, 1 x 1 across
    m = trimesh.Trimesh(u.mesh.positions, u.mesh.indices)
    m.merge_vertices()
    assert m.is_watertight


def test_clone_of_a_csg_node_is_a_csg_node_with_its_operands():
    """Edit > Duplicate / Make unique (scene.copy.clone) on a CSG node used to fail with
    "Geometry: unknown field 'operation'"."""
    from renderer.examples import build_example
    from renderer.scene.copy import clone
    from renderer.scene.csg import CSG

    scene = build_example("csg")
    top = next(n for n in scene.nodes
               if isinstance(n, CSG) and not any(isinstance(p, CSG) for p in n.parents))
    c = clone(top)
    assert isinstance(c, CSG) and c.operation == top.operation and c.id != top.id
    assert [k.name for k in c.children] == [k.name for k in top.children]
    assert abs(mesh_volume(c.mesh) - mesh_volume(top.mesh)) < 1e-6


def test_a_difference_whose_first_operand_is_hidden_is_empty():
    """Hiding the solid cut from used to make the cutters the result."""
    root = Group("Root")
    s = Scene(root)
    d = root.add_child(CSG("difference", "D"))
    a = d.add_child(Geometry("cube", "A", params={"size": 2.0}))
    d.add_child(Geometry("sphere", "B", params={"radius": 0.8}))
    assert mesh_volume(d.mesh) > 5.5  # 8 - 4/3 pi 0.8^3
    a.visible = False
    assert d.mesh.triangle_count == 0 and d in s
    a.visible = True
    assert mesh_volume(d.mesh) > 5.5  # 8 - 4/3 pi 0.8^3
