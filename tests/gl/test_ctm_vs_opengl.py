"""F1's numbers against ``glGetFloatv`` in Mesa's compatibility context (issue 11 items 3, 4).

The GL calls F1 prints are run, as text, by real OpenGL: the camera's projection sequence (1d's
glOrtho then glTranslatef on GL_PROJECTION) and the modelview stack down to a node (3b, 3c);
what ``glGetFloatv`` returns must be the 16 floats F1 prints in that order.  And the picture of
Example 1d-translate is the one fixed-function OpenGL draws with the projection it builds itself.
"""

import re

import numpy as np
import pytest
from OpenGL import GL, GLU

from renderer import math as fm
from renderer.ctm import COURSE_3B_PRINTED, ctm_report
from renderer.examples import build_example
from renderer.math import glcalls
from renderer.view import scene_camera_matrices

_FUNCS = {"glTranslatef": GL.glTranslatef, "glTranslated": GL.glTranslated, "glRotatef": GL.glRotatef,
          "glRotated": GL.glRotated, "glScalef": GL.glScalef, "glScaled": GL.glScaled,
          "glOrtho": GL.glOrtho, "glFrustum": GL.glFrustum, "gluPerspective": GLU.gluPerspective,
          "gluOrtho2D": GLU.gluOrtho2D, "glLoadIdentity": GL.glLoadIdentity,
          "glPushMatrix": GL.glPushMatrix}


def _run(text, matrices=None):
    """Run one printed GL call in the current context (``glMultMatrixf(M)`` takes ``matrices``)."""
    m = re.match(r"(\w+)\((.*)\)$", text.strip())
    name, body = m.group(1), m.group(2)
    if name == "glMatrixMode":
        GL.glMatrixMode({"GL_PROJECTION": GL.GL_PROJECTION, "GL_MODELVIEW": GL.GL_MODELVIEW}[body])
    elif name in ("glMultMatrixf", "glLoadMatrixf"):
        vals = glcalls.column_major(matrices) if body == "M" else [float(x) for x in body.split(",")]
        fn = GL.glMultMatrixf if name == "glMultMatrixf" else GL.glLoadMatrixf
        fn(np.array(vals, dtype=np.float32))
    else:
        args = [float(x.replace("w/h", "1")) for x in body.split(",")] if body.strip() else []
        _FUNCS[name](*args)


def _get(which):
    return np.array(GL.glGetFloatv(which), dtype=np.float64).reshape(-1)


def _fresh(ctx):
    ctx.make_current()
    for mode in (GL.GL_PROJECTION, GL.GL_MODELVIEW):
        GL.glMatrixMode(mode)
        GL.glLoadIdentity()


def _report(scene, node):
    view, proj = scene_camera_matrices(scene, 1.0)
    path = tuple(scene.paths(node)[0])
    return ctm_report(scene, path, view, proj, (200, 200),
                      projection_calls=scene.active_camera.projection_calls(1.0))


def test_example_1d_projection_is_ortho_times_translate_as_gl_builds_it(legacy_gl):
    scene = build_example("1d-translate")
    r = _report(scene, next(n for n in scene.nodes if n.kind == "geometry"))
    assert r.projection_calls == ["glMatrixMode(GL_PROJECTION)", "glLoadIdentity()",
                                  "glOrtho(-1, 2, -1.5, 1.5, -1, 1)", "glTranslatef(0.5, 0.5, 0)"]
    _fresh(legacy_gl)
    for call in r.projection_calls:  # the calls F1 prints, run by OpenGL
        _run(call)
    assert GL.glGetError() == GL.GL_NO_ERROR
    gl = _get(GL.GL_PROJECTION_MATRIX)
    np.testing.assert_allclose(glcalls.column_major(r.projection), gl, atol=1e-6)
    # the course's own sequence, typed out: P = Ortho T, not T Ortho
    _fresh(legacy_gl)
    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glOrtho(-1.0, 2.0, -1.5, 1.5, -1.0, 1.0)
    GL.glTranslatef(0.5, 0.5, 0.0)
    np.testing.assert_allclose(_get(GL.GL_PROJECTION_MATRIX), gl, atol=1e-7)
    other = fm.translate(0.5, 0.5, 0) @ fm.ortho(-1, 2, -1.5, 1.5, -1, 1)
    assert np.abs(np.asarray(glcalls.column_major(other)) - gl).max() > 0.1
    # the modelview stays GL's default: the translate is not moved onto it
    np.testing.assert_allclose(r.modelview, np.eye(4), atol=1e-12)


@pytest.mark.parametrize("extra", ["glRotatef(30, 1, 1, 0); glScalef(1, 2, 1)",
                                   "glMultMatrixf(1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0.2, 0, 0, 1)",
                                   "glLoadIdentity(); glOrtho(-2, 2, -2, 2, -5, 5); glTranslated(0, 1, 0)"])
@pytest.mark.parametrize("kind", ["perspective", "orthographic", "frustum"])
def test_extra_projection_calls_equal_opengl(legacy_gl, kind, extra):
    from renderer.scene import Camera

    cam = Camera("c", projection=kind, fovy=50, near=0.5, far=30, left=-0.4, right=0.6, bottom=-0.3,
                 top=0.5, extra_projection=extra)
    calls = cam.projection_calls(1.5)
    _fresh(legacy_gl)
    for c in calls:
        _run(c.text)
    np.testing.assert_allclose(glcalls.column_major(cam.projection_matrix(1.5)),
                               _get(GL.GL_PROJECTION_MATRIX), rtol=1e-6, atol=1e-6)


def _replay_modelview(ctx, report, view):
    """The report's stack run by OpenGL: the view loaded, then each level's printed calls."""
    _fresh(ctx)
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glLoadMatrixd(np.ascontiguousarray(view.T))
    for lv in report.levels[1:]:
        for call in lv.calls:
            _run(call, lv.local)
    assert GL.glGetError() == GL.GL_NO_ERROR
    depth = int(GL.glGetIntegerv(GL.GL_MODELVIEW_STACK_DEPTH))
    out = _get(GL.GL_MODELVIEW_MATRIX)
    for _ in range(depth - 1):
        GL.glPopMatrix()
    return out


@pytest.mark.parametrize("key", ["3b", "3c"])
def test_modelview_f1_prints_is_glgetfloatv(legacy_gl, key):
    scene = build_example(key)
    view, _ = scene_camera_matrices(scene, 1.0)
    for node in [n for n in scene.nodes if n.kind == "geometry"]:
        r = _report(scene, node)
        gl = _replay_modelview(legacy_gl, r, view)
        np.testing.assert_allclose(glcalls.column_major(r.modelview), gl, atol=2e-5)
        # the composed model matrix C is GL's modelview with no view loaded
        gl_c = _replay_modelview(legacy_gl, r, np.eye(4))
        np.testing.assert_allclose(glcalls.column_major(r.composed), gl_c, atol=2e-5)


def test_example_3b_c_is_what_opengl_computes_not_the_course_print(legacy_gl):
    scene = build_example("3b")
    c_node = next(n for n in scene.nodes if n.name.startswith("C = "))
    r = _report(scene, c_node)
    _fresh(legacy_gl)
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glTranslatef(1.5, 2.5, 3.5)  # the course's sequence, with glRotatef's angle first
    GL.glRotatef(45.0, 0.0, 1.0, 0.0)
    GL.glTranslatef(-1.5, -2.5, -3.5)
    gl = _get(GL.GL_MODELVIEW_MATRIX)
    np.testing.assert_allclose(glcalls.column_major(r.local), gl, atol=1e-6)
    assert r.local_decomposition["rotation"] == "45.000 deg about [0.0, 1.0, 0.0]"
    # the printed C's rotation part agrees, its translation does not
    printed = np.asarray(COURSE_3B_PRINTED)
    assert np.abs(printed[:12] - gl[:12]).max() < 0.01
    assert np.abs(printed[12:15] - gl[12:15]).max() > 1.0
    assert any("Why they differ" in line for line in r.note)
    # the listing's glRotatef(0.0f, 45.0f, 0.0f, 1.0f), as written, rotates by 0: the identity
    _fresh(legacy_gl)
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glTranslatef(1.5, 2.5, 3.5)
    GL.glRotatef(0.0, 45.0, 0.0, 1.0)
    GL.glTranslatef(-1.5, -2.5, -3.5)
    np.testing.assert_allclose(_get(GL.GL_MODELVIEW_MATRIX), np.eye(4).reshape(-1), atol=1e-6)


def _gl_projection(ctx, calls):
    _fresh(ctx)
    for c in calls:
        _run(c)
    p = _get(GL.GL_PROJECTION_MATRIX).reshape(4, 4).T
    GL.glMatrixMode(GL.GL_MODELVIEW)
    return p


def test_example_1d_translate_draws_what_fixed_function_draws(draw, legacy_gl):
    from fixed_function import draw_fixed_function

    scene = build_example("1d-translate")
    ours = draw(scene)
    # the reference: the course's calls run by OpenGL itself on GL_PROJECTION, then drawn by
    # the fixed-function pipeline with the modelview at the identity (the camera's view)
    proj = _gl_projection(legacy_gl, ["glMatrixMode(GL_PROJECTION)", "glLoadIdentity()",
                                      "glOrtho(-1, 2, -1.5, 1.5, -1, 1)", "glTranslatef(0.5, 0.5, 0)"])
    legacy_gl.bind()
    view, _ = scene_camera_matrices(scene, 1.0)
    draw_fixed_function(scene, view, proj)
    ref = legacy_gl.read()[:, :, :3].astype(np.int16)
    drawn = (ref.sum(axis=2) > 0).mean()
    assert drawn > 0.02, "the reference drew (almost) nothing"
    diff = np.abs(ours - ref).max(axis=2)
    assert (diff <= 2).mean() >= 0.995, f"max diff {diff.max()}"
    # and the translate moved the picture: 1d-ortho's differs
    plain = draw(build_example("1d-ortho"))
    assert (np.abs(plain - ref).max(axis=2) > 50).mean() > 0.02
    # the sphere's centre went to NDC (0, 1/3): its drawn pixels are centred there
    ys, xs = np.nonzero(ref.sum(axis=2) > 0)
    h, w = ref.shape[:2]
    assert abs(xs.mean() - (w - 1) / 2) < 3
    row_ndc = 1 - 2 * (ys.mean() + 0.5) / h  # read() rows: top first, or bottom first
    assert min(abs(row_ndc - 1 / 3), abs(-row_ndc - 1 / 3)) < 0.03
