"""renderer.math without GL: every constructor, the course's numbers, bad input."""

import math

import numpy as np
import pytest

from renderer import math as fm
from renderer.math import Quat, slerp


def test_example_3a_translation_of_a_point():
    m = np.array([[1, 0, 0, 3], [0, 1, 0, 4], [0, 0, 1, 5], [0, 0, 0, 1]], dtype=float)
    assert np.array_equal(fm.translate(3, 4, 5), m)
    assert np.allclose(m @ [1, 2, 3, 1], [4, 6, 8, 1])
    assert np.allclose(fm.transform_point(m, (1, 2, 3)), (4, 6, 8))


def test_example_3b_fixed_point_rotation_is_what_opengl_computes():
    # C = T(P) R T(-P): the translation part is (-2.0355, 0, 2.0858), not the course's print-out.
    c = fm.translate(1.5, 2.5, 3.5) @ fm.rotate(45, 0, 1, 0) @ fm.translate(-1.5, -2.5, -3.5)
    assert np.allclose(c[:3, 3], (-2.0355339, 0.0, 2.0857864), atol=1e-6)
    # the fixed point stays put
    assert np.allclose(fm.transform_point(c, (1.5, 2.5, 3.5)), (1.5, 2.5, 3.5))
    # the course's isRawMatrixMode route (transposed matrices, C = Tti * Rt * Tt) agrees
    th = math.radians(45)
    tti = fm.translate(-1.5, -2.5, -3.5).T
    rt = np.array([[math.cos(th), 0, -math.sin(th), 0], [0, 1, 0, 0],
                   [math.sin(th), 0, math.cos(th), 0], [0, 0, 0, 1]])
    tt = fm.translate(1.5, 2.5, 3.5).T
    assert np.allclose((tti @ rt @ tt).T, c)


def test_rotations_match_the_course_axis_matrices():
    t = 30.0
    c, s = math.cos(math.radians(t)), math.sin(math.radians(t))
    assert np.allclose(fm.rotate_z(t)[:3, :3], [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert np.allclose(fm.rotate_x(t)[:3, :3], [[1, 0, 0], [0, c, -s], [0, s, c]])
    assert np.allclose(fm.rotate_y(t)[:3, :3], [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    # arbitrary axis is normalised
    assert np.allclose(fm.rotate(t, (0, 0, 5)), fm.rotate_z(t))
    r = fm.rotate(77, (1, 2, 3))
    assert np.allclose(r[:3, :3] @ r[:3, :3].T, np.eye(3))
    assert np.isclose(np.linalg.det(r), 1)


def test_rotate_from_to_and_three_axes():
    r = fm.rotate_from_to((1, 0, 0), (0, 1, 0))
    assert np.allclose(fm.transform_vector(r, (1, 0, 0)), (0, 1, 0))
    r = fm.rotate_from_to((0, 0, 1), (0, 0, -1))
    assert np.allclose(fm.transform_vector(r, (0, 0, 1)), (0, 0, -1))
    assert np.allclose(fm.rotate_from_to((1, 1, 0), (2, 2, 0)), np.eye(4))
    m = fm.rotate_axes(10, (1, 0, 0), 20, (0, 1, 0), 30, (0, 0, 1))
    assert np.allclose(m, fm.rotate_z(30) @ fm.rotate_y(20) @ fm.rotate_x(10))


def test_scale_shear_and_inverse_rules_of_section_1_5_5():
    assert np.allclose(fm.scale(2, 3, 4) @ [1, 1, 1, 1], [2, 3, 4, 1])
    assert np.allclose(fm.scale(2), np.diag([2, 2, 2, 1]))
    theta = 60.0
    h = fm.shear(xy=1 / math.tan(math.radians(theta)))
    assert np.allclose(h @ [0, 1, 0, 1], [1 / math.tan(math.radians(theta)), 1, 0, 1])
    assert np.allclose(fm.invert(fm.translate(1, 2, 3)), fm.translate(-1, -2, -3))
    assert np.allclose(fm.invert(fm.rotate(40, 1, 2, 3)), fm.rotate(-40, 1, 2, 3))
    assert np.allclose(fm.invert(fm.scale(2, 4, 8)), fm.scale(0.5, 0.25, 0.125))


def test_projection_matrices_match_the_course_formulas():
    l, r, b, t, n, f = -1.0, 2.0, -1.5, 1.5, 2.0, 10.0
    fr = fm.frustum(l, r, b, t, n, f)
    assert np.allclose(fr, [[2 * n / (r - l), 0, (r + l) / (r - l), 0],
                            [0, 2 * n / (t - b), (t + b) / (t - b), 0],
                            [0, 0, -(f + n) / (f - n), -2 * f * n / (f - n)],
                            [0, 0, -1, 0]])
    # near maps to -1 and far to +1 after the divide
    assert np.isclose(fm.transform_point(fr, (0, 0, -n))[2], -1)
    assert np.isclose(fm.transform_point(fr, (0, 0, -f))[2], 1)
    o = fm.ortho(l, r, b, t, -1, 1)
    assert np.allclose(fm.transform_point(o, (l, b, 1)), (-1, -1, -1))
    assert np.allclose(fm.transform_point(o, (r, t, -1)), (1, 1, 1))
    assert np.array_equal(fm.ortho2d(l, r, b, t), o)
    p = fm.perspective(60, 1.5, 1, 20)
    top = math.tan(math.radians(30))
    assert np.allclose(p, fm.frustum(-top * 1.5, top * 1.5, -top, top, 1, 20))


def test_look_at_matches_glu_definition():
    v = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    assert np.allclose(v, fm.translate(0, 0, -5))
    v = fm.look_at((3, 4, 5), (1, 0, -1), (0, 1, 0))
    # the eye goes to the origin and the centre onto the -z axis
    assert np.allclose(fm.transform_point(v, (3, 4, 5)), 0)
    c = fm.transform_point(v, (1, 0, -1))
    assert np.allclose(c[:2], 0) and c[2] < 0


def test_transform_points_vectors_and_normal_matrix():
    m = fm.translate(1, 2, 3) @ fm.scale(2, 1, 1)
    pts = np.array([[0, 0, 0], [1, 1, 1]])
    assert np.allclose(fm.transform_points(m, pts), [[1, 2, 3], [3, 3, 4]])
    assert np.allclose(fm.transform_vector(m, (1, 0, 0)), (2, 0, 0))
    assert np.allclose(fm.transform_vectors(m, pts), [[0, 0, 0], [2, 1, 1]])
    nm = fm.normal_matrix(fm.scale(2, 1, 1))
    n = nm @ np.array([1, 1, 0]) / np.sqrt(2)
    # the normal stays perpendicular to the transformed surface tangent (1, -1, 0) -> (2, -1, 0)
    assert np.isclose(n @ np.array([2, -1, 0]), 0)
    pp = fm.transform_points(fm.perspective(60, 1, 1, 10), [[0, 0, -2]])
    assert np.allclose(pp, fm.transform_point(fm.perspective(60, 1, 1, 10), (0, 0, -2)))


@pytest.mark.parametrize("order", fm.ORDERS)
def test_decomposition_round_trip(order):
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = Quat.from_axis_angle(rng.uniform(-180, 180), rng.normal(size=3))
        t, s, h = rng.normal(size=3), rng.uniform(0.2, 3, size=3), rng.normal(scale=0.3, size=3)
        m = fm.compose(t, q, s, h)
        d = fm.decompose(m)
        assert np.allclose(fm.compose(d.translation, d.rotation, d.scale, d.shear), m)
        assert np.allclose(d.scale, s) and np.allclose(d.shear, h) and np.allclose(d.translation, t)
        e = d.euler(order)
        assert np.allclose(fm.euler_matrix(e, order), q.matrix(), atol=1e-9)
    mirror = fm.decompose(fm.scale(-1, 2, 3))
    assert np.allclose(fm.compose(mirror.translation, mirror.rotation, mirror.scale), fm.scale(-1, 2, 3))


def test_euler_order_is_blender_style_and_gimbal_lock_is_handled():
    m = fm.euler_matrix((10, 20, 30), "XYZ")
    assert np.allclose(m, fm.rotate_z(30) @ fm.rotate_y(20) @ fm.rotate_x(10))
    locked = fm.euler_matrix((30, 90, 0), "XYZ")
    e = fm.euler_from_matrix(locked, "XYZ")
    assert np.allclose(fm.euler_matrix(e, "XYZ"), locked, atol=1e-9)
    with pytest.raises(ValueError, match="Euler order"):
        fm.euler_matrix((0, 0, 0), "XXY")


def test_quaternion_matches_matrices_and_slerp():
    a = Quat.from_axis_angle(90, (0, 0, 1))
    b = Quat.from_axis_angle(90, (1, 0, 0))
    assert np.allclose(a.matrix(), fm.rotate(90, 0, 0, 1))
    assert np.allclose((a * b).matrix(), a.matrix() @ b.matrix())
    assert np.allclose(a.rotate((1, 0, 0)), (0, 1, 0))
    assert np.allclose((a * a.inverse()).matrix(), np.eye(4))
    angle, axis = Quat.from_matrix(fm.rotate(33, 1, 1, 0)).to_axis_angle()
    assert np.isclose(angle, 33) and np.allclose(axis, np.array([1, 1, 0]) / np.sqrt(2))
    mid = slerp(Quat(), Quat.from_axis_angle(90, (0, 1, 0)), 0.5)
    assert np.allclose(mid.matrix(), fm.rotate(45, 0, 1, 0))
    # shortest arc: q and -q are the same rotation
    neg = Quat(*(-Quat.from_axis_angle(90, (0, 1, 0)).xyzw))
    assert np.allclose(slerp(Quat(), neg, 0.5).matrix(), fm.rotate(45, 0, 1, 0))
    assert np.allclose(slerp(a, b, 0).matrix(), a.matrix())
    assert np.allclose(slerp(a, b, 1).matrix(), b.matrix())


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: fm.rotate(30, 0, 0, 0), "zero length"),
        (lambda: fm.perspective(60, 1, 0, 10), "near must be > 0"),
        (lambda: fm.perspective(60, 1, -1, 10), "near must be > 0"),
        (lambda: fm.perspective(60, 1, 5, 5), "far == near"),
        (lambda: fm.perspective(0, 1, 1, 5), "fovy"),
        (lambda: fm.perspective(60, 0, 1, 5), "aspect"),
        (lambda: fm.frustum(-1, 1, -1, 1, 0, 10), "near and far must be > 0"),
        (lambda: fm.frustum(-1, 1, -1, 1, 2, 2), "far == near"),
        (lambda: fm.ortho(1, 1, -1, 1, 0, 1), "left == right"),
        (lambda: fm.ortho(-1, 1, -1, 1, 3, 3), "far == near"),
        (lambda: fm.invert(fm.scale(1, 0, 1)), "singular"),
        (lambda: fm.invert(np.full((4, 4), np.nan)), "NaN"),
        (lambda: fm.translate(np.nan, 0, 0), "NaN"),
        (lambda: fm.look_at((1, 1, 1), (1, 1, 1), (0, 1, 0)), "same point"),
        (lambda: fm.look_at((0, 0, 1), (0, 0, 0), (0, 0, 1)), "parallel"),
        (lambda: fm.decompose(fm.perspective(60, 1, 1, 5)), "not an affine"),
        (lambda: fm.decompose(fm.scale(0, 1, 1)), "singular"),
        (lambda: fm.as_matrix(np.eye(3)), "4x4"),
        (lambda: Quat(0, 0, 0, 0).normalized(), "zero quaternion"),
    ],
)
def test_bad_input_is_a_clear_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_matrix_stack_verbs_modes_and_errors():
    st = fm.MatrixStack()
    assert st.mode == "modelview"
    st.translate(1.5, 2.5, 3.5)
    st.rotate(45, 0, 1, 0)
    st.translate(-1.5, -2.5, -3.5)
    c = fm.translate(1.5, 2.5, 3.5) @ fm.rotate(45, 0, 1, 0) @ fm.translate(-1.5, -2.5, -3.5)
    assert np.allclose(st.top(), c)
    st.push()
    st.scale(2, 2, 2)
    assert st.depth() == 2
    st.pop()
    assert np.allclose(st.top(), c)
    st.matrix_mode("projection")
    st.perspective(60, 1, 2, 10)
    assert np.allclose(st.top(), fm.perspective(60, 1, 2, 10))
    assert np.allclose(st.top("modelview"), c)
    with pytest.raises(ValueError, match="underflow"):
        st.pop()
    for _ in range(31):
        st.push()
    with pytest.raises(ValueError, match="overflow"):
        st.push()
    with pytest.raises(ValueError, match="unknown mode"):
        st.matrix_mode("colour")
    assert not st.top().flags.writeable
    assert "gluPerspective(60, 1, 2, 10)" in st.log


def test_cofactor_normal_matrix_matches_the_inverse_transpose_in_direction():
    rng = np.random.default_rng(5)
    def one():
        q = fm.Quat.from_axis_angle(rng.uniform(0, 360), rng.normal(size=3))
        return fm.compose(rng.normal(size=3), q, rng.uniform(-3, 3, 3), rng.normal(scale=0.3, size=3))

    ms = np.stack([one() for _ in range(10)])
    cof = fm.cofactor_normal_matrix(ms)
    for m, c in zip(ms, cof, strict=True):
        n = fm.normal_matrix(m)
        k = c[0, 0] / n[0, 0]
        assert k > 0 and np.allclose(c, k * n)  # same directions, never flipped (mirrors too)
    assert np.allclose(fm.cofactor_normal_matrix(fm.scale(0, 1, 1))[:, 0], (1, 0, 0))  # singular is fine


def test_an_affine_matrix_is_invertible_by_its_linear_part():
    # a translation by 1e7 has a 4x4 condition number near 1e14: it used to count as singular
    assert fm.is_invertible(fm.translate(1e7, -3e9, 0))
    assert fm.is_invertible(fm.translate(1e7, 0, 0) @ fm.scale(2, 2, 2))
    assert not fm.is_invertible(fm.translate(1e7, 0, 0) @ fm.scale(1, 0, 1))
    assert not fm.is_invertible(fm.scale(1e7, 1, 1) @ fm.scale(1e7, 1, 1))  # 1e14: flattens
    assert fm.is_invertible(fm.perspective(60, 1, 0.1, 100)) and not fm.is_invertible(np.zeros((4, 4)))
    assert np.allclose(fm.invert(fm.translate(1e7, 0, 0)) @ fm.translate(1e7, 0, 0), np.eye(4))
