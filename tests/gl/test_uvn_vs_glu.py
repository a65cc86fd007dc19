"""The calculator's UVN camera frame (course 1.67, 1.68: T_view = R T) against real GLU: the
modelview matrix ``gluLookAt`` leaves on Mesa's fixed-function stack, read back with glGetDoublev."""

import numpy as np
import pytest
from OpenGL import GL, GLU

from renderer.math.frames import uvn_frame, uvn_of_view

CASES = [((0, 0, 3), (0, 0, 0), (0, 1, 0)), ((4, 5, 6), (1, -1, 0.5), (0, 1, 0)),
         ((-2, 7, 1), (3, 3, 3), (0.2, 0.3, 1.0)), ((0, 10, 0.01), (0, 0, 0), (0, 1, 0)),
         ((1e3, -2e3, 5e2), (1, 2, 3), (0, 0, 1))]


@pytest.mark.parametrize("eye,center,up", CASES)
def test_r_t_is_the_matrix_glu_look_at_builds(legacy_gl, eye, center, up):
    legacy_gl.make_current()
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glLoadIdentity()
    GLU.gluLookAt(*eye, *center, *up)
    glu = np.array(GL.glGetDoublev(GL.GL_MODELVIEW_MATRIX), dtype=np.float64).reshape(4, 4).T
    f = uvn_frame(eye, center, up)
    # Mesa's GLU builds the rotation in single precision (float forward, side, up), so the
    # translation column carries float rounding of terms as large as the eye's distance
    tol = 4 * np.finfo(np.float32).eps * max(1.0, float(np.linalg.norm(eye)))
    assert np.allclose(f.R @ f.T, glu, rtol=0, atol=tol)
    assert np.allclose(f.T_view, glu, rtol=0, atol=tol)
    # GLU's rows are u, v, n, and its translation is -R C
    assert np.allclose(glu[:3, :3], np.vstack([f.u, f.v, f.n]), rtol=0, atol=4 * np.finfo(np.float32).eps)
    assert np.allclose(glu[:3, 3], -(f.R[:3, :3] @ np.asarray(eye, float)), rtol=0, atol=tol)
    # a different camera is not mistaken for it
    assert not np.allclose(uvn_frame(np.add(eye, (0, 0.01, 0)), center, up).T_view, glu, rtol=0, atol=tol)
    # and the frame read back from GLU's matrix is the same frame
    assert np.allclose(uvn_of_view(glu).T_view, glu, rtol=0, atol=tol)
