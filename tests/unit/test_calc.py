"""The calculator panel's engine (renderer.math.calc, renderer.math.frames) against numpy, the
course's numbers (Examples 2 and 3a's operands), its change-of-frame equations and gluLookAt."""

import math

import numpy as np
import pytest

from renderer import math as fm
from renderer.math import calc
from renderer.math.frames import change_of_frame, frame_matrix, frame_of, uvn_frame, uvn_of_view

RNG = np.random.default_rng(11)
VECS = [RNG.normal(size=3) * s for s in (0.01, 1.0, 100.0) for _ in range(4)]
MATS = [RNG.normal(size=(4, 4)) for _ in range(6)]


@pytest.mark.parametrize("i", range(len(VECS) - 1))
def test_vector_operations_agree_with_numpy(i):
    a, b = VECS[i], VECS[i + 1]
    assert calc.dot(a, b).value == pytest.approx(float(np.dot(a, b)), rel=1e-12, abs=1e-15)
    assert np.allclose(calc.cross(a, b).value, np.cross(a, b), rtol=1e-12, atol=1e-15)
    assert calc.length(a).value == pytest.approx(float(np.linalg.norm(a)), rel=1e-12)
    assert np.allclose(calc.normalise(a).value, a / np.linalg.norm(a), rtol=1e-12)
    want = math.degrees(math.acos(np.clip(np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b), -1, 1)))
    assert calc.angle(a, b).value == pytest.approx(want, abs=1e-9)
    assert np.allclose(calc.add(a, b).value, a + b)
    assert np.allclose(calc.subtract(a, b).value, a - b)


def test_example_2_operands_give_what_vec3_prints():
    a, b = (1, 2, 3), (1, 2, 4)  # the course's Example 2: a x b and a . b
    assert np.array_equal(calc.cross(a, b).value, (2, -1, 0))
    assert calc.dot(a, b).value == 17
    assert calc.length(a).value == pytest.approx(math.sqrt(14))
    assert "(1.25)" in calc.cross(a, b).equation and "(1.22)" in calc.dot(a, b).equation


def test_angle_signs_and_extremes():
    assert calc.angle((1, 0, 0), (0, 2, 0)).value == pytest.approx(90.0)
    assert calc.angle((1, 0, 0), (-3, 0, 0)).value == pytest.approx(180.0)
    assert calc.angle((1, 1e-9, 0), (1, 0, 0)).value == pytest.approx(math.degrees(1e-9), rel=1e-6)
    assert "orthogonal" in calc.dot((1, 0, 0), (0, 1, 0)).note
    assert "obtuse" in calc.dot((1, 0, 0), (-1, 1, 0)).note


@pytest.mark.parametrize("bad", [lambda: calc.normalise((0, 0, 0)), lambda: calc.angle((0, 0, 0), (1, 0, 0)),
                                 lambda: calc.angle((1, 0, 0), (0, 0, 0), )])
def test_zero_vectors_are_refused_in_one_line(bad):
    with pytest.raises(ValueError, match="zero length") as e:
        bad()
    assert "\n" not in str(e.value)


def test_non_finite_operands_are_refused():
    with pytest.raises(ValueError, match="vector a"):
        calc.dot((math.nan, 0, 0), (1, 0, 0))
    with pytest.raises(ValueError, match="matrix A"):
        calc.transpose(np.full((4, 4), math.inf))


@pytest.mark.parametrize("i", range(len(MATS) - 1))
def test_matrix_operations_agree_with_numpy(i):
    a, b = MATS[i], MATS[i + 1]
    assert np.allclose(calc.product(a, b).value, a @ b, rtol=1e-12)
    assert np.allclose(calc.inverse(a).value, np.linalg.inv(a), rtol=1e-9)
    assert np.array_equal(calc.transpose(a).value, a.T)
    assert calc.determinant(a).value == pytest.approx(float(np.linalg.det(a)), rel=1e-12)
    v = VECS[i]
    assert np.allclose(calc.transform(a, v).value, a @ np.append(v, 1.0))
    assert np.allclose(calc.transform(a, v, point=False).value, a @ np.append(v, 0.0))


def test_example_3a_point_translated():
    r = calc.transform(fm.translate(3, 4, 5), (1, 2, 3))
    assert np.array_equal(r.value, (4, 6, 8, 1))
    assert np.array_equal(calc.transform(fm.translate(3, 4, 5), (1, 2, 3), point=False).value, (1, 2, 3, 0))


def test_singular_inverse_is_one_line_with_its_determinant():
    with pytest.raises(ValueError, match=r"matrix A is singular \(determinant 0\)") as e:
        calc.inverse(fm.scale(1, 0, 1))
    assert "\n" not in str(e.value)
    assert "singular" in calc.determinant(fm.scale(1, 0, 1)).note
    assert "mirrors" in calc.determinant(fm.scale(-1, 1, 1)).note


def test_text_prints_column_vectors_and_math_order_matrices():
    t = calc.cross((1, 2, 3), (1, 2, 4)).text().splitlines()
    assert t[:4] == ["a x b =", "  [  2 ]", "  [ -1 ]", "  [  0 ]"]
    assert t[-1] == "a = (1, 2, 3), b = (1, 2, 4)"
    m = calc.transpose(fm.translate(3, 4, 5)).text().splitlines()
    assert m[1].split() == ["[", "1", "0", "0", "0", "]"]
    assert m[4].split() == ["[", "3", "4", "5", "1", "]"]  # translation in the last row of T^T
    assert calc.determinant(np.eye(4)).text().splitlines()[1].strip() == "1"


# change of frame ------------------------------------------------------------------------------
def test_change_of_frame_follows_the_course_equations():
    # frame 1: P0 = (1, 0, 0), v = the world axes scaled by 2; frame 2: Q0, u_i given in frame 1 by
    # the gammas of equations 1.36-1.39, so M is equation 1.40 with those rows
    p0, v = np.array([1.0, 0, 0]), 2 * np.eye(3)
    g = np.array([[0.0, 1, 0], [-1, 0, 0], [0, 0, 1], [3, 4, 5]])  # u1 = v2, u2 = -v1, u3 = v3, Q0
    u = [g[i] @ v for i in range(3)]  # u_i = g_i1 v1 + g_i2 v2 + g_i3 v3
    q0 = g[3] @ v + p0
    first = frame_matrix(p0, *v)
    second = frame_matrix(q0, *u)
    m_course = np.zeros((4, 4))
    m_course[:, :3], m_course[3, 3] = g, 1.0
    b = np.array([1.0, 2.0, 3.0])
    r = change_of_frame(first, second, b)
    assert np.allclose(r.M, m_course)
    assert np.allclose(r.result, m_course.T @ np.append(b, 1))  # a = M^T b
    # and the point really is the same point: P0 + a_i v_i == Q0 + b_i u_i
    assert np.allclose(p0 + r.result[:3] @ v, q0 + b @ np.array(u))
    vec = change_of_frame(first, second, b, point=False)  # a vector ignores the origins
    assert vec.result[3] == 0 and np.allclose(vec.result[:3] @ v, b @ np.array(u))
    back = change_of_frame(first, second, r.result[:3], forward=False)
    assert np.allclose(back.result, np.append(b, 1))


def test_change_of_frame_from_world_matrices():
    w = fm.translate(1, 2, 3) @ fm.rotate(30, 1, 1, 0) @ fm.scale(2, 1, 0.5)
    r = change_of_frame(np.eye(4), w, (0.5, -1, 2))  # node coordinates to world
    assert np.allclose(r.result, w @ [0.5, -1, 2, 1])
    assert [np.allclose(x, y) for x, y in zip(frame_of(w), (w[:3, 3], w[:3, 0], w[:3, 1], w[:3, 2]),
                                              strict=True)] == [True] * 4
    assert "a = M^T b" in r.text() and "(1.40)" in r.text()


def test_dependent_axes_are_no_frame():
    with pytest.raises(ValueError, match="not independent"):
        frame_matrix((0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 0, 1), "frame 1")
    with pytest.raises(ValueError, match="second frame"):
        change_of_frame(np.eye(4), fm.scale(1, 1, 0), (1, 2, 3))


# UVN ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("eye,center,up", [((0, 0, 3), (0, 0, 0), (0, 1, 0)),
                                           ((4, 5, 6), (1, -1, 0.5), (0, 1, 0)),
                                           ((-2, 7, 1), (3, 3, 3), (0.2, 0.3, 1.0))])
def test_uvn_is_glu_look_at(eye, center, up):
    f = uvn_frame(eye, center, up)
    assert np.allclose(f.T_view, fm.look_at(eye, center, up), atol=1e-12)
    assert f.difference < 1e-12
    assert np.allclose(f.R[:3, :3] @ f.R[:3, :3].T, np.eye(3))  # orthonormal rows u, v, n
    assert np.allclose(f.n, (np.subtract(eye, center)) / np.linalg.norm(np.subtract(eye, center)))
    assert np.allclose(f.T[:3, 3], -np.asarray(eye, float))
    assert np.allclose(f.T_view @ np.append(eye, 1), (0, 0, 0, 1))  # the eye goes to the origin
    g = uvn_of_view(fm.look_at(eye, center, up))
    assert np.allclose(g.T_view, f.T_view) and np.allclose(g.eye, eye)
    assert "equal" in f.text(fm.look_at(eye, center, up)) and "DIFFER" not in f.text()


def test_uvn_refuses_degenerate_cameras():
    with pytest.raises(ValueError, match="same point"):
        uvn_frame((1, 1, 1), (1, 1, 1), (0, 1, 0))
    with pytest.raises(ValueError, match="parallel"):
        uvn_frame((0, 5, 0), (0, 0, 0), (0, 1, 0))


def test_huge_and_tiny_vectors_give_right_answers_or_a_one_line_refusal():
    """(Found in review: normalise((1e200, 0, 0)) gave (0, 0, 0) as the unit vector, |a| and a . b
    gave inf, and (1e-13, 0, 0) was refused as having zero length.)"""
    big = (1e200, 0.0, 0.0)
    np.testing.assert_allclose(calc.normalise(big).value, (1, 0, 0))
    assert calc.length((3e200, 4e200, 0.0)).value == pytest.approx(5e200)
    assert calc.angle(big, (0.0, 1e200, 0.0)).value == pytest.approx(90.0)
    np.testing.assert_allclose(calc.normalise((1e-13, 0.0, 0.0)).value, (1, 0, 0))
    assert calc.length((1e-200, 0.0, 0.0)).value == pytest.approx(1e-200)
    for op in (calc.dot, calc.cross):
        with pytest.raises(ValueError, match="overflows") as e:
            op(big, (1e200, 1e200, 0.0))
        assert "\n" not in str(e.value)
