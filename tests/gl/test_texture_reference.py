"""The fixed-function texture reference checked against OpenGL's own equations.

Before Frustum's texturing is compared with ``fixed_function.draw_fixed_function``, the reference
itself must be right: these tests draw simple scenes with it (mostly a quad filling the window,
view and projection identity, so pixel (x, y) has texture coordinates ((x + .5)/W, (y + .5)/H))
and compare the pixels with what the OpenGL 2.1 specification predicts, computed in numpy
(``texture_equations``): texel lookup with every wrap mode, bilinear filtering, mipmap selection
(section 3.8.8), the texture functions of table 3.22, the combiner functions and operands of
tables 3.23-3.25, texgen (section 2.12.4: object and eye linear, sphere map, q) and the texture
matrix.  They also check the GL state the reference sets and that it leaves none behind.
"""

import numpy as np
import pytest
import texture_cases as tc
from fixed_function import TextureStack, _environment, _texgen, _upload, draw_fixed_function
from OpenGL import GL
from texture_equations import clear_of_edges, combiner_expected, env_expected, sample

from renderer import math as fm
from renderer.imaging import mipmap_chain
from renderer.scene import Geometry, Group, Light, Material, Scene, Texture, Transform

pytestmark = pytest.mark.gl

N = 200  # the legacy context's size (conftest.SIZE)
EYE = np.eye(4)


# --- drawing ----------------------------------------------------------------------------------
def _render(ctx, scene, view=EYE, proj=EYE) -> np.ndarray:
    """RGBA floats in [0, 255], row 0 at the bottom (so [y, x] is window pixel (x, y))."""
    ctx.make_current()
    ctx.bind()
    draw_fixed_function(scene, view, proj)
    return ctx.read()[::-1].astype(np.float64)


def _fullscreen(texture, color=(1.0, 1.0, 1.0, 1.0), uvs=True, lit=False, **quad) -> Scene:
    root = Group("Root")
    scene = Scene(root)
    scene.settings.lighting = lit
    parent = root.add_child(texture) if texture is not None else root
    parent.add_child(Geometry(mesh=tc.quad_mesh(2.0, uvs=uvs, **quad), color=color))
    return scene


def _pixel_uv(lo=(0.0, 0.0), hi=(1.0, 1.0)):
    f = (np.arange(N) + 0.5) / N
    u = lo[0] + f * (hi[0] - lo[0])
    v = lo[1] + f * (hi[1] - lo[1])
    return np.meshgrid(u, v)  # [y, x]


def _ndc():
    f = 2.0 * (np.arange(N) + 0.5) / N - 1.0
    return np.meshgrid(f, f)


def _close(got, want, tol=2.0, frac=1.0, mask=None):
    diff = np.abs(np.asarray(got, float) - np.asarray(want, float))
    diff = diff.max(axis=-1) if diff.ndim == 3 else diff
    if mask is not None:
        diff = diff[mask]
    ok = (diff <= tol).mean()
    assert ok >= frac, f"only {ok:.4f} within {tol} (max {diff.max():.1f}, at least {frac} wanted)"


def _image_texture(pixels, **fields):
    fields.setdefault("min_filter", "nearest")
    fields.setdefault("mag_filter", "nearest")
    return tc.image_texture(pixels, "ref", **fields)


IMG_RGB = tc.rgb_image(8, seed=11)
IMG_RGBA = tc.rgba_image(8, seed=12)


# --- lookup, filters, wrap ----------------------------------------------------------------------
@pytest.mark.parametrize("img", [IMG_RGB, IMG_RGBA], ids=["rgb", "rgba"])
def test_replace_with_nearest_shows_the_texels(legacy_gl, img):
    got = _render(legacy_gl, _fullscreen(_image_texture(img, env_mode="replace"), color=(0.3, 0.3, 0.3, 0.5)))
    s, t = _pixel_uv()
    want = sample(img, s, t) * 255
    if img.shape[2] == 3:
        want[..., 3] = 0.5 * 255  # GL_REPLACE on an RGB texture keeps the fragment's alpha
    _close(got, want, tol=1)


def test_a_non_square_texture_keeps_its_row_order(legacy_gl):
    img = tc.rgb_image(8, seed=13)[:2]  # 8 wide, 2 high; row 0 is t = 0, the bottom
    got = _render(legacy_gl, _fullscreen(_image_texture(img, env_mode="replace")))
    s, t = _pixel_uv()
    _close(got[..., :3], sample(img, s, t)[..., :3] * 255, tol=1)
    assert np.allclose(got[2, 2, :3], img[0, 0], atol=1)  # bottom-left pixel: first texel


@pytest.mark.parametrize("wrap", ["repeat", "clamp_to_edge", "clamp_to_border", "mirrored_repeat"])
@pytest.mark.parametrize("filt", ["nearest", "linear"])
def test_wrap_modes_and_magnification(legacy_gl, wrap, filt):
    border = (0.9, 0.1, 0.8, 1.0)
    tex = _image_texture(IMG_RGB, env_mode="replace", wrap_s=wrap, wrap_t=wrap, mag_filter=filt,
                         border_color=border)
    got = _render(legacy_gl, _fullscreen(tex, uv_lo=(-1.0, -1.0), uv_hi=(2.0, 2.0)))
    s, t = _pixel_uv((-1.0, -1.0), (2.0, 2.0))
    want = sample(IMG_RGB, s, t, filt, (wrap, wrap), border) * 255
    _close(got[..., :3], want[..., :3], tol=2, frac=0.999)


def test_wrap_s_and_t_are_separate(legacy_gl):
    tex = _image_texture(IMG_RGB, env_mode="replace", wrap_s="mirrored_repeat",
                         wrap_t="clamp_to_border", border_color=(0.2, 0.9, 0.1, 1.0))
    got = _render(legacy_gl, _fullscreen(tex, uv_lo=(-1.0, -1.0), uv_hi=(2.0, 2.0)))
    s, t = _pixel_uv((-1.0, -1.0), (2.0, 2.0))
    want = sample(IMG_RGB, s, t, "nearest", ("mirrored_repeat", "clamp_to_border"), (0.2, 0.9, 0.1, 1))
    _close(got[..., :3], want[..., :3] * 255, tol=1)


def _levels_case(legacy_gl, min_filter, rho, pixels):
    """A 64x64 texture repeated across the window at ``rho`` level-0 texels per pixel."""
    k = rho * N / pixels.shape[0]
    tex = _image_texture(pixels, env_mode="replace", min_filter=min_filter)
    got = _render(legacy_gl, _fullscreen(tex, uv_hi=(k, k)))
    return got, _pixel_uv((0.0, 0.0), (k, k))


MIP_IMAGE = tc.rgb_image(64, seed=14)


@pytest.mark.parametrize("min_filter", ["nearest_mipmap_nearest", "linear_mipmap_nearest",
                                        "nearest_mipmap_linear", "linear_mipmap_linear"])
def test_minification_by_four_reads_mipmap_level_two(legacy_gl, min_filter):
    # rho = 4 texels a pixel: lambda = 2 exactly, and each pixel centre is a level-2 texel centre
    got, (s, t) = _levels_case(legacy_gl, min_filter, 4, MIP_IMAGE)
    level2 = mipmap_chain(MIP_IMAGE, "box")[2]
    _close(got[..., :3], sample(level2, s, t)[..., :3] * 255, tol=2, frac=0.99)


@pytest.mark.parametrize("min_filter", ["nearest", "linear"])
def test_minification_without_mipmaps_reads_level_zero(legacy_gl, min_filter):
    # rho = 3: lambda = log2(3); pixel centres fall on level-0 texel centres
    got, (s, t) = _levels_case(legacy_gl, min_filter, 3, MIP_IMAGE)
    _close(got[..., :3], sample(MIP_IMAGE, s, t)[..., :3] * 255, tol=1)


@pytest.mark.parametrize("min_filter", ["nearest_mipmap_nearest", "linear_mipmap_nearest",
                                        "nearest_mipmap_linear", "linear_mipmap_linear"])
def test_mipmap_selection_between_levels(legacy_gl, min_filter):
    """lambda = log2(3) = 1.585: *_MIPMAP_NEAREST takes level 2 (d = ceil(lambda + 1/2) - 1),
    *_MIPMAP_LINEAR blends levels 1 and 2 by frac(lambda) (GL 2.1 section 3.8.8)."""
    smooth = tc.rgb_image(64, seed=15, block=8)
    got, (s, t) = _levels_case(legacy_gl, min_filter, 3, smooth)
    chain = mipmap_chain(smooth, "box")
    inner = min_filter.split("_")[0]
    lam = np.log2(3.0)
    if min_filter.endswith("mipmap_nearest"):
        want = sample(chain[2], s, t, inner)
    else:
        f = lam - 1.0
        want = (1 - f) * sample(chain[1], s, t, inner) + f * sample(chain[2], s, t, inner)
    _close(got[..., :3], want[..., :3] * 255, tol=3, frac=0.98)


# --- texture environment ------------------------------------------------------------------------
CF = np.array([0.9, 0.6, 0.3, 0.7])  # the fragment's (primary) colour
CC = np.array([0.2, 0.5, 0.9, 0.4])  # GL_TEXTURE_ENV_COLOR


@pytest.mark.parametrize("mode", ["replace", "modulate", "decal", "blend", "add"])
@pytest.mark.parametrize("img", ["rgb", "rgba"])
def test_texture_functions(legacy_gl, mode, img):
    pixels = IMG_RGB if img == "rgb" else IMG_RGBA
    tex = _image_texture(pixels, env_mode=mode, env_color=tuple(CC))
    got = _render(legacy_gl, _fullscreen(tex, color=tuple(CF)))
    s, t = _pixel_uv()
    _close(got, env_expected(mode, sample(pixels, s, t), img == "rgb", CF, CC) * 255, tol=2)


def test_modulate_multiplies_the_lit_colour(legacy_gl):
    def scene(texture):
        root = Group("Root")
        sc = Scene(root)
        root.add_child(Light("L", position=(0.3, 0.4, 1.0, 0.0)))
        m = root.add_child(Material("m", ambient=(0.2, 0.2, 0.2, 1), diffuse=(0.7, 0.8, 0.9, 1),
                                    specular=(0, 0, 0, 1), shininess=0))
        parent = m.add_child(texture) if texture is not None else m
        parent.add_child(Geometry(mesh=tc.quad_mesh(2.0, divisions=8)))
        return sc

    lit = _render(legacy_gl, scene(None))
    got = _render(legacy_gl, scene(_image_texture(IMG_RGB, env_mode="modulate")))
    s, t = _pixel_uv()
    texel = sample(IMG_RGB, s, t)
    flat = lit[..., :3].reshape(-1, 3)
    assert flat.std(axis=0).max() < 1.0 and flat.mean() > 100  # lit, one colour (directional)
    _close(got[..., :3], lit[..., :3] * texel[..., :3], tol=2)


COLOURS = ((0.9, 0.2, 0.1, 1.0), (0.2, 0.9, 0.3, 0.6), (0.1, 0.3, 0.9, 0.2), (0.9, 0.9, 0.2, 0.9))


def _primary():
    """The quad's interpolated vertex colours at each pixel (bilinear over the window)."""
    s, t = _pixel_uv()
    c = np.array(COLOURS)
    fx, fy = s[..., None], t[..., None]
    return (1 - fx) * (1 - fy) * c[0] + fx * (1 - fy) * c[1] + fx * fy * c[2] + (1 - fx) * fy * c[3]


def _combine_check(legacy_gl, img, **fields):
    fields.setdefault("env_color", (0.3, 0.6, 0.9, 0.4))
    tex = _image_texture(img, env_mode="combine", **fields)
    got = _render(legacy_gl, _fullscreen(tex, colors=COLOURS, divisions=8))
    s, t = _pixel_uv()
    want = combiner_expected(sample(img, s, t), _primary(), tex)
    # the scales multiply the rounding of the interpolated colour too
    _close(got, want * 255, tol=2 + max(tex.rgb_scale, tex.alpha_scale), frac=0.995)


@pytest.mark.parametrize("fn", ["replace", "modulate", "add", "add_signed", "interpolate", "subtract",
                                "dot3_rgb", "dot3_rgba"])
def test_combine_rgb_functions(legacy_gl, fn):
    _combine_check(legacy_gl, IMG_RGBA, combine_rgb=fn,
                   rgb_sources=("texture", "primary_color", "constant"),
                   rgb_operands=("src_color", "src_color", "src_alpha"))


@pytest.mark.parametrize("fn", ["replace", "modulate", "add", "add_signed", "interpolate", "subtract"])
def test_combine_alpha_functions(legacy_gl, fn):
    _combine_check(legacy_gl, IMG_RGBA, combine_rgb="replace", combine_alpha=fn,
                   alpha_sources=("texture", "primary_color", "constant"),
                   alpha_operands=("src_alpha", "one_minus_src_alpha", "src_alpha"))


@pytest.mark.parametrize("fields", [
    dict(combine_rgb="interpolate", rgb_sources=("constant", "texture", "primary_color"),
         rgb_operands=("one_minus_src_color", "src_alpha", "one_minus_src_alpha")),
    dict(combine_rgb="modulate", rgb_sources=("previous", "texture", "texture"),
         rgb_operands=("src_alpha", "one_minus_src_color", "src_color"), rgb_scale=2.0),
    dict(combine_rgb="add_signed", rgb_sources=("texture", "previous", "constant"), rgb_scale=4.0,
         combine_alpha="modulate", alpha_operands=("one_minus_src_alpha", "src_alpha", "src_alpha"),
         alpha_scale=2.0),
    dict(combine_rgb="subtract", rgb_sources=("primary_color", "texture", "constant"),
         rgb_operands=("src_color", "src_alpha", "src_color"), img="rgb"),
], ids=["inverted-operands", "previous-alpha-scale-2", "add-signed-scale-4", "rgb-image"])
def test_combine_sources_operands_and_scales(legacy_gl, fields):
    img = IMG_RGB if fields.pop("img", "rgba") == "rgb" else IMG_RGBA
    _combine_check(legacy_gl, img, **fields)


def test_rgb_scale_does_not_apply_outside_combine(legacy_gl):
    tex = _image_texture(IMG_RGB, env_mode="modulate", rgb_scale=4.0, alpha_scale=2.0)
    got = _render(legacy_gl, _fullscreen(tex, color=tuple(CF)))
    s, t = _pixel_uv()
    _close(got, env_expected("modulate", sample(IMG_RGB, s, t), True, CF, CC) * 255, tol=2)


# --- texgen and the texture matrix ----------------------------------------------------------------
COORDS = tc.coordinate_image(256)


def _readable(s, t):
    """Where coordinate_image(256) with clamp_to_edge tells (s, t) back (away from the clamp)."""
    lo, hi = 0.6 / 256, 1 - 0.6 / 256
    return (s > lo) & (s < hi) & (t > lo) & (t < hi)


def _coords_of(got):
    """(s, t) read back from a render of ``coordinate_image(256)`` with linear filtering."""
    return (got[..., 0] + 0.5) / 256.0, (got[..., 1] + 0.5) / 256.0


@pytest.mark.parametrize("preset", ["Figure 3.3 (a)", "Figure 3.3 (b)", "Figure 3.3 (c)", "Example 7"])
def test_object_linear_with_the_course_planes(legacy_gl, preset):
    from renderer.scene.texture import TEXGEN_PRESETS

    ps, pt = (np.array(p) for p in TEXGEN_PRESETS[preset])
    tex = _image_texture(IMG_RGB, env_mode="replace", texgen_s="object_linear",
                         texgen_t="object_linear", object_plane_s=tuple(ps), object_plane_t=tuple(pt))
    got = _render(legacy_gl, _fullscreen(tex, uvs=False))
    x, y = _ndc()  # object coordinates of the full-window quad (z = 0)
    s = ps[0] * x + ps[1] * y + ps[3]
    t = pt[0] * x + pt[1] * y + pt[3]
    _close(got[..., :3], sample(IMG_RGB, s, t)[..., :3] * 255, tol=1, mask=clear_of_edges(IMG_RGB, s, t))


def _eye_scene(where: str):
    """A quad translated by (0.4, 0, 0); the texture eye-linear on s and t, at the root, below
    the translation, or the geometry's own."""
    tex = _image_texture(COORDS, env_mode="replace", mag_filter="linear", min_filter="linear",
                         wrap_s="clamp_to_edge", wrap_t="clamp_to_edge",
                         texgen_s="eye_linear", texgen_t="eye_linear",
                         eye_plane_s=(0.25, 0.0, 0.0, 0.5), eye_plane_t=(0.05, 0.3, 0.0, 0.45))
    root = Group("Root")
    scene = Scene(root)
    scene.settings.lighting = False
    top = root.add_child(tex) if where == "root" else root
    t = top.add_child(Transform(translation=(0.4, 0.0, 0.0), scale=(1.5, 1.5, 1.0)))
    below = t.add_child(tex) if where == "below" else t
    below.add_child(Geometry(mesh=tc.quad_mesh(2.0, uvs=False), texture=tex if where == "own" else None))
    return scene


@pytest.mark.parametrize("where", ["root", "below", "own"])
def test_eye_planes_are_fixed_where_the_texture_is(legacy_gl, where):
    """glTexGen(GL_EYE_PLANE) stores p M^-1 for the modelview M current when it is called: the
    plane stays in the coordinates of the Texture node's place (whatever the view), and for a
    geometry's own texture in the geometry's own coordinates."""
    view = fm.translate(-0.3, 0.1, 0.0) @ fm.scale(0.8, 0.8, 1.0)
    got = _render(legacy_gl, _eye_scene(where), view=view)
    x, y = _ndc()
    world_x, world_y = (x + 0.3) / 0.8, (y - 0.1) / 0.8
    if where == "root":
        px, py = world_x, world_y
    else:  # the quad's own coordinates: undo translate(0.4) scale(1.5)
        px, py = (world_x - 0.4) / 1.5, world_y / 1.5
    inside = (np.abs((world_x - 0.4) / 1.5) < 0.99) & (np.abs(world_y / 1.5) < 0.99)
    s, t = _coords_of(got)
    want_s, want_t = 0.25 * px + 0.5, 0.05 * px + 0.3 * py + 0.45
    inside &= _readable(want_s, want_t)
    assert inside.mean() > 0.3
    _close(np.dstack([s, t]) * 256, np.dstack([want_s, want_t]) * 256, tol=1.5, mask=inside)


def test_sphere_map_on_a_sphere(legacy_gl):
    """s, t = r_x / m + 1/2, r_y / m + 1/2 with r the eye direction reflected about the normal
    and m = 2 sqrt(r_x^2 + r_y^2 + (r_z + 1)^2) (GL 2.1 equation 2.xx), per vertex, here
    against the exact value per pixel on a finely tessellated sphere seen orthographically."""
    tex = _image_texture(COORDS, env_mode="replace", mag_filter="linear", min_filter="linear",
                         wrap_s="clamp_to_edge", wrap_t="clamp_to_edge",
                         texgen_s="sphere_map", texgen_t="sphere_map")
    root = Group("Root")
    scene = Scene(root)
    scene.settings.lighting = False
    centre, radius = np.array([0.1, -0.05, -3.0]), 0.8
    t = root.add_child(tex).add_child(Transform(translation=tuple(centre)))
    t.add_child(Geometry("sphere", params={"radius": radius, "slices": 128, "stacks": 128}))
    got = _render(legacy_gl, scene, proj=fm.ortho(-1, 1, -1, 1, 1, 10))
    x, y = _ndc()
    dx, dy = x - centre[0], y - centre[1]
    inside = dx * dx + dy * dy < (0.85 * radius) ** 2
    dz = np.sqrt(np.clip(radius * radius - dx * dx - dy * dy, 0, None))
    p = np.dstack([x, y, centre[2] + dz])  # the visible surface point, eye coordinates
    n = (p - centre) / radius
    u = p / np.linalg.norm(p, axis=-1, keepdims=True)
    r = u - 2 * n * np.sum(n * u, axis=-1, keepdims=True)
    m = 2 * np.sqrt(r[..., 0] ** 2 + r[..., 1] ** 2 + (r[..., 2] + 1) ** 2)
    s, tt = _coords_of(got)
    want = np.dstack([r[..., 0] / m + 0.5, r[..., 1] / m + 0.5])
    _close(np.dstack([s, tt]) * 256, want * 256, tol=2.5, frac=0.98, mask=inside)


@pytest.mark.parametrize("fields", [
    dict(offset=(0.2, -0.1)),
    dict(rotation=30.0),
    dict(scale=(0.5, 0.8)),
    dict(offset=(0.3, 0.1), rotation=-20.0, scale=(0.6, 0.7)),
    dict(matrix_mode="matrix",
         matrix=(0.8, 0.1, 0.0, 0.05, -0.1, 0.7, 0.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.2, 0.1, 0.0, 1.0)),
], ids=["offset", "rotate", "scale", "components", "raw-projective"])
def test_the_texture_matrix(legacy_gl, fields):
    tex = _image_texture(COORDS, env_mode="replace", mag_filter="linear", min_filter="linear",
                         wrap_s="clamp_to_edge", wrap_t="clamp_to_edge", **fields)
    got = _render(legacy_gl, _fullscreen(tex))
    u, v = _pixel_uv()
    m = tex.texture_matrix
    st = np.einsum("ij,yxj->yxi", m, np.dstack([u, v, np.zeros_like(u), np.ones_like(u)]))
    want_s, want_t = st[..., 0] / st[..., 3], st[..., 1] / st[..., 3]
    ok = _readable(want_s, want_t)
    s, t = _coords_of(got)
    _close(np.dstack([s, t]) * 256, np.dstack([want_s, want_t]) * 256, tol=1.5, frac=0.995, mask=ok)
    assert ok.mean() > 0.3


def test_texgen_q_divides(legacy_gl):
    tex = _image_texture(COORDS, env_mode="replace", mag_filter="linear", min_filter="linear",
                         wrap_s="clamp_to_edge", wrap_t="clamp_to_edge",
                         texgen_s="object_linear", texgen_t="object_linear", texgen_q="object_linear",
                         object_plane_s=(0.3, 0.0, 0.0, 0.5), object_plane_t=(0.0, 0.3, 0.0, 0.5),
                         object_plane_q=(0.25, 0.1, 0.0, 1.0))
    got = _render(legacy_gl, _fullscreen(tex, uvs=False))
    x, y = _ndc()
    q = 0.25 * x + 0.1 * y + 1.0
    s, t = _coords_of(got)
    want = np.dstack([(0.3 * x + 0.5) / q, (0.3 * y + 0.5) / q])
    _close(np.dstack([s, t]) * 256, want * 256, tol=1.5, frac=0.995)


# --- scoping, and the GL state the reference sets and leaves ------------------------------------------
def _two_quads(left_texture=None, own=None, outer=None):
    """Two half-window quads: the left one under ``left_texture`` (or with ``own``), both under
    ``outer``; returns the scene."""
    root = Group("Root")
    scene = Scene(root)
    scene.settings.lighting = False
    top = root.add_child(outer) if outer is not None else root
    left = top.add_child(Transform(translation=(-0.5, 0.0, 0.0), scale=(0.5, 1.0, 1.0)))
    right = top.add_child(Transform(translation=(0.5, 0.0, 0.0), scale=(0.5, 1.0, 1.0)))
    parent = left.add_child(left_texture) if left_texture is not None else left
    parent.add_child(Geometry(mesh=tc.quad_mesh(2.0), texture=own, color=(0.2, 0.4, 0.6, 1.0)))
    right.add_child(Geometry(mesh=tc.quad_mesh(2.0), color=(0.2, 0.4, 0.6, 1.0)))
    return scene


def _halves(got):
    return got[:, : N // 2, :3], got[:, N // 2 :, :3]


def _half_uv():
    """(s, t) on each half-window quad (uvs 0..1 across each half)."""
    f = (np.arange(N // 2) + 0.5) / (N // 2)
    s, t = np.meshgrid(np.concatenate([f, f]), (np.arange(N) + 0.5) / N)
    return s, t


def _replace(img, **kw):
    return _image_texture(img, env_mode="replace", **kw)


def test_the_nearest_texture_wins_and_the_outer_comes_back(legacy_gl):
    outer, inner = _replace(IMG_RGB), _replace(IMG_RGBA, offset=(0.25, 0.0))
    got = _render(legacy_gl, _two_quads(left_texture=inner, outer=outer))
    left, right = _halves(got)
    s, t = _half_uv()  # each quad spans the texture once
    want = sample(IMG_RGB, s, t)[..., :3] * 255
    want_left = sample(IMG_RGBA, s + 0.25, t)[..., :3] * 255
    ok = clear_of_edges(IMG_RGB, s, t)
    _close(left, want_left[:, : N // 2], tol=1, mask=ok[:, : N // 2])
    _close(right, want[:, N // 2 :], tol=1, mask=ok[:, N // 2 :])  # the outer one, identity matrix


def test_a_geometry_s_own_texture_beats_the_scoped_one(legacy_gl):
    outer, own = _replace(IMG_RGB), _replace(IMG_RGBA, scale=(2.0, 2.0))
    got = _render(legacy_gl, _two_quads(own=own, outer=outer))
    left, right = _halves(got)
    s, t = _half_uv()
    ok = clear_of_edges(IMG_RGB, 2 * s, 2 * t)
    _close(left, sample(IMG_RGBA, 2 * s, 2 * t)[:, : N // 2, :3] * 255, tol=1, mask=ok[:, : N // 2])
    _close(right, sample(IMG_RGB, s, t)[:, N // 2 :, :3] * 255, tol=1, mask=ok[:, N // 2 :])


def test_a_disabled_texture_in_scope_turns_texturing_off(legacy_gl):
    got = _render(legacy_gl, _two_quads(left_texture=Texture("off", enabled=False), outer=_replace(IMG_RGB)))
    left, right = _halves(got)
    _close(left, np.broadcast_to(np.array([0.2, 0.4, 0.6]) * 255, left.shape), tol=1)
    s, t = _half_uv()
    ok = clear_of_edges(IMG_RGB, s, t)[:, N // 2 :]
    _close(right, sample(IMG_RGB, s, t)[:, N // 2 :, :3] * 255, tol=1, mask=ok)


def test_texgen_and_texturing_end_with_their_scope(legacy_gl):
    gen = _replace(IMG_RGB, texgen_s="object_linear", texgen_t="object_linear", rotation=40.0)
    got = _render(legacy_gl, _two_quads(left_texture=gen))
    _left, right = _halves(got)
    _close(right, np.broadcast_to(np.array([0.2, 0.4, 0.6]) * 255, right.shape), tol=1)


def test_no_texture_state_is_left_behind(legacy_gl):
    scene = _two_quads(left_texture=_replace(IMG_RGBA, rotation=10.0, texgen_s="eye_linear"),
                       own=_replace(IMG_RGB, offset=(0.5, 0.5)), outer=_replace(IMG_RGB, scale=(3, 3)))
    _render(legacy_gl, scene)
    assert GL.glGetIntegerv(GL.GL_TEXTURE_BINDING_2D) == 0
    assert not GL.glIsEnabled(GL.GL_TEXTURE_2D)
    assert not any(GL.glIsEnabled(g) for g in (GL.GL_TEXTURE_GEN_S, GL.GL_TEXTURE_GEN_T,
                                                GL.GL_TEXTURE_GEN_R, GL.GL_TEXTURE_GEN_Q))
    assert GL.glGetIntegerv(GL.GL_MATRIX_MODE) == GL.GL_MODELVIEW
    assert np.allclose(GL.glGetDoublev(GL.GL_TEXTURE_MATRIX), np.eye(4))
    assert GL.glGetIntegerv(GL.GL_TEXTURE_STACK_DEPTH) == 1
    assert not any(GL.glIsTexture(i) for i in range(1, 200)), "a GL texture was not deleted"


def test_the_parameters_environment_and_planes_the_reference_sets(legacy_gl):
    legacy_gl.make_current()
    tex = tc.image_texture(IMG_RGBA, "params", wrap_s="mirrored_repeat", wrap_t="clamp_to_border",
                           border_color=(0.1, 0.2, 0.3, 0.4), mag_filter="nearest",
                           min_filter="linear_mipmap_nearest", anisotropy=4.0, env_mode="combine",
                           env_color=(0.5, 0.6, 0.7, 0.8), combine_rgb="dot3_rgb", combine_alpha="subtract",
                           rgb_sources=("constant", "texture", "previous"),
                           rgb_operands=("one_minus_src_alpha", "src_color", "src_alpha"),
                           rgb_scale=2.0, alpha_scale=4.0, texgen_s="eye_linear", texgen_t="sphere_map",
                           texgen_r="object_linear", eye_plane_s=(1.0, 2.0, 3.0, 4.0),
                           object_plane_r=(0.5, 0.0, 0.25, 1.0))
    GL.glMatrixMode(GL.GL_MODELVIEW)
    mv = fm.translate(1.0, 2.0, 3.0) @ fm.scale(2.0, 2.0, 2.0)
    GL.glLoadMatrixd(np.ascontiguousarray(mv.T))
    GL.glPushAttrib(GL.GL_TEXTURE_BIT | GL.GL_ENABLE_BIT)
    name = _upload(tex)
    _environment(tex)
    _texgen(tex)
    try:
        p = GL.GL_TEXTURE_2D
        iv = lambda pname: int(GL.glGetTexParameteriv(p, pname))  # noqa: E731
        assert iv(GL.GL_TEXTURE_WRAP_S) == GL.GL_MIRRORED_REPEAT
        assert iv(GL.GL_TEXTURE_WRAP_T) == GL.GL_CLAMP_TO_BORDER
        assert iv(GL.GL_TEXTURE_MAG_FILTER) == GL.GL_NEAREST
        assert iv(GL.GL_TEXTURE_MIN_FILTER) == GL.GL_LINEAR_MIPMAP_NEAREST
        assert np.allclose(GL.glGetTexParameterfv(p, GL.GL_TEXTURE_BORDER_COLOR), (0.1, 0.2, 0.3, 0.4))
        assert float(GL.glGetTexParameterfv(p, 0x84FE)) == 4.0  # GL_TEXTURE_MAX_ANISOTROPY_EXT
        assert int(GL.glGetTexLevelParameteriv(p, 0, GL.GL_TEXTURE_INTERNAL_FORMAT)) == GL.GL_RGBA
        assert int(GL.glGetTexLevelParameteriv(p, 3, GL.GL_TEXTURE_WIDTH)) == 1  # 8, 4, 2, 1
        env = GL.GL_TEXTURE_ENV
        assert int(GL.glGetTexEnviv(env, GL.GL_TEXTURE_ENV_MODE)) == GL.GL_COMBINE
        assert int(GL.glGetTexEnviv(env, GL.GL_COMBINE_RGB)) == GL.GL_DOT3_RGB
        assert int(GL.glGetTexEnviv(env, GL.GL_COMBINE_ALPHA)) == GL.GL_SUBTRACT
        assert int(GL.glGetTexEnviv(env, GL.GL_SRC0_RGB)) == GL.GL_CONSTANT
        assert int(GL.glGetTexEnviv(env, GL.GL_SRC2_RGB)) == GL.GL_PREVIOUS
        assert int(GL.glGetTexEnviv(env, GL.GL_OPERAND0_RGB)) == GL.GL_ONE_MINUS_SRC_ALPHA
        assert float(GL.glGetTexEnvfv(env, GL.GL_RGB_SCALE)) == 2.0
        assert float(GL.glGetTexEnvfv(env, GL.GL_ALPHA_SCALE)) == 4.0
        assert np.allclose(GL.glGetTexEnvfv(env, GL.GL_TEXTURE_ENV_COLOR), (0.5, 0.6, 0.7, 0.8))
        assert int(GL.glGetTexGeniv(GL.GL_S, GL.GL_TEXTURE_GEN_MODE)) == GL.GL_EYE_LINEAR
        assert int(GL.glGetTexGeniv(GL.GL_T, GL.GL_TEXTURE_GEN_MODE)) == GL.GL_SPHERE_MAP
        assert int(GL.glGetTexGeniv(GL.GL_R, GL.GL_TEXTURE_GEN_MODE)) == GL.GL_OBJECT_LINEAR
        assert not GL.glIsEnabled(GL.GL_TEXTURE_GEN_Q)
        # the eye plane as GL keeps it: p M^-1, M the modelview when glTexGen was called
        want = np.array([1.0, 2.0, 3.0, 4.0]) @ fm.invert(mv)
        assert np.allclose(GL.glGetTexGendv(GL.GL_S, GL.GL_EYE_PLANE), want)
        assert np.allclose(GL.glGetTexGendv(GL.GL_R, GL.GL_OBJECT_PLANE), (0.5, 0.0, 0.25, 1.0))
    finally:
        GL.glPopAttrib()
        GL.glDeleteTextures([name])
        GL.glLoadIdentity()
    assert GL.glGetError() == GL.GL_NO_ERROR


def test_an_rgb_image_is_an_rgb_texture_and_unmipmapped_has_one_level(legacy_gl):
    legacy_gl.make_current()
    GL.glPushAttrib(GL.GL_TEXTURE_BIT)
    name = _upload(tc.image_texture(tc.rgb_image(16)[:2, :6], "odd", min_filter="linear"))
    try:
        level = lambda pname: int(GL.glGetTexLevelParameteriv(GL.GL_TEXTURE_2D, 0, pname))  # noqa: E731
        assert level(GL.GL_TEXTURE_INTERNAL_FORMAT) == GL.GL_RGB
        assert level(GL.GL_TEXTURE_WIDTH) == 6
        assert int(GL.glGetTexParameteriv(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAX_LEVEL)) == 0
    finally:
        GL.glPopAttrib()
        GL.glDeleteTextures([name])


def test_the_texture_stack_nests(legacy_gl):
    legacy_gl.make_current()
    stack = TextureStack()
    a, b = _replace(IMG_RGB, offset=(0.5, 0.0)), _replace(IMG_RGBA, rotation=90.0)
    stack.push(a)
    stack.push(b)
    assert np.allclose(np.asarray(GL.glGetDoublev(GL.GL_TEXTURE_MATRIX)).T, b.texture_matrix)
    stack.pop()
    assert np.allclose(np.asarray(GL.glGetDoublev(GL.GL_TEXTURE_MATRIX)).T, a.texture_matrix)
    assert GL.glIsEnabled(GL.GL_TEXTURE_2D)
    stack.pop()
    assert np.allclose(GL.glGetDoublev(GL.GL_TEXTURE_MATRIX), np.eye(4))
    assert not GL.glIsEnabled(GL.GL_TEXTURE_2D) and stack.depth == 0


# --- the comparison cases -------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(tc.CASES))
def test_every_comparison_case_draws_and_is_stable(legacy_gl, name):
    """Each case of texture_cases draws something, and with the view moved by about 1/200 of
    a pixel it still passes the comparison with itself.  Two float pipelines differ by far less
    than that (~1e-5 pixel), so a case that failed this would fail Frustum for the rounding of
    a coordinate on a texel edge, not for a wrong texture."""
    scene, view, proj = tc.CASES[name]()
    got = _render(legacy_gl, scene, view, proj)
    nudged = _render(legacy_gl, scene, fm.translate(5e-5, -3e-5, 0.0) @ view, proj)
    tc.compare(nudged[..., :3].astype(np.int16), got[..., :3].astype(np.int16))
    if name in tc.ALPHA_CASES:
        tc.compare(tc.framebuffer_alpha(legacy_gl), got[::-1, :, 3:].astype(np.int16))
