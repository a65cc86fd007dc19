"""Animation nodes and the scene clock: interpolation, slerp, determinism, files, refusals."""

import math

import numpy as np
import pytest

from renderer import math as fm
from renderer.examples import THETA, build_example
from renderer.scene import Geometry, Group, Keyframes, Scene, SceneFormatError, Spin, dumps, loads
from renderer.scene.animation import animated_nodes
from renderer.scene.keys import Key, check_keys, ease, pose_at


def _keyed(**kw):
    root = Group("Root")
    s = Scene(root)
    k = root.add_child(Keyframes("Mover", **kw))
    k.add_child(Geometry("cube", "cube"))
    return s, k


def test_spin_is_glrotate_of_phase_plus_rate_times_t():
    s = Scene()
    sp = s.root.add_child(Spin("s", axis=(1, 1, 0), rate=60.0, phase=30.0))
    assert np.allclose(sp.matrix, fm.rotate(30, 1, 1, 0))
    s.seek(2.5)
    assert np.allclose(sp.matrix, fm.rotate(30 + 150, 1, 1, 0), atol=1e-12)
    assert sp.angle_at(2.5) == 180.0 and sp.angle_at(-1.0) == 330.0
    s.update(0.5)  # the course's theta += ...: the clock moves on by dt
    assert s.time == 3.0 and np.allclose(sp.matrix, fm.rotate(210, 1, 1, 0))


def test_seek_is_a_pure_function_of_time():
    a, b = build_example("colorcube"), build_example("colorcube")
    for dt in (0.016, 0.5, 1.3, 0.016):  # a played clock ...
        a.update(dt)
    b.seek(7.0)  # ... and a jump elsewhere, then to the same time
    b.seek(a.time)
    geo_a = next(n for n in a.nodes if n.kind == "geometry")
    geo_b = next(n for n in b.nodes if n.kind == "geometry")
    assert np.array_equal(a.world_matrix(geo_a), b.world_matrix(geo_b))
    b.seek(0.0)
    assert np.allclose(b.world_matrix(geo_b)[:3, :3],
                       fm.euler_matrix((THETA, 1.5 * THETA, 0), "XYZ")[:3, :3])


def test_world_cache_follows_the_clock_and_edits():
    s, k = _keyed(keys=[Key(0.0), Key(2.0, translation=(4, 0, 0))])
    cube = k.children[0]
    s.seek(1.0)
    assert np.allclose(s.world_matrix(cube)[:3, 3], (2, 0, 0))
    k.keys = [Key(0.0), Key(2.0, translation=(0, 8, 0))]  # an edit poses at the scene's time
    assert np.allclose(s.world_matrix(cube)[:3, 3], (0, 4, 0))
    assert animated_nodes(s) == [k]


def test_linear_step_and_smooth_interpolation():
    for interp, want in (("linear", 0.25), ("step", 0.0), ("smooth", 0.25 * 0.25 * (3 - 0.5))):
        keys = check_keys([Key(1.0, (0, 0, 0), interpolation=interp), Key(3.0, (8, 0, 0))], "k")
        assert np.allclose(pose_at(keys, 1.5)[:3, 3], (8 * want, 0, 0)), interp
    assert ease(0.5, "smooth") == 0.5 and ease(1.0, "smooth") == 1.0 and ease(0.99, "step") == 0.0
    keys = check_keys([Key(1.0, scale=(1, 1, 1)), Key(3.0, scale=(3, 1, 1))], "k")
    assert np.allclose(pose_at(keys, 2.0)[0, 0], 2.0)
    assert np.allclose(pose_at(keys, -5.0), np.eye(4))  # before the first key: the first pose
    assert np.allclose(pose_at(keys, 9.0), fm.scale(3, 1, 1))  # after the last: the last


def test_rotation_keys_slerp_about_one_axis_at_a_constant_rate():
    keys = check_keys([Key(0.0, rotation=(0, 0, 0)), Key(1.0, rotation=(0, 120, 0))], "k")
    for u in (0.1, 0.25, 0.5, 0.9):
        assert np.allclose(pose_at(keys, u), fm.rotate(120 * u, 0, 1, 0), atol=1e-9), u
    # the shorter arc: from 10 to 350 degrees about x goes back through 0, not forwards
    keys = check_keys([Key(0.0, rotation=(10, 0, 0)), Key(1.0, rotation=(350, 0, 0))], "k")
    assert np.allclose(pose_at(keys, 0.5), np.eye(4), atol=1e-9)
    q = fm.slerp(fm.Quat.from_axis_angle(0, (0, 0, 1)), fm.Quat.from_axis_angle(90, (0, 0, 1)), 0.5)
    assert math.isclose(q.to_axis_angle()[0], 45.0)


def test_loop_and_pingpong():
    keys = [Key(0.0), Key(2.0, translation=(2, 0, 0))]
    s, k = _keyed(keys=keys, loop="loop")
    assert np.allclose(k.matrix_at(2.5)[:3, 3], (0.5, 0, 0))
    k.loop = "pingpong"
    assert np.allclose(k.matrix_at(2.5)[:3, 3], (1.5, 0, 0))
    assert np.allclose(k.matrix_at(4.5)[:3, 3], (0.5, 0, 0))
    k.loop = "clamp"
    assert np.allclose(k.matrix_at(2.5)[:3, 3], (2, 0, 0))


def test_add_and_remove_keys():
    s, k = _keyed(keys=[Key(0.0), Key(2.0, translation=(2, 0, 0), rotation=(0, 90, 0))])
    keys = k.with_key(1.0)  # the pose there now
    assert [x.time for x in keys] == [0.0, 1.0, 2.0]
    assert np.allclose(keys[1].translation, (1, 0, 0)) and np.allclose(keys[1].rotation, (0, 45, 0))
    with pytest.raises(ValueError, match="Keyframes 'Mover' has a key at 2 s already"):
        k.with_key(2.0)
    assert k.without_key(0) == k.keys[1:]
    with pytest.raises(ValueError, match="no key 5"):
        k.without_key(5)


def test_round_trip_through_the_file():
    s = build_example("1a")
    root = s.root
    k = root.add_child(Keyframes("Mover", loop="pingpong", keys=[
        Key(0.0, (1, 2, 3), (10, 20, 30), (1, 2, 1), "smooth"), Key(1.5, (0, 0, 0), interpolation="step")]))
    s2 = loads(dumps(s))
    for n in s.nodes:
        m = s2.find(n.id)
        assert type(m) is type(n) and m.kind == n.kind
        for f in ("axis", "rate", "phase", "keys", "loop"):
            if hasattr(n, f):
                assert getattr(m, f) == getattr(n, f), f
    assert dumps(s2) == dumps(s)
    s.seek(0.7)
    s2.seek(0.7)
    assert np.array_equal(s.find(k.id).matrix, s2.find(k.id).matrix)
    # object form of a key is read too (hand-written files)
    text = dumps(s).replace('"loop": "pingpong"', '"loop": "loop"')
    assert loads(text).find(k.id).loop == "loop"


@pytest.mark.parametrize("field,value,message", [
    ("rate", "fast", "Spin 'Turner' rate: expected a number"),
    ("rate", 1e9, "Spin 'Turner' rate: 1e+09 is outside"),
    ("axis", [0, 0, 0], "Spin 'Turner' axis: [0.0, 0.0, 0.0] is not an axis"),
    ("phase", None, "Spin 'Turner' phase: expected a number"),
])
def test_bad_spin_values_are_refused_in_one_line(field, value, message):
    s = build_example("1a")
    spin = next(n for n in s.nodes if n.kind == "spin")
    spin.name = "Turner"
    d = __import__("json").loads(dumps(s))
    node = next(n for n in d["nodes"] if n["kind"] == "spin")
    node[field] = value
    with pytest.raises(SceneFormatError) as e:
        loads(__import__("json").dumps(d))
    assert message in str(e.value) and "\n" not in str(e.value)
    before = spin.matrix.copy()
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]").split(":")[0]):
        setattr(spin, field, value)
    assert np.array_equal(spin.matrix, before)  # nothing half-applied


@pytest.mark.parametrize("keys,message", [
    ("now", "Keyframes 'Mover' keys: expected a list of keys"),
    ([[0, [0, 0, 0]], [0, [1, 0, 0]]], "two keys at time 0 s"),
    ([[float("nan")]], "keys[0] time: nan is not a time"),
    ([[0, [0, 0, 0], [0, 0, 0], [1, 0, 1]]], "keys[0] scale: [1.0, 0.0, 1.0] has a zero component"),
    ([[0, [0, 0, 0], [0, 0, 0], [1, 1, 1], "cubic"]], "keys[0] interpolation: 'cubic' is not one of"),
    ([{"time": 1, "speed": 2}], "keys[0]: unknown key field 'speed'"),
    ([[1, "up"]], "keys[0] translation: expected 3 numbers"),
])
def test_bad_keys_are_refused_naming_node_and_field(keys, message):
    s, k = _keyed(keys=[Key(0.0)])
    with pytest.raises(ValueError) as e:
        k.keys = keys
    assert message in str(e.value) and "\n" not in str(e.value)
    assert k.keys == (Key(0.0),)


def test_course_examples_animate():
    for key, n in (("1a", 1), ("1j", 1), ("colorcube", 2)):
        s = build_example(key)
        spins = [x for x in s.nodes if x.kind == "spin"]
        assert len(spins) == n and all(x.rate > 0 for x in spins), key
        geo = next(x for x in s.nodes if x.kind == "geometry")
        w0 = s.world_matrix(geo).copy()
        s.update(0.25)
        assert not np.allclose(s.world_matrix(geo), w0), key


def test_many_keyframes_nodes_pose_together_as_each_alone():
    from renderer.scene.keys import INTERPOLATIONS, LOOPS, KeyPack, key_pose

    rng = np.random.default_rng(7)
    tracks = []
    for j in range(40):
        times = np.sort(rng.choice(np.arange(-20, 40), size=int(rng.integers(0, 5)), replace=False)) / 4
        keys = check_keys([Key(float(t), tuple(rng.normal(size=3)), tuple(rng.uniform(-180, 180, 3)),
                               tuple(rng.uniform(0.2, 3, 3)), INTERPOLATIONS[j % 3]) for t in times], "k")
        tracks.append((keys, LOOPS[j % 3]))
    pack = KeyPack(tracks)
    for t in (-7.0, -0.3, 0.0, 0.8, 2.6, 11.1):
        many = pack.matrices(t)
        for j, (keys, loop) in enumerate(tracks):
            assert np.array_equal(many[j], pose_at(keys, t, loop)), (j, t)  # the same bits
            tr, q, sc = key_pose(keys, t, loop)  # the one-key-at-a-time reference
            ref = fm.translate(*tr) @ q.matrix() @ fm.scale(*sc)
            assert np.allclose(many[j], ref, atol=1e-9), (j, t)


def test_gl_calls_say_what_the_nodes_are_now():
    s = build_example("1a")
    spin = next(n for n in s.nodes if n.kind == "spin")
    s.seek(1.0)
    (text, m), = spin.gl_calls()
    assert text.startswith("glRotatef(90, 1, 1, 0)") and np.allclose(m, spin.matrix)
    s2, k = _keyed(keys=[Key(0.0), Key(2.0, (2, 0, 0), (0, 90, 0), (3, 1, 1))])
    s2.seek(1.0)
    calls = k.gl_calls()
    assert [c[0].split("(")[0] for c in calls] == ["glTranslatef", "glRotatef", "glScalef"]
    prod = calls[0][1] @ calls[1][1] @ calls[2][1]
    assert np.allclose(prod, k.matrix)


def test_a_keyframes_node_with_no_keys_poses_as_the_identity_wherever_it_comes():
    """(Found in review: a keyless track after the others indexed one past the last key, so every
    seek raised IndexError: Remove on a node's last key, or a file with "keys": [].)"""
    s, k = _keyed(keys=[Key(0.0), Key(1.0, (1, 0, 0))])
    empty = s.root.add_child(Keyframes("no keys yet"))
    s.seek(0.5)
    assert np.allclose(k.matrix[:3, 3], (0.5, 0, 0)) and np.array_equal(empty.matrix, np.eye(4))
    k.keys = k.without_key(1)
    k.keys = k.without_key(0)  # both empty now
    s.seek(0.75)
    assert np.array_equal(k.matrix, np.eye(4)) and np.array_equal(empty.matrix, np.eye(4))


@pytest.mark.parametrize("axis", [(1e-200, 0.0, 0.0), (1e300, 0.0, 0.0), (0.0, 0.0, 0.0)])
def test_an_axis_too_short_or_too_long_is_refused_and_nothing_changes(axis):
    """(Found in review: 1e-200 was stored before the rotation refused it, leaving a node whose
    file would not load; 1e300 overflowed to an all-zero matrix.)"""
    from renderer.scene import Redisplay

    s = Scene(Group("root"))
    spin, red = s.root.add_child(Spin("spin")), s.root.add_child(Redisplay("red"))
    for node in (spin, red):
        before = (node.axis, None, node.local_matrix.copy())
        with pytest.raises(ValueError, match="axis"):
            node.axis = axis
        assert node.axis == before[0] and np.array_equal(node.local_matrix, before[2])
    s.seek(1.0)
    assert loads(dumps(s)) is not None


def test_redisplay_without_reset_carries_as_the_course_loop_does_forwards_and_back():
    """The closed form of C_k (rotations about one axis commute) against the course's loop,
    redisplay by redisplay, and a seek back gives what the way forward gave."""
    from renderer.scene import Redisplay

    rng = np.random.default_rng(7)
    for _ in range(4):
        theta0, step = rng.uniform(-90, 90), rng.uniform(-5, 5)
        axis, carry = tuple(rng.uniform(-1, 1, 3)), tuple(rng.uniform(-1, 1, 3))
        s = Scene(Group("root"))
        r = s.root.add_child(Redisplay("r", reset=False, rate=10.0, theta0=theta0, step=step,
                                       axis=axis, carry=carry))
        c, seen = np.eye(4), {}
        for k in range(0, 120):
            s.seek(k / 10.0)
            assert r.count() == k
            want = c @ fm.rotate(theta0 + k * step, *axis)
            np.testing.assert_allclose(r.local_matrix, want, atol=1e-9)
            seen[k] = r.local_matrix.copy()
            c = c @ fm.rotate(theta0 + k * step, *axis) @ fm.translate(*carry)
        for k in (97, 3, 0, 119):
            s.seek(k / 10.0)
            np.testing.assert_allclose(r.local_matrix, seen[k], atol=1e-12)


def test_a_key_added_while_looping_takes_the_kind_of_the_segment_it_falls_in():
    """(Found in review: the segment was looked up with the unlooped time.)"""
    s, k = _keyed(keys=[Key(0.0, interpolation="step"), Key(1.0, (1, 0, 0), interpolation="smooth"),
                        Key(2.0, (2, 0, 0))], loop="loop")
    assert k.pose_at(2.5).interpolation == "step"  # 2.5 s loops back to 0.5 s: the first segment
    assert k.pose_at(1.5).interpolation == "smooth"
