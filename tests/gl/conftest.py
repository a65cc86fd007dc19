import pytest

from renderer.offscreen import ContextError, OffscreenContext


@pytest.fixture(scope="session")
def legacy_gl():
    """Mesa's compatibility profile: real fixed-function OpenGL to compare against."""
    try:
        ctx = OffscreenContext(128, 128, profile="compat")
    except ContextError as exc:
        pytest.fail(f"no legacy GL context: {exc}")
    yield ctx
    ctx.release()


@pytest.fixture(scope="session")
def core_gl():
    ctx = OffscreenContext(256, 256, profile="core")
    yield ctx
    ctx.release()
