"""The viewport camera's rules, without Qt: orbit, pan, zoom to the cursor, presets, projections."""

import math

import numpy as np
import pytest

from renderer import math as fm
from renderer.camera import OrbitCamera


def test_orbit_keeps_distance_and_target():
    c = OrbitCamera(distance=5.0)
    c.orbit(100, 40)
    assert np.isclose(np.linalg.norm(c.eye - c.target), 5.0)
    assert c.yaw == pytest.approx(-40 % 360) and c.pitch == pytest.approx(16)
    c.orbit(0, 10_000)
    assert c.pitch < 90  # clamped short of the pole


def test_pan_moves_target_with_the_cursor_and_zoom_goes_towards_it():
    c = OrbitCamera(distance=10.0)
    c.pan(100, 0, 500)
    assert c.target[0] < 0 and np.isclose(c.target[1], 0)  # dragging right moves the world right
    c = OrbitCamera(distance=10.0)
    c.zoom(1, ndc=(0.5, 0.0), aspect=1.0)
    assert c.distance < 10 and c.target[0] > 0  # in, and towards the point under the cursor
    # the point under the cursor stays under the cursor
    c = OrbitCamera(distance=10.0, fovy=60)
    h = 10 * math.tan(math.radians(30))
    under = np.array([0.5 * h, 0, 0])
    p = fm.transform_point(c.projection_matrix(1.0) @ c.view_matrix(), under)
    c.zoom(2, ndc=(0.5, 0.0), aspect=1.0)
    q = fm.transform_point(c.projection_matrix(1.0) @ c.view_matrix(), under)
    assert np.allclose(p[:2], q[:2], atol=1e-9)


def test_presets_frame_and_look_from():
    c = OrbitCamera()
    c.preset("right")
    assert np.allclose(c.eye / np.linalg.norm(c.eye), (1, 0, 0))
    c.preset("top")
    assert c.eye[1] > 9.9
    c.frame([[-1, -1, -1], [1, 1, 1]])
    assert np.allclose(c.target, 0) and c.distance > math.sqrt(3)
    c.look_from((3, 4, 5), (1, 1, 1))
    assert np.allclose(c.eye, (3, 4, 5)) and np.allclose(c.target, (1, 1, 1))
    assert np.allclose(c.view_matrix(), fm.look_at((3, 4, 5), (1, 1, 1), (0, 1, 0)))


def test_course_keys_fov_limits_and_nudge():
    c = OrbitCamera(fovy=2.0)
    c.widen(-5)
    assert c.fovy == 1.0
    c.widen(500)
    assert c.fovy == 179.0
    before = c.view_matrix()
    c.nudge(1, 0)
    assert c.view_matrix()[0, 3] > before[0, 3]


def test_projections_and_clip_planes():
    c = OrbitCamera(distance=10)
    bounds = [[-1, -1, -1], [1, 1, 1]]
    near, far = c.clip_planes(bounds)
    assert 0 < near < 9 and far > 11
    c.set_projection("orthographic")
    p = c.projection_matrix(2.0, bounds)
    assert np.allclose(p[3], (0, 0, 0, 1))
    c.set_projection("perspective")
    persp = c.projection_matrix(1.5, bounds)
    c.set_projection("frustum", aspect=1.5, bounds=bounds)
    assert not c.auto_clip  # glFrustum's l, r, b, t are at a fixed near plane
    assert np.allclose(c.projection_matrix(1.5, bounds), persp)  # the same picture
    c.set_frustum(-1, 2, -1, 1)
    assert c.projection_matrix(1.5)[0, 2] != 0  # off-centre
    with pytest.raises(ValueError, match="near must be > 0"):
        c.set_clip(0, 10)
    with pytest.raises(ValueError, match="between 1 and 179"):
        c.set_fovy(0)
