"""Issue 11 items 3 and 4 without GL: GL call text, glGetFloatv's order, the node's local
decomposition in F1, the 3b note, and cameras' extra projection calls (saved, loaded, refused)."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.camera import OrbitCamera
from renderer.ctm import COURSE_3B_PRINTED, course_note, ctm_report, decomposition_of
from renderer.examples import build_example
from renderer.math import glcalls
from renderer.scene import Camera, SceneFormatError, dumps, loads
from renderer.view import scene_camera_matrices


def test_column_major_is_glgetfloatv_order():
    m = fm.translate(3, 4, 5) @ fm.scale(2, 1, 1)
    v = glcalls.column_major(m)
    assert v[12:] == [3, 4, 5, 1] and v[0] == 2 and v[3] == 0  # a column a group of four
    assert glcalls.column_major(m.T) == [float(x) for x in m.reshape(-1)]
    lines = glcalls.format_column_major(m).splitlines()
    assert len(lines) == 4
    assert lines[3].split()[-4:] == ["3.0000", "4.0000", "5.0000", "1.0000"]
    assert lines[3].lstrip().startswith("[12..15]")
    math_lines = glcalls.format_math(m).splitlines()
    assert math_lines[0].split() == ["2.0000", "0.0000", "0.0000", "3.0000"]


def test_the_course_3b_print_is_column_major():
    printed = np.asarray(COURSE_3B_PRINTED).reshape(4, 4).T  # back to math order
    c = fm.translate(1.5, 2.5, 3.5) @ fm.rotate(45, 0, 1, 0) @ fm.translate(-1.5, -2.5, -3.5)
    assert np.allclose(printed[:3, :3], c[:3, :3], atol=0.01)  # R_y(45), read as columns
    assert not np.allclose(printed[:3, 3], c[:3, 3], atol=0.5)


def test_calls_parse_as_c_writes_them_and_print_canonically():
    calls = glcalls.parse_calls("glTranslatef( 0.5f, .5F, 0.0f );\n glRotated(30, 1, 1, 0)")
    assert [c.text for c in calls] == ["glTranslatef(0.5, 0.5, 0)", "glRotated(30, 1, 1, 0)"]
    assert np.allclose(calls[0].matrix, fm.translate(0.5, 0.5, 0))
    assert not calls[0].matrix.flags.writeable
    p = glcalls.replay(calls, fm.ortho(-1, 2, -1.5, 1.5, -1, 1))
    assert np.allclose(p, fm.ortho(-1, 2, -1.5, 1.5, -1, 1) @ fm.translate(0.5, 0.5, 0)
                       @ fm.rotate(30, 1, 1, 0))
    # loads replace, as glLoadIdentity does
    assert np.allclose(glcalls.replay(glcalls.parse_calls("glLoadIdentity(); glScalef(2, 2, 2)"),
                                      fm.ortho(-1, 2, -1.5, 1.5, -1, 1)), fm.scale(2))
    assert glcalls.parse_calls("") == () and glcalls.parse_calls(" ; \n") == ()


def test_a_raw_matrix_is_glmultmatrixf_in_column_major_exactly():
    m = fm.rotate(37, 1, 2, 3) @ fm.translate(0.1, -0.2, 1e-7)
    text = glcalls.canonical_calls(m, "x")
    assert text.startswith("glMultMatrixf(")
    (call,) = glcalls.parse_calls(text)
    assert np.array_equal(call.matrix, m)  # exact: the shortest round-trip text of each double
    assert glcalls.canonical_calls(None, "x") == ""


@pytest.mark.parametrize("text, words", [
    ("glTranslatef(1, 2)", "glTranslatef takes 3 numbers, got 2"),
    ("glFoo(1)", "glFoo is not a projection call"),
    ("translate 1 2 3", "is not a GL call like"),
    ("glScalef(1, x, 2)", "'x' is not a number"),
    ("glFrustum(-1, 1, -1, 1, 0, 10)", "near and far must be > 0"),
    ("glRotatef(30, 0, 0, 0)", "glRotatef"),
    ("glMultMatrixf(1, 2, 3)", "takes 16 numbers"),
    ("glTranslatef(1e999, 0, 0)", "not a finite number"),
])
def test_bad_calls_are_one_line_errors_naming_the_call(text, words):
    with pytest.raises(ValueError) as exc:
        glcalls.parse_calls(text, "Camera 'c' extra_projection")
    msg = str(exc.value)
    assert words in msg and msg.startswith("Camera 'c' extra_projection") and "\n" not in msg


def test_f1_decomposes_the_nodes_own_matrix_for_3b():
    scene = build_example("3b")
    c = next(n for n in scene.nodes if n.name.startswith("C = "))
    view, proj = scene_camera_matrices(scene, 1.0)
    r = ctm_report(scene, (scene.root, c), view, proj,
                   projection_calls=scene.active_camera.projection_calls(1.0))
    assert r.local_decomposition["rotation"] == "45.000 deg about [0.0, 1.0, 0.0]"
    assert r.local_decomposition["translation"] == [-2.0355, 0.0, 2.0858]
    assert r.decomposition["rotation"].startswith("49.99")  # the modelview: about a tilted axis
    assert "about [0.0, 1.0, 0.0]" not in r.decomposition["rotation"]
    assert np.allclose(r.composed, c.local_matrix) and np.allclose(r.modelview, view @ c.local_matrix)
    assert r.projection_calls[:2] == ["glMatrixMode(GL_PROJECTION)", "glLoadIdentity()"]
    assert r.projection_calls[2].startswith("gluPerspective(45, 1, 1, 50")
    assert r.projection_agreement < 1e-12
    text = r.text()
    assert "glGetFloatv order" in text and "Course note (Example 3b)" in text
    assert "-2.74  0.00 -7.21  1.00" in text and "-2.0355  0.0000  2.0858  1.0000" in text


def test_3c_composes_the_same_c_from_three_calls_and_gets_the_note():
    scene = build_example("3c")
    cube = next(n for n in scene.nodes if n.name == "cube at P")
    path = tuple(scene.paths(cube)[0])
    view, proj = scene_camera_matrices(scene, 1.0)
    r = ctm_report(scene, path, view, proj)
    rot = next(lv for lv in r.levels if lv.name == "glRotatef(45, 0, 1, 0)")
    assert rot.calls == ["glPushMatrix()", "glRotatef(45, 0, 1, 0)"]
    assert decomposition_of(rot.local)["rotation"] == "45.000 deg about [0.0, 1.0, 0.0]"
    c = fm.translate(1.5, 2.5, 3.5) @ fm.rotate(45, 0, 1, 0) @ fm.translate(-1.5, -2.5, -3.5)
    assert np.allclose(r.composed, c @ fm.translate(1.5, 2.5, 3.5))
    assert r.note and r.note[0].startswith("Course note (Example 3b)")
    # no note where the path has no such C
    s6 = build_example("6")
    g = next(n for n in s6.nodes if n.kind == "geometry")
    v6, p6 = scene_camera_matrices(s6, 1.0)
    assert ctm_report(s6, tuple(s6.paths(g)[0]), v6, p6).note == []
    assert course_note([np.eye(4)]) == []


def test_extra_projection_is_ortho_times_the_calls_and_the_claim_is_checked():
    scene = build_example("1d-translate")
    cam = scene.active_camera
    p = fm.ortho(-1, 2, -1.5, 1.5, -1, 1) @ fm.translate(0.5, 0.5, 0)
    assert np.allclose(cam.projection_matrix(1.0), p)
    assert [c.text for c in cam.projection_calls()][2:] == ["glOrtho(-1, 2, -1.5, 1.5, -1, 1)",
                                                           "glTranslatef(0.5, 0.5, 0)"]
    # tried on a modelview that is not the identity, the claim's two readings come apart
    mv = fm.rotate(30, 0, 0, 1)  # (about (1, 1, 0) it would commute with the translate)
    r = ctm_report(scene, (scene.root,), mv, cam.projection_matrix(1.0),
                   projection_calls=cam.projection_calls(1.0))
    assert "P (E MV): the same product regrouped" in r.claim[1]  # (associativity: no number)
    nums = [float(line.split("difference ")[1].split()[0]) for line in r.claim[2:4]]
    assert nums[0] > 0.1 and nums[1] > 0.1  # P (MV E) and (E P) MV are not GL's P E MV


def test_extra_projection_round_trips_through_the_file():
    scene = build_example("1d-translate")
    cam = scene.active_camera
    cam.extra_projection = fm.rotate(10, 0, 0, 1)
    back = loads(dumps(scene)).active_camera
    assert back.extra_projection == cam.extra_projection
    assert np.array_equal(back.projection_matrix(1.0), cam.projection_matrix(1.0))
    # an old file without the field loads with no extra calls
    plain = Camera("p")
    assert plain.extra_projection == ""
    assert np.array_equal(plain.projection_matrix(1.0), fm.perspective(60, 1, 1, 20))


def test_bad_extra_projection_is_refused_and_changes_nothing():
    cam = Camera("c", projection="orthographic", near=-1, far=1, extra_projection="glTranslatef(1, 0, 0)")
    before = cam.projection_matrix(1.0).copy()
    for bad in ("glTranslatef(1, 0)", "glScalef(0, 1, 1)", 42, np.full((4, 4), np.nan)):
        with pytest.raises(ValueError) as exc:
            cam.extra_projection = bad
        assert "\n" not in str(exc.value) and "extra_projection" in str(exc.value)
        assert cam.extra_projection == "glTranslatef(1, 0, 0)"
        assert np.array_equal(cam.projection_matrix(1.0), before)
    text = dumps(_scene_with(cam)).replace("glTranslatef(1, 0, 0)", "glTranslatef(1, 0)")
    with pytest.raises(SceneFormatError, match="extra_projection: glTranslatef takes 3 numbers"):
        loads(text)


def _scene_with(cam):
    from renderer.scene import Group, Scene

    root = Group("Root")
    root.add_child(cam)
    return Scene(root)


def test_the_view_camera_takes_extra_calls_too():
    oc = OrbitCamera(distance=5.0)
    p0 = oc.projection_matrix(1.5)
    v = oc.version
    oc.set_extra_projection("glTranslatef(0.5f, 0.5f, 0)")
    assert oc.version > v and oc.extra_projection == "glTranslatef(0.5, 0.5, 0)"
    assert np.allclose(oc.projection_matrix(1.5), p0 @ fm.translate(0.5, 0.5, 0))
    calls = oc.projection_calls(1.5)
    assert calls[2].text.startswith("gluPerspective(45, 1.5, ")
    assert np.allclose(glcalls.replay(calls), oc.projection_matrix(1.5))
    with pytest.raises(ValueError, match="singular"):
        oc.set_extra_projection("glScalef(1, 1, 0)")
    assert oc.extra_projection == "glTranslatef(0.5, 0.5, 0)"
    oc.set_extra_projection(None)
    assert np.allclose(oc.projection_matrix(1.5), p0)
