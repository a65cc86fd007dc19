import numpy as np
import pytest

from renderer.offscreen import ContextError, OffscreenContext

SIZE = 200


@pytest.fixture(scope="session")
def legacy_gl():
    """Mesa's compatibility profile: real fixed-function OpenGL to compare against."""
    try:
        ctx = OffscreenContext(SIZE, SIZE, profile="compat")
    except ContextError as exc:
        pytest.fail(f"no legacy GL context: {exc}")
    yield ctx
    ctx.release()


@pytest.fixture(scope="session")
def core_gl():
    ctx = OffscreenContext(SIZE, SIZE, profile="core")
    yield ctx
    ctx.release()


@pytest.fixture(scope="session")
def renderer(core_gl):
    from renderer.gl import Renderer

    core_gl.make_current()
    r = Renderer()
    yield r
    core_gl.make_current()
    r.release()


class Draw:
    """Render scenes with Frustum's renderer (core context) and read them back."""

    def __init__(self, ctx, r):
        self.ctx, self.r = ctx, r

    def __call__(self, scene, view=None, proj=None, size=SIZE):
        from renderer.view import scene_camera_matrices

        self.ctx.make_current()
        if (self.ctx.width, self.ctx.height) != (size, size):
            self.ctx.resize(size, size)
        if view is None:
            view, proj = scene_camera_matrices(scene, 1.0)
        self.stats = self.r.render(scene, view, proj)
        assert self.stats.gl_errors == [], f"GL errors {self.stats.gl_errors}"
        return self.ctx.read()[:, :, :3].astype(np.int16)


@pytest.fixture()
def draw(core_gl, renderer):
    return Draw(core_gl, renderer)


@pytest.fixture()
def draw_legacy(legacy_gl):
    from fixed_function import draw_fixed_function

    from renderer.view import scene_camera_matrices

    def run(scene, view=None, proj=None):
        legacy_gl.make_current()
        legacy_gl.bind()
        if view is None:
            view, proj = scene_camera_matrices(scene, 1.0)
        draw_fixed_function(scene, view, proj)
        return legacy_gl.read()[:, :, :3].astype(np.int16)

    return run
