"""Everything Frustum saves, it loads; bad files give one line naming the file, node and field.

Regression tests for issue 8's items 1, 3, 7 and 8: relative mesh references, fields validated
one at a time in file order, unhashable / huge / deeply nested values, and graphs or files that
would exhaust the machine.
"""

import json
import os
import random
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from renderer.examples import EXAMPLES, build_example
from renderer.scene import (
    Camera,
    Geometry,
    Group,
    Light,
    Material,
    RenderState,
    Scene,
    SceneFormatError,
    Switch,
    Transform,
    dumps,
    load_scene,
    loads,
    save_scene,
)
from renderer.scene.limits import MAX_PATHS

ROOT = Path(__file__).resolve().parents[2]


def _doc(nodes, **top):
    return json.dumps({"format": "frustum-scene", "version": 1, "root": nodes[0]["id"],
                       "nodes": nodes, **top})


# 1. relative references ------------------------------------------------------------------------
def test_a_scene_opened_by_a_relative_path_saves_references_that_reopen(tmp_path, monkeypatch):
    sub = tmp_path / "sub"
    sub.mkdir()
    trimesh.creation.icosahedron().export(sub / "ico.ply")
    (sub / "scene.json").write_text(_doc([
        {"id": "r", "kind": "group", "children": ["m"]},
        {"id": "m", "kind": "geometry", "mesh": {"file": "ico.ply"}},
    ]))
    monkeypatch.chdir(tmp_path)
    scene = load_scene("sub/scene.json")
    assert Path(scene.find("m").source) == sub / "ico.ply"  # absolute in memory
    save_scene(scene, "sub/scene.json")
    saved = json.loads((sub / "scene.json").read_text())
    assert saved["nodes"][1]["mesh"] == {"file": "ico.ply"}  # relative to the file written
    again = load_scene("sub/scene.json")
    assert again.find("m").mesh.vertex_count == scene.find("m").mesh.vertex_count
    # saved elsewhere, the reference is rewritten relative to the new file
    (tmp_path / "other").mkdir()
    save_scene(again, "other/copy.json")
    assert json.loads((tmp_path / "other/copy.json").read_text())["nodes"][1]["mesh"] == \
        {"file": "../sub/ico.ply"}
    monkeypatch.chdir(sub)  # the current folder no longer matters
    assert load_scene(tmp_path / "other/copy.json").find("m").mesh.vertex_count == 12


def test_a_geometry_keeps_its_source_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    g = Geometry(mesh=trimesh.creation.box(), source="box.stl")
    assert g.source == str(tmp_path / "box.stl")


# 3. what Frustum saves, it loads ---------------------------------------------------------------
@pytest.mark.parametrize("key", sorted(EXAMPLES))
def test_every_example_reloads_after_a_save(key, tmp_path):
    scene = build_example(key)
    save_scene(scene, tmp_path / "e.json")
    again = load_scene(tmp_path / "e.json")
    assert dumps(again) == dumps(scene)


@pytest.mark.parametrize("camera", [
    dict(eye=(0, 0, 0), center=(0, 0, -1)),  # at the origin
    dict(eye=(0, 5, 0), center=(0, 0, 0), up=(0, 0, 1)),  # looking straight down
    dict(eye=(0, 0, -4), center=(0, 0, 1), up=(1, 0, 0)),
])
def test_cameras_that_needed_their_fields_in_one_order(camera, tmp_path):
    cam = Camera("cam", **camera)
    scene = Scene(Group("Root", children=[cam]))
    save_scene(scene, tmp_path / "c.json")
    again = load_scene(tmp_path / "c.json")
    assert np.allclose(again.find(cam.id).pose, cam.pose)


def test_light_with_constant_0_and_linear_1_reloads(tmp_path):
    light = Light("bulb", position=(0, 1, 0, 1))
    light.set_fields(constant_attenuation=0.0, linear_attenuation=1.0)
    scene = Scene(Group("Root", children=[light]))
    save_scene(scene, tmp_path / "l.json")
    assert load_scene(tmp_path / "l.json").find(light.id).linear_attenuation == 1.0


def _reordered(doc: dict, node_index: int, order) -> str:
    d = doc["nodes"][node_index]
    doc = dict(doc, nodes=list(doc["nodes"]))
    doc["nodes"][node_index] = {k: d[k] for k in order}
    return json.dumps(doc)


@pytest.mark.parametrize("make", [
    lambda: Camera("cam", eye=(0, 5, 0), center=(0, 0, 0), up=(0, 0, 1), near=0.5, far=50),
    lambda: Light("bulb", position=(0, 1, 0, 1), constant_attenuation=0, linear_attenuation=1),
    lambda: Transform(translation=(1, 2, 3), scale=(2, 0.5, 1), rotation=(0, 90, 0), order="SRT"),
])
def test_any_key_order_of_a_valid_node_loads(make):
    node = make()
    doc = json.loads(dumps(Scene(Group("Root", children=[node]))))
    keys = list(doc["nodes"][1])
    want = dumps(loads(json.dumps(doc)))
    rng = random.Random(8)
    orders = [list(reversed(keys))] + [rng.sample(keys, len(keys)) for _ in range(60)]
    for order in orders:
        assert dumps(loads(_reordered(doc, 1, order))) == want


# a property test: random valid scenes built through the API round-trip exactly --------------
_num = st.floats(-50, 50, allow_nan=False).map(lambda v: round(v, 3))
_vec3 = st.tuples(_num, _num, _num)
_pos = st.floats(0.1, 5, allow_nan=False).map(lambda v: round(v, 3))
_col = st.tuples(*[st.floats(0, 1).map(lambda v: round(v, 3))] * 4)


@st.composite
def _node(draw):
    kind = draw(st.sampled_from(["group", "transform", "matrix", "geometry", "material", "light",
                                 "camera", "switch", "state"]))
    if kind == "transform":
        return Transform(translation=draw(_vec3), rotation=draw(_vec3),
                         scale=draw(st.tuples(_pos, _pos, _pos)),
                         order=draw(st.sampled_from(["TRHS", "SRT", "RT", "T", "HSRT"])))
    if kind == "matrix":
        from renderer import math as fm

        return Transform(fm.translate(*draw(_vec3)) @ fm.rotate(draw(_num), 0, 1, 1))
    if kind == "geometry":
        g = Geometry(draw(st.sampled_from(["cube", "sphere", "icosahedron", "torus", "plane"])),
                     color=draw(_col))
        if draw(st.booleans()):
            g.get_material().set_fields(diffuse=draw(_col), shininess=draw(st.floats(0, 128)))
        return g
    if kind == "material":
        return Material(diffuse=draw(_col), specular=draw(_col), shininess=draw(st.floats(0, 128)))
    if kind == "light":
        light = Light(position=draw(_vec3) + (draw(st.sampled_from([0.0, 1.0])),), diffuse=draw(_col))
        if light.position[3] == 1.0:
            c, lin = draw(st.sampled_from([(0.0, 1.0), (1.0, 0.0), (0.5, 0.25)]))
            light.set_fields(constant_attenuation=c, linear_attenuation=lin)
            light.spot_cutoff = draw(st.sampled_from([180.0, 30.0, 90.0]))
        return light
    if kind == "camera":
        eye = draw(_vec3)
        center = draw(_vec3)
        if np.linalg.norm(np.subtract(eye, center)) < 0.5:
            center = (eye[0], eye[1], eye[2] - 1)
        fwd = np.subtract(center, eye)
        up = draw(st.sampled_from([(0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)]))
        if np.linalg.norm(np.cross(fwd, up)) < 1e-3 * np.linalg.norm(fwd):
            up = (up[1], up[2], up[0])
        return Camera(eye=eye, center=center, up=up, near=draw(_pos), far=100.0,
                      projection=draw(st.sampled_from(["perspective", "orthographic", "frustum"])))
    if kind == "switch":
        return Switch(active=draw(st.integers(-1, 3)))
    if kind == "state":
        return RenderState(polygon_mode=draw(st.sampled_from([None, "line", "fill"])),
                           lighting=draw(st.sampled_from([None, True, False])))
    return Group()


@st.composite
def _scene(draw):
    root = Group("Root")
    groups = [root]
    for node in draw(st.lists(_node(), min_size=1, max_size=25)):
        parent = draw(st.sampled_from(groups))
        parent.add_child(node)
        groups.append(node)
        if draw(st.integers(0, 5)) == 0 and len(groups) > 2:  # share it under a second parent
            other = draw(st.sampled_from(groups))
            try:
                other.add_child(node)
            except ValueError:
                pass
    scene = Scene(root)
    cams = [n for n in scene.nodes if isinstance(n, Camera)]
    if cams and draw(st.booleans()):
        scene.active_camera = draw(st.sampled_from(cams))
    return scene


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_scene())
def test_random_valid_scenes_save_and_load_equal(scene):
    text = dumps(scene)
    again = loads(text)
    assert dumps(again) == text
    from renderer.scene.scene import subtree_instances

    assert again._instances == subtree_instances(again.root) == scene._instances
    for n in scene.nodes:
        assert np.allclose(again.world_matrices(again.find(n.id)), scene.world_matrices(n))
        assert len(again.find(n.id).parents) == len(n.parents)


# 7. values that used to crash the loader --------------------------------------------------------
_BASE = [{"id": "r", "kind": "group", "name": "Root", "children": ["g"]},
         {"id": "g", "kind": "geometry", "name": "Box", "primitive": "cube"}]


def _mutate(path, value, base=None):
    doc = json.loads(_doc(json.loads(json.dumps(base or _BASE))))
    target = doc
    for k in path[:-1]:
        target = target[k]
    target[path[-1]] = value
    return json.dumps(doc)


@pytest.mark.parametrize("path, value, where", [
    (["root"], ["R"], "'root'"),
    (["nodes", 0, "children"], [["x"]], "nodes[0]"),
    (["active_camera"], {}, "'active_camera'"),
    (["nodes", 1, "primitive"], ["cube"], "nodes[1] (Box)"),
    (["nodes", 1, "params"], {"size": [1, 2]}, "nodes[1] (Box)"),
    (["nodes", 1, "id"], ["g"], "nodes[1] (Box)"),
    (["nodes", 1, "kind"], {"a": 1}, "nodes[1] (Box)"),
    (["nodes", 1, "name"], 2 ** 70, "nodes[1]"),
    (["nodes", 1, "color"], [1, "x", 0, 1], "nodes[1] (Box)"),
    (["nodes", 1, "visible"], "yes", "nodes[1] (Box)"),
    (["settings"], {"point_size": 2 ** 64}, "settings"),
    (["settings"], {"cull": ["back"]}, "settings"),
    (["settings"], {"fog_mode": {}}, "settings"),
    (["nodes", 1, "material"], {"shininess": [1]}, "Box material' shininess"),
    (["nodes", 1, "mesh"], None, "nodes[1] (Box)"),
])
def test_unhashable_and_wrong_type_values_name_file_node_and_field(path, value, where):
    text = _mutate(path, value)
    if path == ["nodes", 1, "mesh"]:
        text = text.replace('"primitive": "cube", ', "")
    with pytest.raises(SceneFormatError) as info:
        loads(text, None, "bad.json")
    msg = str(info.value)
    assert msg.startswith("bad.json: ") and where in msg and "\n" not in msg


@pytest.mark.parametrize("name", ["\n\t", "two\nlines", "tab\there\r"])
def test_a_node_name_with_line_breaks_still_gives_one_line(name):
    # found by the mutation fuzz (test_scene_mutation_fuzz): the name went into the message raw
    text = _mutate(["nodes", 1, "name"], name).replace('"primitive": "cube"', '"primitive": "cub"')
    with pytest.raises(SceneFormatError) as info:
        loads(text, None, "bad.json")
    msg = str(info.value)
    assert msg.startswith("bad.json: nodes[1] (") and "\n" not in msg and "\r" not in msg, msg
    assert repr(name)[1:-1][:6] in msg  # shown escaped


@pytest.mark.parametrize("key", ["clear_color", "lighting", "shading", "fog_density"])
def test_a_null_scene_setting_is_refused_not_dropped_on_the_next_save(key):
    # found by the mutation fuzz: null loaded as "inherit", the save left it out, and the file
    # then reloaded with the default: load, save, load was not what was loaded
    with pytest.raises(SceneFormatError, match=rf"^bad\.json: settings: '{key}' is null"):
        loads(_mutate(["settings"], {key: None}), None, "bad.json")
    state = _mutate(["nodes", 1], {"id": "g", "kind": "render_state", "clear_color": None})
    assert loads(state).find("g").clear_color is None  # in a render state node null inherits


@pytest.mark.parametrize("literal", ["1e999", "-1e999"])
def test_numbers_beyond_double_precision_name_node_and_field(literal):
    text = _doc(_BASE).replace('"kind": "geometry"', f'"kind": "geometry", "color": [{literal}, 0, 0]')
    with pytest.raises(SceneFormatError, match=r"^bad\.json: nodes\[1\] \(Box\): .*color"):
        loads(text, None, "bad.json")


@pytest.mark.parametrize("literal", [str(2 ** 64), "-" + str(2 ** 70), "1" * 5000, "1e999"])
def test_huge_whole_numbers_name_node_and_field(literal):
    text = _doc([{"id": "r", "kind": "switch", "name": "Sw", "active": 0}])
    text = text.replace('"active": 0', f'"active": {literal}')
    with pytest.raises(SceneFormatError, match=r"^bad\.json: nodes\[0\] \(Sw\): .*active"):
        loads(text, None, "bad.json")


def test_huge_values_in_a_switch_index_or_a_matrix():
    nodes = [{"id": "r", "kind": "switch", "active": 2 ** 40, "children": []}]
    with pytest.raises(SceneFormatError, match=r"nodes\[0\].*active"):
        loads(_doc(nodes), None, "f.json")
    nodes = [{"id": "r", "kind": "transform", "mode": "matrix", "matrix": [1e308] * 16}]
    with pytest.raises(SceneFormatError, match=r"nodes\[0\]"):
        loads(_doc(nodes), None, "f.json")


def test_deeply_nested_json_is_one_line():
    text = _doc(_BASE)[:-1] + ', "extra": ' + "[" * 100_000 + "]" * 100_000 + "}"
    with pytest.raises(SceneFormatError, match="nested too deeply"):
        loads(text, None, "deep.json")


def test_messages_never_repeat_a_huge_value():
    for path, value in [(["nodes", 1, "primitive"], "x" * 1_000_000),
                        (["nodes", 1, "color"], [0.5] * 300_000),
                        (["root"], "r" * 1_000_000),
                        (["nodes", 1, "bogus" * 100_000], 1)]:
        with pytest.raises(SceneFormatError) as info:
            loads(_mutate(path, value), None, "big.json")
        assert len(str(info.value)) < 400, str(info.value)[:500]


def test_a_long_mesh_name_is_a_message(tmp_path):
    nodes = [{"id": "r", "kind": "group", "children": ["m"]},
             {"id": "m", "kind": "geometry", "mesh": {"file": "x" * 300 + ".ply"}}]
    with pytest.raises(SceneFormatError, match=r"nodes\[1\]"):
        loads(_doc(nodes), tmp_path, "long.json")


def test_the_cli_exits_2_with_one_line_for_a_bad_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(_mutate(["root"], ["R"]))
    r = subprocess.run([sys.executable, "-m", "app.cli", "render", str(bad),
                        "-o", str(tmp_path / "o.png")], cwd=ROOT, capture_output=True, text=True,
                       timeout=120, env={**os.environ, "QT_QPA_PLATFORM": "offscreen"})
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert "bad.json" in r.stderr and "'root'" in r.stderr


# 8. graphs and files that would exhaust the machine --------------------------------------------
def test_a_dag_with_two_to_the_forty_paths_is_refused():
    nodes = []
    for i in range(40):
        nodes.append({"id": f"n{i}", "kind": "group", "children": [f"a{i}", f"b{i}"]})
        nodes.append({"id": f"a{i}", "kind": "transform", "translation": [1, 0, 0],
                      "children": [f"n{i + 1}"]})
        nodes.append({"id": f"b{i}", "kind": "transform", "translation": [0, 1, 0],
                      "children": [f"n{i + 1}"]})
    nodes.append({"id": "n40", "kind": "geometry", "primitive": "cube"})
    text = _doc(nodes)
    assert len(text) < 10_000
    with pytest.raises(SceneFormatError, match=f"limit is {MAX_PATHS:,}"):
        loads(text, None, "bomb.json")


def test_cycles_in_the_file_are_refused():
    nodes = [{"id": "r", "kind": "group", "children": ["a"]},
             {"id": "a", "kind": "group", "name": "A", "children": ["b"]},
             {"id": "b", "kind": "group", "name": "B", "children": ["a"]}]
    with pytest.raises(SceneFormatError, match="cycle"):
        loads(_doc(nodes), None, "c.json")
    nodes = [{"id": "r", "kind": "group", "children": ["r"]}]
    with pytest.raises(SceneFormatError, match="cycle"):
        loads(_doc(nodes), None, "c.json")


@pytest.mark.parametrize("name, nid", [("x" * 1000, "b"), ("B", "i" * 100_000), ("two\nlines", "b\nc")])
def test_cycle_messages_with_long_or_multiline_names_and_ids_are_one_short_line(name, nid):
    # found by make stress's 2,500-file fuzz: the cycle message repeated a 1,000-character name
    for nodes in ([{"id": "r", "kind": "group", "children": ["a"]},
                   {"id": "a", "kind": "group", "name": name, "children": [nid]},
                   {"id": nid, "kind": "group", "name": name, "children": ["a"]}],
                  [{"id": nid, "kind": "group", "name": name, "children": [nid]}]):
        with pytest.raises(SceneFormatError, match="cycle") as info:
            loads(_doc(nodes), None, "c.json")
        msg = str(info.value)
        assert len(msg) < 400 and "\n" not in msg and msg.startswith("c.json: "), msg[:500]


@pytest.mark.timeout(60)
@pytest.mark.parametrize("shape", ["flat", "deep"])
def test_forty_thousand_children_or_twenty_thousand_levels_load(shape, tmp_path):
    n = 40_000 if shape == "flat" else 20_000
    nodes = [{"id": "r", "kind": "group", "children": []}]
    for i in range(n):
        nodes.append({"id": f"t{i}", "kind": "transform", "translation": [0.001, 0, 0], "children": []})
        (nodes[0] if shape == "flat" else nodes[-2])["children"].append(f"t{i}")
    scene = loads(_doc(nodes), None, "big.json")
    assert len(scene.nodes) == n + 1
    last = scene.find(f"t{n - 1}")
    want = 0.001 * (n if shape == "deep" else 1)
    assert scene.world_matrix(last)[0, 3] == pytest.approx(want)


def test_a_scene_file_that_is_a_fifo_or_a_folder_is_refused_at_once(tmp_path):
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    with pytest.raises(SceneFormatError, match="FIFO"):
        load_scene(fifo)
    with pytest.raises(SceneFormatError, match="folder"):
        load_scene(tmp_path)


def test_instancing_that_would_pass_the_path_limit_is_refused():
    from renderer.scene.scene import paths_to, subtree_instances

    root = Group("Root")
    scene = Scene(root)
    node = root.add_child(Group("L0"))
    for i in range(1, 30):  # each level holds the one below twice: paths double per level
        nxt = Group(f"L{i}")
        try:
            a, b = node.add_child(Transform(name=f"a{i}")), node.add_child(Transform(name=f"b{i}"))
            a.add_child(nxt)
            b.add_child(nxt)
        except ValueError as exc:
            assert f"limit is {MAX_PATHS:,}" in str(exc) and 2 ** i > MAX_PATHS / 4
            break
        node = nxt
    else:
        pytest.fail("2^29 instances were accepted")
    assert subtree_instances(root) == scene._instances <= MAX_PATHS
    assert paths_to(node, scene) == len(scene.cache.instances(node))  # the cache agrees
    assert len(scene.cache.nodes) == scene._instances
    node.parents[0].parents[0].remove_child(node.parents[0])  # removing takes instances away
    scene.cache.update()
    assert subtree_instances(root) == scene._instances == len(scene.cache.nodes)
