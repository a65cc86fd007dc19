"""``imaging.mipmap_chain(..., "box")`` against the real ``gluBuild2DMipmaps`` (Mesa's libGLU)
in a compatibility context: every level read back with ``glGetTexImage`` must be equal, byte for
byte, for power-of-two and other sizes, RGB and RGBA, including GLU's zeroed last row when only
one side is a power of two (``exact=True``).

Pixel rows go to GL unchanged (row 0 first, as ``Image.pixels`` keeps them) with
``GL_UNPACK_ALIGNMENT`` 1: GLU reads the user's rows with the current unpack alignment but
uploads its own packed levels under it too, so with the default of 4 an RGB image whose row is
not a multiple of 4 bytes is garbled by GLU itself.
"""

import ctypes.util

import numpy as np
import pytest

from renderer import imaging

pytestmark = pytest.mark.timeout(120)

SIZES = [(16, 16), (64, 32), (32, 64), (100, 60), (1, 7), (7, 1), (1, 1), (2, 1), (3, 5),
         (5, 3), (100, 64), (64, 100), (6, 6), (12, 6), (257, 255), (640, 480)]


@pytest.fixture(scope="module")
def glu(legacy_gl):
    legacy_gl.make_current()
    try:
        from OpenGL import GLU
    except ImportError as exc:  # pragma: no cover - reported, not skipped
        pytest.fail(f"PyOpenGL's GLU module cannot be imported ({exc}); "
                    f"libGLU.so.1 is {ctypes.util.find_library('GLU')!r} (Debian: libglu1-mesa)")
    if not bool(GLU.gluBuild2DMipmaps):
        pytest.fail("gluBuild2DMipmaps is not available: PyOpenGL found no libGLU "
                    f"(ctypes finds {ctypes.util.find_library('GLU')!r}; Debian: libglu1-mesa)")
    return GLU


def glu_levels(GLU, px: np.ndarray) -> list[np.ndarray]:
    from OpenGL import GL

    h, w, c = px.shape
    fmt = {3: GL.GL_RGB, 4: GL.GL_RGBA}[c]
    tex = GL.glGenTextures(1)
    try:
        GL.glBindTexture(GL.GL_TEXTURE_2D, tex)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        rc = GLU.gluBuild2DMipmaps(GL.GL_TEXTURE_2D, fmt, w, h, fmt, GL.GL_UNSIGNED_BYTE,
                                   np.ascontiguousarray(px))
        assert rc == 0, f"gluBuild2DMipmaps returned {rc}"
        levels, level = [], 0
        while True:
            lw = GL.glGetTexLevelParameteriv(GL.GL_TEXTURE_2D, level, GL.GL_TEXTURE_WIDTH)
            lh = GL.glGetTexLevelParameteriv(GL.GL_TEXTURE_2D, level, GL.GL_TEXTURE_HEIGHT)
            if lw == 0:
                break
            data = GL.glGetTexImage(GL.GL_TEXTURE_2D, level, fmt, GL.GL_UNSIGNED_BYTE)
            levels.append(np.frombuffer(data, np.uint8).reshape(lh, lw, c).copy())
            level += 1
        assert GL.glGetError() == GL.GL_NO_ERROR
        return levels
    finally:
        GL.glDeleteTextures([tex])
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 4)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 4)


def assert_same_chain(mine, ref, what):
    assert [lv.shape for lv in mine] == [lv.shape for lv in ref], what
    for i, (a, b) in enumerate(zip(mine, ref, strict=True)):
        if not np.array_equal(a, b):
            bad = np.argwhere((a != b).any(axis=2))
            y, x = bad[0]
            pytest.fail(f"{what} level {i}: {len(bad)} texels differ, first at ({x}, {y}): "
                        f"ours {a[y, x].tolist()}, GLU's {b[y, x].tolist()}")


@pytest.mark.parametrize("w,h", SIZES)
@pytest.mark.parametrize("channels", [3, 4])
def test_random_images_match_glu_exactly(glu, w, h, channels):
    px = np.random.default_rng(w * 1000 + h).integers(0, 256, (h, w, channels), dtype=np.uint8)
    ref = glu_levels(glu, px)
    assert [lv.shape[1::-1] for lv in ref] == imaging.level_sizes(w, h)
    assert_same_chain(imaging.mipmap_chain(px), ref, f"{w}x{h}x{channels}")


@pytest.mark.parametrize("name", ["uv_grid", "mip_test", "decal", "zone_plate"])
def test_builtins_match_glu_exactly(glu, name):
    px = imaging.builtin_image(name).pixels
    assert_same_chain(imaging.mipmap_chain(px), glu_levels(glu, px), name)


def test_smooth_and_saturated_images_match_glu(glu):
    y, x = np.mgrid[0:75, 0:90]
    smooth = np.stack([x * 255 // 89, y * 255 // 74, (x + y) % 256, np.full_like(x, 255)],
                      axis=2).astype(np.uint8)
    white = np.full((33, 47, 3), 255, np.uint8)  # truncation in GLU's float box, not rounding
    for name, px in (("smooth 90x75", smooth), ("white 47x33", white)):
        assert_same_chain(imaging.mipmap_chain(px), glu_levels(glu, px), name)


def test_glu_really_zeroes_the_last_row_when_one_side_is_a_power_of_two(glu):
    px = np.full((64, 100, 3), 200, np.uint8)
    ref = glu_levels(glu, px)
    assert (ref[0][-1] == 0).all() and (ref[0][:-1] == 200).all()
    fixed = imaging.mipmap_chain(px, exact=False)[0]
    assert (fixed == 200).all()
