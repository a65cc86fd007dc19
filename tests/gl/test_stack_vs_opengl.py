"""MatrixStack against real OpenGL/GLU: the same call sequence gives the same matrices."""

import numpy as np
import pytest
from OpenGL import GL, GLU
from OpenGL.error import GLError

from renderer import math as fm
from renderer.math import MatrixStack


def _gl_matrix(which):
    return np.array(GL.glGetDoublev(which), dtype=np.float64).reshape(4, 4).T


def _reset_gl_stacks():
    for mode, depth in ((GL.GL_PROJECTION, GL.GL_PROJECTION_STACK_DEPTH),
                        (GL.GL_MODELVIEW, GL.GL_MODELVIEW_STACK_DEPTH)):
        GL.glMatrixMode(mode)
        for _ in range(int(GL.glGetIntegerv(depth)) - 1):
            GL.glPopMatrix()
        GL.glLoadIdentity()


def _replay(ctx, calls):
    """Run ``calls`` on a MatrixStack and on OpenGL; return both final matrices per mode."""
    ctx.make_current()
    st = MatrixStack()
    _reset_gl_stacks()
    gl_mode = {"modelview": GL.GL_MODELVIEW, "projection": GL.GL_PROJECTION}
    for name, *args in calls:
        if name == "mode":
            st.matrix_mode(args[0])
            GL.glMatrixMode(gl_mode[args[0]])
        elif name == "translate":
            st.translate(*args), GL.glTranslated(*args)
        elif name == "rotate":
            st.rotate(*args), GL.glRotated(*args)
        elif name == "rotatef":
            st.rotate(*args), GL.glRotatef(*args)
        elif name == "scale":
            st.scale(*args), GL.glScaled(*args)
        elif name == "push":
            st.push(), GL.glPushMatrix()
        elif name == "pop":
            st.pop(), GL.glPopMatrix()
        elif name == "identity":
            st.load_identity(), GL.glLoadIdentity()
        elif name == "frustum":
            st.frustum(*args), GL.glFrustum(*args)
        elif name == "ortho":
            st.ortho(*args), GL.glOrtho(*args)
        elif name == "ortho2d":
            st.ortho2d(*args), GLU.gluOrtho2D(*args)
        elif name == "perspective":
            st.perspective(*args), GLU.gluPerspective(*args)
        elif name == "look_at":
            st.look_at(args[0:3], args[3:6], args[6:9]), GLU.gluLookAt(*args)
        elif name == "mult":
            st.mult(args[0]), GL.glMultMatrixd(np.asarray(args[0]).T.copy())
        elif name == "load":
            st.load(args[0]), GL.glLoadMatrixd(np.asarray(args[0]).T.copy())
        else:
            raise AssertionError(name)
    assert GL.glGetError() == GL.GL_NO_ERROR
    ours = {m: st.top(m) for m in ("modelview", "projection")}
    theirs = {"modelview": _gl_matrix(GL.GL_MODELVIEW_MATRIX),
              "projection": _gl_matrix(GL.GL_PROJECTION_MATRIX)}
    return ours, theirs


SEQUENCES = {
    "example_3b_fixed_point": [("translate", 1.5, 2.5, 3.5), ("rotate", 45, 0, 1, 0),
                               ("translate", -1.5, -2.5, -3.5)],
    "example_1d_projection": [("mode", "projection"), ("ortho", -1, 2, -1.5, 1.5, -1, 1),
                              ("translate", 0.5, 0.5, 0), ("rotatef", 33, 1, 1, 0)],
    "example_1d_perspective": [("mode", "projection"), ("perspective", 60, 1, 2, 10),
                               ("mode", "modelview"), ("look_at", 0, 0, 5, 0, 0, 0, 0, 1, 0)],
    "example_1e_three_spheres": [("mode", "projection"), ("perspective", 60, 1, 1, 20),
                                 ("mode", "modelview"), ("look_at", 0, 0, 3, 0, 0, 0, 0, 1, 0),
                                 ("rotate", 25, 1, 1, 0), ("translate", 1, 0, 0),
                                 ("translate", -2, 0, 0)],
    "example_1f_push_pop": [("look_at", 0, 0, 3, 0, 0, 0, 0, 1, 0), ("push",),
                            ("translate", 1, 0, 0), ("pop",), ("push",), ("translate", -1, 0, 0)],
    "oblique_look_at_and_frustum": [("mode", "projection"), ("frustum", -0.3, 0.7, -0.2, 0.4, 0.5, 40),
                                    ("mode", "modelview"),
                                    ("look_at", 3, 4, 5, 1, 0, -1, 0.2, 1, 0.1),
                                    ("scale", 2, 0.5, 3), ("rotate", -71, 3, -1, 2)],
    "ortho2d_and_loads": [("mode", "projection"), ("ortho2d", 0, 800, 0, 600), ("mode", "modelview"),
                          ("load", fm.translate(1, 2, 3) @ fm.rotate(10, 0, 0, 1)),
                          ("mult", fm.shear(xy=0.5)), ("rotate", 90, 1, 0, 0)],
}


@pytest.mark.parametrize("name", SEQUENCES)
def test_call_sequences_equal_opengl(legacy_gl, name):
    ours, theirs = _replay(legacy_gl, SEQUENCES[name])
    for mode in ours:
        np.testing.assert_allclose(ours[mode], theirs[mode], rtol=1e-6, atol=1e-6, err_msg=mode)


def test_random_sequences_equal_opengl(legacy_gl):
    rng = np.random.default_rng(3)
    for _ in range(25):
        calls = []
        depth = 1
        for _ in range(12):
            k = rng.integers(0, 5)
            if k == 0:
                calls.append(("translate", *rng.normal(size=3)))
            elif k == 1:
                calls.append(("rotate", float(rng.uniform(-360, 360)), *rng.normal(size=3)))
            elif k == 2:
                calls.append(("scale", *rng.uniform(0.2, 3, size=3)))
            elif k == 3 and depth < 30:
                calls.append(("push",))
                depth += 1
            elif depth > 1:
                calls.append(("pop",))
                depth -= 1
        ours, theirs = _replay(legacy_gl, calls)
        np.testing.assert_allclose(ours["modelview"], theirs["modelview"], rtol=1e-5, atol=1e-5)


def test_stack_depths_match_opengl(legacy_gl):
    legacy_gl.make_current()
    _reset_gl_stacks()
    st = MatrixStack()
    for mode, q in (("modelview", GL.GL_MAX_MODELVIEW_STACK_DEPTH),
                    ("projection", GL.GL_MAX_PROJECTION_STACK_DEPTH)):
        st.matrix_mode(mode)
        limit = int(GL.glGetIntegerv(q))
        for _ in range(limit - 1):
            st.push()
        with pytest.raises(ValueError, match="overflow"):
            st.push()
        GL.glMatrixMode(GL.GL_MODELVIEW if mode == "modelview" else GL.GL_PROJECTION)
        for _ in range(limit - 1):
            GL.glPushMatrix()
        assert GL.glGetError() == GL.GL_NO_ERROR
        try:  # where GL overflows (and PyOpenGL may raise, if its error checking is on), we raise
            GL.glPushMatrix()
            err = GL.glGetError()
        except GLError as exc:
            err = exc.err
        assert err == GL.GL_STACK_OVERFLOW
        for _ in range(limit - 1):
            GL.glPopMatrix()
