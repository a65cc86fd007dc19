"""Issue 11 item 5: the course's missing examples (1b, 1c-open, 1e/1f, 1g, the appendix's colour
cube, Example 4), the console programs 2/3/3a/4 against the numbers the course prints, traversal
orders worked out by hand, 1e/1f animation through Scene.update, the course's tessellations."""

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from renderer import math as fm
from renderer.course_programs import fmt, run
from renderer.examples import EXAMPLES, build_example
from renderer.geometry import build
from renderer.scene import Geometry, Group, Redisplay, Scene, SceneFormatError, dumps, loads
from renderer.traversal_print import traversal_lines, visit_order

ROOT = Path(__file__).resolve().parents[2]
COURSE = Path("/work/shared/seeds/000_e77c1d945ed2620e.txt")  # (not on every machine: CI's)


def course_text() -> str | None:
    """The course notes, where this machine has them (the checks against the printed text run
    there; the numbers the course prints are also written into the tests below)."""
    return COURSE.read_text(encoding="utf-8") if COURSE.exists() else None


# Example 4's output as the course prints it
EXAMPLE_4_OUTPUT = ["Creating Scene Objects", "Updating Dummy Root scene object",
                    "Updating Dummy A scene object", "Updating Dummy AA scene object",
                    "Updating Dummy AB scene object", "Updating Dummy ABA scene object",
                    "Updating Dummy AC scene object", "Updating Dummy B scene object",
                    "Scene Updated", "Press any key to continue . . ."]
NEW = {"1b": "1.3.1", "1c-open": "1.3.1", "1e": "1.3.6", "1f": "1.3.7", "1e-drift": "1.3.7",
       "1g": "1.3.8", "colorcube-course": "4.2.1", "4": "2.2.1"}


def frustum(*args):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


def test_frustum_examples_lists_each_new_example_with_its_section():
    out = frustum("examples")
    assert out.returncode == 0, out.stderr
    for key, section in NEW.items():
        line = next(ln for ln in out.stdout.splitlines() if ln.startswith(f"example:{key} "))
        assert f"[course {section} " in line, line
    keys = list(EXAMPLES)  # listed in the course's order
    assert keys.index("1a") < keys.index("1b") < keys.index("1c") < keys.index("1c-open")
    assert keys.index("1e") < keys.index("1f") < keys.index("1g") < keys.index("1j")


# the console programs -----------------------------------------------------------------------
def test_example_2_prints_the_vector_results():
    out = run("2").output
    assert out[:3] == ("Vector a=(1,2,3)", "Vector b=(1,2,4)", "Vector c=(1,2,1)")
    assert out[3] == f"a has magnitude={math.sqrt(14):.6g}" == "a has magnitude=3.74166"
    assert out[4] == "The cross product of axb=(2,-1,0)"
    assert out[5] == "The dot product of a.b=17"
    assert out[6] == "Vector d=a+b+(c*2.0f) gives=(4,8,9)"
    # normalize() returns the length: the line prints |d|, and the notes say so
    assert out[7] == "Normalise d gives=12.6886" and math.isclose(math.sqrt(161), 12.6886, abs_tol=5e-5)
    assert any("length" in n and "(0.315244,0.630488,0.709299)" in n for n in run("2").notes)


def test_example_3_prints_me_and_mr():
    out = run("3").output
    assert out[0] == "Matrix M: :{" and out[1] == "\t11 12 13 14 "
    assert "Vector f= Me: :(130,230,330,430)" in out
    i = out.index("Matrix N= MR: :{")
    assert out[i + 1:i + 6] == ("\t5.5 6 6.5 14 ", "\t10.5 11 11.5 24 ", "\t15.5 16 16.5 34 ",
                                "\t20.5 21 21.5 44 ", "}")


def test_example_3a_gives_the_courses_p_prime():
    out = run("3a").output
    assert "Point P: (1,2,3,1)" in out
    assert out[-1] == "Point P' = MP: (4,6,8,1)"
    text = course_text()
    if text is not None:
        assert "[4 \\ 6 \\ 8 \\ 1]^T" in text  # what the course prints: the same point


def test_example_4_prints_exactly_the_courses_output():
    assert [ln.strip() for ln in run("4").output] == EXAMPLE_4_OUTPUT
    text = course_text()
    if text is not None:  # (and the lines above are the course's)
        i = text.index("The output of this application is:")
        printed = [ln.strip() for ln in text[i:i + 800].splitlines()
                   if ln.startswith(("Creating", "Updating", "Scene Updated", "Press any"))]
        assert printed == EXAMPLE_4_OUTPUT


def test_cout_formatting():
    assert fmt(3.0) == "3" and fmt(0.5) == "0.5" and fmt(1 / 3) == "0.333333" and fmt(-0.0) == "-0"
    with pytest.raises(ValueError, match="no course program '9'"):
        run("9")


# traversal printouts ------------------------------------------------------------------------
def _small():
    r = Group("R")
    a, b = r.add_child(Group("A")), r.add_child(Group("B"))
    a.add_child(Group("A1"))
    shared = a.add_child(Group("S"))
    b.add_child(shared)  # one node under two parents: one visit per path
    shared.add_child(Group("S1"))
    return Scene(r)


@pytest.mark.parametrize("order, names", [
    ("dfs-pre", "R A A1 S S1 B S S1"),
    ("dfs-post", "A1 S1 S A S1 S B R"),
    ("bfs", "R A B A1 S S S1 S1"),
])
def test_traversal_orders_by_hand(order, names):
    got = [p[-1].name for p in visit_order(_small(), order)]
    assert got == names.split()


def test_traversal_lines_tree_and_course_styles():
    lines = traversal_lines(_small(), "bfs")
    assert lines[0] == "1. R  (group, depth 0)" and lines[-1] == "      8. S1  (group, depth 3)"
    assert traversal_lines(_small(), "dfs-pre", "course")[1] == "Updating A scene object"
    assert traversal_lines(_small(), "dfs-pre", limit=3)[-1].startswith("... (more than 3 visits")
    with pytest.raises(ValueError, match="traversal order 'up'"):
        visit_order(_small(), "up")


def test_cli_course_and_traverse():
    out = frustum("course", "3a")
    assert out.returncode == 0 and "Point P' = MP: (4,6,8,1)" in out.stdout and "notes" in out.stdout
    out = frustum("traverse", "example:4", "--order", "dfs-post", "--style", "course")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[0] == "Updating Dummy AA scene object"
    assert out.stdout.splitlines()[-1] == "Updating Dummy Root scene object"
    bad = frustum("traverse", "no-such-scene")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert frustum("course", "7").returncode == 2


# 1e / 1f / 1e-drift ---------------------------------------------------------------------------
def _sphere_centres(scene):
    out = {}
    for n in scene.nodes:
        if n.kind == "geometry":
            out[n.name.split()[1]] = scene.world_matrix(n)[:3, 3].copy()
    return out


def _redisplay(scene):
    return next(n for n in scene.nodes if n.kind == "redisplay")


def test_1e_and_1f_draw_the_same_picture_at_every_redisplay():
    e, f = build_example("1e"), build_example("1f")
    for _ in range(25):
        e.update(1 / 60)
        f.update(1 / 60)
        ce, cf = _sphere_centres(e), _sphere_centres(f)
        for colour in ("green", "blue", "red"):
            assert np.allclose(ce[colour], cf[colour], atol=1e-12)
    assert _redisplay(e).count() == 25 and _redisplay(e).theta() == 30.0 + 25
    # theta turned the spheres: blue is at R(55, (1, 1, 0)) (1, 0, 0)
    expect = (fm.rotate(55.0, 1, 1, 0) @ [1, 0, 0, 1])[:3]
    assert np.allclose(_sphere_centres(e)["blue"], expect)


def test_1e_drift_carries_the_modelview_from_one_redisplay_to_the_next():
    drift, stable = build_example("1e-drift"), build_example("1f")
    d0 = _sphere_centres(drift)["green"]
    for _ in range(6):
        drift.update(0.5)  # two redisplays a second: one each
        stable.update(0.5)
    r = _redisplay(drift)
    assert r.count() == 6
    # by hand: C = prod_j R(theta_j) T(-1, 0, 0), then this redisplay's R(theta_6)
    c = np.eye(4)
    for j in range(6):
        c = c @ fm.rotate(30.0 + j, 1, 1, 0) @ fm.translate(-1, 0, 0)
    green = (c @ fm.rotate(36.0, 1, 1, 0) @ [0, 0, 0, 1])[:3]
    assert np.allclose(_sphere_centres(drift)["green"], green)
    assert np.linalg.norm(_sphere_centres(drift)["green"] - d0) > 3  # it drifted off
    assert np.allclose(_sphere_centres(stable)["green"], 0)  # 1f's green stays at the origin


def test_redisplays_are_deterministic_for_a_time_and_survive_save_and_load():
    a, b, c = build_example("1e-drift"), build_example("1e-drift"), build_example("1e-drift")
    a.update(3.0)
    for _ in range(300):
        b.update(0.01)
    c.seek(3.0)  # (frustum render --time 3: a jump, no updates)
    ra, rb, rc = _redisplay(a), _redisplay(b), _redisplay(c)
    assert ra.count() == rb.count() == rc.count() == 6
    assert np.array_equal(ra.local_matrix, rb.local_matrix)
    assert np.array_equal(ra.local_matrix, rc.local_matrix)
    c.seek(0.0)  # and back
    fresh = _redisplay(build_example("1e-drift"))
    assert rc.count() == 0 and np.array_equal(rc.local_matrix, fresh.local_matrix)
    # a file opens at time 0; its redisplays before time 0 are kept
    ra.redisplays = 4
    back_scene = loads(dumps(a))
    back = _redisplay(back_scene)
    assert back.redisplays == 4 and back.count() == 4 and not back.reset
    back_scene.update(3.0)  # and goes on from there
    assert back.count() == 10 == ra.count() and np.array_equal(back.local_matrix, ra.local_matrix)


def test_redisplay_refuses_bad_values_and_keeps_the_old_ones():
    r = Redisplay("spin")
    with pytest.raises(ValueError, match="axis"):
        r.set_fields(axis=(0, 0, 0))
    with pytest.raises(ValueError, match="rate"):
        r.rate = 0
    assert r.axis == (1.0, 1.0, 0.0) and r.rate == 60.0
    s = Scene(Group("root"))
    s.root.add_child(r)
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError):
            s.update(bad)
    assert r.count() == 0 and s.time == 0.0


def test_the_ctm_dialog_reads_a_redisplay_as_the_calls_it_makes():
    from renderer.ctm import gl_calls

    e, d = build_example("1e"), build_example("1e-drift")
    e.update(0.5)
    (text, m), = gl_calls(_redisplay(e))
    assert text.startswith("glRotatef(60, 1, 1, 0)") and np.allclose(m, fm.rotate(60.0, 1, 1, 0))
    d.update(1.5)  # three redisplays: what they left on the stack, then this one's rotation
    calls = gl_calls(_redisplay(d))
    assert [t.split("(")[0] for t, _ in calls] == ["glMultMatrixf", "glRotatef"]
    assert np.allclose(calls[0][1] @ calls[1][1], _redisplay(d).local_matrix)


# the course's tessellations -------------------------------------------------------------------
def _course_loops(step):
    phis, phi = [], -80.0
    while phi < 80.0:
        phis.append(phi)
        phi += step
    thetas, t = [], -180.0
    while t <= 180.0:
        thetas.append(t)
        t += step
    return phis, thetas


@pytest.mark.parametrize("divisions", [36, 20, 10])
def test_examples_5_and_6_use_the_courses_draw_sphere(divisions):
    for key in ("5", "6"):
        g = next(n for n in build_example(key).nodes
                 if n.kind == "geometry" and n.name.endswith(f", {divisions})"))
        assert g.primitive == "course_sphere"
        assert g.params["step"] == 360.0 / divisions
        phis, thetas = _course_loops(360.0 / divisions)
        strips = len(phis) * (len(thetas) - 1) * 2  # a quad strip of 2 (len(thetas)) vertices
        assert g.mesh.triangle_count == strips + 2 * (len(thetas) - 1)


def test_open_sphere_is_the_quad_strips_alone():
    phis, thetas = _course_loops(10.0)
    m = build("course_sphere_open", radius=0.75, step=10)
    assert m.vertex_count == (len(phis) + 1) * len(thetas)
    assert m.triangle_count == len(phis) * (len(thetas) - 1) * 2 == 1152
    assert np.isclose(np.abs(m.positions[:, 2]).max(), 0.75 * math.sin(math.radians(80)))
    g = build_example("1c-open").nodes
    assert any(n.kind == "geometry" and n.primitive == "course_sphere_open" for n in g)
    closed = build("course_sphere", radius=0.75, step=10)
    assert closed.triangle_count == m.triangle_count + 2 * 36  # the two fans


def test_1b_is_gluts_wire_sphere():
    g = next(n for n in build_example("1b").nodes if n.kind == "geometry")
    assert (g.primitive, g.params) == ("sphere", {"radius": 0.95, "slices": 10, "stacks": 10})
    assert g.mesh.vertex_count == 11 * 11  # (slices + 1) x (stacks + 1) grid
    assert np.allclose(np.linalg.norm(g.mesh.positions, axis=1), 0.95)


def test_course_colour_cube_has_the_appendix_corners_and_dia_as_the_half_edge():
    m = build("course_color_cube", dia=0.5)
    assert m.vertex_count == 8 and m.triangle_count == 12
    assert np.allclose(np.abs(m.positions), 0.5)  # edge 1 = 2 dia
    p, c = m.positions, m.colors[:, :3]
    assert np.array_equal(c, np.stack([p[:, 2] > 0, p[:, 0] > 0, p[:, 1] > 0], 1).astype(float))
    assert np.allclose(c[0], (1, 0, 1)) and np.allclose(p[0], (-0.5, 0.5, 0.5))  # magenta
    for size in (1.0, 2.0):  # the faceted colour cube (colorcube, 3b, 3c) colours the same way
        q = build("color_cube", size=size)
        qp, qc = q.positions, q.colors[:, :3]
        assert np.array_equal(qc, np.stack([qp[:, 2] > 0, qp[:, 0] > 0, qp[:, 1] > 0], 1).astype(float))


def test_1g_carries_the_listings_events():
    s = build_example("1g")
    keys = [k for k, _ in s.course_events]
    assert any("Left arrow" in k for k in keys) and any(k.startswith("a ") for k in keys)
    assert s.active_camera.fovy == 60
    for name in ("VK_LEFT", "VK_RIGHT", "WM_RBUTTONDOWN", "MK_LBUTTON"):
        assert any(name in k for k in keys)
    text = course_text()
    if text is not None:  # (the listing's names)
        assert all(name in text for name in ("VK_LEFT", "VK_RIGHT", "WM_RBUTTONDOWN", "MK_LBUTTON"))
        assert re.search(r"setFOV\(60\)", text)


def test_every_new_example_builds_and_round_trips():
    for key in NEW:
        s = build_example(key)
        back = loads(dumps(s))
        assert [n.kind for n in back.nodes] == [n.kind for n in s.nodes]
        assert all(isinstance(n, Geometry) == (n.kind == "geometry") for n in back.nodes)


def test_1g_keeps_its_event_table_through_save_and_load():
    """(Found in review: the table was not saved, so a reopened 1g lost its overlay and keys.)"""
    import json

    s = build_example("1g")
    back = loads(dumps(s))
    assert back.course_events == s.course_events
    assert "course_events" not in json.loads(dumps(build_example("1f")))
    d = json.loads(dumps(s))
    for bad in ("keys", [["a"]], [["a", 5]], [["x" * 201, "y"]], [["a", "b"]] * 65):
        d["course_events"] = bad
        with pytest.raises(SceneFormatError, match="course_events"):
            loads(json.dumps(d))
