"""Small textured scenes, one per texture feature, for comparing Frustum with the reference.

Each case is a builder returning a fresh ``(scene, view, projection)``; ``CASES`` maps an id to
its builder (``params()`` gives the builders as ``pytest.param``\\ s with those ids).  A
comparison test is::

    @pytest.mark.parametrize("name", list(texture_cases.CASES))
    def test_texturing_matches_fixed_function(draw, draw_legacy, legacy_gl, name):
        scene, view, proj = texture_cases.CASES[name]()
        texture_cases.compare(draw(scene, view, proj), draw_legacy(scene, view, proj))
        if name in texture_cases.ALPHA_CASES:
            texture_cases.compare(texture_cases.framebuffer_alpha(draw.ctx),
                                  texture_cases.framebuffer_alpha(legacy_gl))

``compare`` is test_vs_fixed_function's (within 2/255 on >= 99.5% of pixels).  In the cases of
``ALPHA_CASES`` (the alpha combiners, the env modes of an RGBA image) what is tested is in the
alpha written (Frustum has no blending yet to show it in RGB), so their framebuffer alpha is
compared too; ``draw`` and ``draw_legacy`` keep RGB only.

Ids: ``wrap-*`` (every wrap mode, nearest and linear, and mixed s/t), ``mag-*`` (2 filters),
``min-*`` (6 filters, on a window-filling quad at exactly 3 texels a pixel, view and projection
identity) and ``min-*-ground`` (on a plane in perspective), ``aniso-*`` (a footprint 16 times
longer than wide; on llvmpipe 22.3 anisotropy 4 and 16 look the same) and ``aniso-*-ground``,
``mipmap-*`` (each ``mipmap_filter``, level 2 filling the window), ``env-MODE-rgb|rgba`` on a
lit sphere, ``combine-rgb-*`` (8 functions), ``combine-alpha-*`` (6), ``combine-src-*``
(sources, operands and scales), ``texgen-*`` (object linear with the course's figure 3.3 and
Example 7 planes, eye linear at the Texture node's place and for a geometry's own texture, sphere
map on a sphere, s only, a projective q), ``texmatrix-*`` (offset, rotate, scale, all three, raw
projective) and ``scope-*`` (nearest Texture wins, own beats scoped, a disabled inner texture;
each with a sibling after the inner scope and a quad outside every texture).

Images are small power-of-two PNGs made here (``image_texture``): the Texture holds their bytes
(``set_image(ref, data)``) under a made-up path, so a renderer must draw ``texture.resolve()``
and not read ``texture.image`` from disk.  Pixel arrays are bottom row first, as
``renderer.imaging`` holds them.
"""

from __future__ import annotations

import hashlib
import io

import numpy as np
import pytest

from renderer import math as fm
from renderer.geometry import MeshData
from renderer.scene import Geometry, Group, Light, Material, Scene, Texture, Transform
from renderer.scene.texture import COMBINE_ALPHA, COMBINE_RGB, ENV_MODES, MIN_FILTERS, TEXGEN_PRESETS

__all__ = ["CASES", "ALPHA_CASES", "params", "compare", "framebuffer_alpha", "image_texture",
           "quad_mesh", "rgb_image", "rgba_image", "coordinate_image"]


def compare(ours, ref, tol: int = 2, frac: float = 0.995) -> None:
    """test_vs_fixed_function's comparison: within ``tol``/255 on at least ``frac`` of pixels."""
    from test_vs_fixed_function import _compare

    _compare(ours, ref, tol=tol, frac=frac)


def framebuffer_alpha(ctx) -> np.ndarray:
    """The alpha of ``ctx``'s framebuffer as ``(h, w, 1)`` int16, like ``draw``'s RGB."""
    return ctx.read()[:, :, 3:].astype(np.int16)


# --- images and meshes ------------------------------------------------------------------------
def rgb_image(n: int = 8, seed: int = 1, block: int = 1, lo: int = 0, hi: int = 255) -> np.ndarray:
    """``n x n`` RGB texels, random colours (each channel ``lo..hi``) in ``block x block``
    squares (bottom row first)."""
    rng = np.random.default_rng(seed)
    cells = rng.integers(lo, hi + 1, size=(n // block, n // block, 3), dtype=np.uint8)
    return np.ascontiguousarray(cells.repeat(block, 0).repeat(block, 1))


def rgba_image(n: int = 8, seed: int = 2, block: int = 1) -> np.ndarray:
    """Like ``rgb_image`` with an alpha channel that runs through 0..255."""
    rgb = rgb_image(n, seed, block)
    a = np.linspace(0, 255, n * n).reshape(n, n)[::-1].T.astype(np.uint8)
    return np.ascontiguousarray(np.dstack([rgb, a]))


def coordinate_image(n: int = 256) -> np.ndarray:
    """Red = column, green = row, blue 0: with linear filtering and clamp_to_edge, a sample at
    (s, t) in [0.5/n, 1 - 0.5/n] has red ``s*n - 0.5`` and green ``t*n - 0.5`` (for n = 256)."""
    j, i = np.mgrid[0:n, 0:n]
    k = 256 // n
    return np.ascontiguousarray(np.dstack([i * k, j * k, np.zeros_like(i)]).astype(np.uint8))


def _png(pixels: np.ndarray) -> bytes:
    from PIL import Image as PILImage

    buf = io.BytesIO()
    PILImage.fromarray(np.ascontiguousarray(pixels[::-1])).save(buf, "PNG")  # files: top row first
    return buf.getvalue()


def image_texture(pixels: np.ndarray, name: str = "image", **fields) -> Texture:
    """A Texture showing ``pixels`` (uint8 ``(h, w, 3|4)``, bottom row first) with ``fields``."""
    data = _png(pixels)
    tag = hashlib.sha1(data).hexdigest()[:10]
    tex = Texture(name, **fields)
    tex.set_image(f"texture_cases/{name}-{tag}.png", data)
    assert np.array_equal(tex.resolve().pixels, pixels), "the PNG round trip changed the texels"
    return tex


def quad_mesh(size: float = 2.0, uv_lo=(0.0, 0.0), uv_hi=(1.0, 1.0), colors=None, uvs: bool = True,
              divisions: int = 1) -> MeshData:
    """A ``size`` square in the xy plane at z = 0 facing +z, ``divisions`` cells a side, with uvs
    running from ``uv_lo`` (bottom left) to ``uv_hi``; ``colors`` are the 4 corners' RGBA
    (bottom left, bottom right, top right, top left), interpolated."""
    k = divisions + 1
    f = np.linspace(0.0, 1.0, k)
    fy, fx = np.meshgrid(f, f, indexing="ij")
    pos = np.stack([(fx - 0.5) * size, (fy - 0.5) * size, np.zeros_like(fx)], -1).reshape(-1, 3)
    uv = np.stack([uv_lo[0] + fx * (uv_hi[0] - uv_lo[0]), uv_lo[1] + fy * (uv_hi[1] - uv_lo[1])],
                  -1).reshape(-1, 2)
    cells = [(r * k + c, r * k + c + 1, (r + 1) * k + c + 1, (r + 1) * k + c)
             for r in range(divisions) for c in range(divisions)]
    tris = [t for a, b, c, d in cells for t in ((a, b, c), (a, c, d))]
    col = None
    if colors is not None:
        c = np.asarray(colors, dtype=np.float64)
        fx1, fy1 = fx.reshape(-1, 1), fy.reshape(-1, 1)
        col = ((1 - fx1) * (1 - fy1) * c[0] + fx1 * (1 - fy1) * c[1] + fx1 * fy1 * c[2]
               + (1 - fx1) * fy1 * c[3])
    return MeshData(pos, tris, np.tile([0.0, 0.0, 1.0], (len(pos), 1)), uv if uvs else None, col,
                    name=f"quad({size:g})")


def _ground_mesh(size: float = 16.0, repeats: float = 4.0) -> MeshData:
    """A square in the xz plane facing +y, uvs 0..``repeats`` (the texture tiles with repeat)."""
    pos = np.array([(-1, 0, 1), (1, 0, 1), (1, 0, -1), (-1, 0, -1)], float) * size / 2
    uv = np.array([(0, 0), (1, 0), (1, 1), (0, 1)], float) * repeats
    nrm = np.tile([0.0, 1.0, 0.0], (4, 1))
    return MeshData(pos, [(0, 1, 2), (0, 2, 3)], nrm, uv, name="ground")


# --- scenes -----------------------------------------------------------------------------------
_FRONT = fm.look_at((0.0, 0.0, 3.2), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
_PERSPECTIVE = fm.perspective(45.0, 1.0, 1.0, 10.0)
_SKY = (0.15, 0.2, 0.25, 1.0)
_COLOURS = ((0.9, 0.2, 0.1, 1.0), (0.2, 0.9, 0.3, 0.6), (0.1, 0.3, 0.9, 0.2), (0.9, 0.9, 0.2, 0.9))


def _scene(lit: bool = False) -> tuple[Scene, Group]:
    root = Group("Root")
    scene = Scene(root)
    scene.settings.lighting = lit
    scene.settings.clear_color = _SKY
    return scene, root


def _quad_case(texture: Texture, tilt: float = 12.0, **quad) -> tuple:
    scene, root = _scene()
    tex = root.add_child(texture)
    t = tex.add_child(Transform(rotation=(0.0, 0.0, tilt)))
    t.add_child(Geometry(mesh=quad_mesh(**quad), color=(0.85, 0.7, 0.55, 0.8)))
    return scene, _FRONT, _PERSPECTIVE


def _fullscreen_case(texture: Texture, uv_lo, uv_hi) -> tuple:
    """A quad filling the window (view and projection identity): pixel (x, y) has uv
    ``uv_lo + (uv_hi - uv_lo) * ((x, y) + 0.5) / size``, so the minification is exact."""
    scene, root = _scene()
    root.add_child(texture).add_child(Geometry(mesh=quad_mesh(2.0, uv_lo, uv_hi), color=(1, 1, 1, 1)))
    return scene, np.eye(4), np.eye(4)


def _ground_case(texture: Texture) -> tuple:
    scene, root = _scene()
    root.add_child(texture).add_child(Geometry(mesh=_ground_mesh(), color=(1, 1, 1, 1)))
    view = fm.look_at((0.0, 1.2, 5.0), (0.0, 0.0, -2.0), (0.0, 1.0, 0.0))
    return scene, view, fm.perspective(50.0, 1.0, 0.5, 30.0)


def _lit_sphere_case(texture: Texture | None, own: Texture | None = None, slices: int = 48) -> tuple:
    scene, root = _scene(lit=True)
    root.add_child(Light("L", position=(1.0, 1.5, 2.0, 0.0), ambient=(0.1, 0.1, 0.1, 1.0)))
    mat = root.add_child(Material("m", ambient=(0.3, 0.3, 0.3, 1), diffuse=(0.8, 0.75, 0.7, 0.6),
                                  specular=(0.5, 0.5, 0.5, 1), shininess=20))
    parent = mat.add_child(texture) if texture is not None else mat
    t = parent.add_child(Transform(rotation=(25.0, -30.0, 0.0)))
    t.add_child(Geometry("sphere", params={"radius": 1.1, "slices": slices, "stacks": slices},
                         texture=own))
    return scene, _FRONT, _PERSPECTIVE


def _mag(**kw) -> Texture:
    return image_texture(rgb_image(8), "rgb8", min_filter="linear", **kw)


def _wrap_case(s: str, t: str, filt: str) -> tuple:
    tex = _mag(wrap_s=s, wrap_t=t, mag_filter=filt, border_color=(0.9, 0.1, 0.8, 1.0))
    return _quad_case(tex, uv_lo=(-1.0, -1.0), uv_hi=(2.0, 2.0))


def _combine(img: str = "rgba", **kw) -> Texture:
    pixels = rgba_image(8) if img == "rgba" else rgb_image(8)
    fields = dict(env_mode="combine", min_filter="linear", env_color=(0.3, 0.6, 0.9, 0.4))
    return image_texture(pixels, img + "8", **{**fields, **kw})


def _combine_case(texture: Texture) -> tuple:
    return _quad_case(texture, colors=_COLOURS, divisions=4)


def _texgen_sphere_case(texture: Texture, course: bool = True, spin: bool = True) -> tuple:
    scene, root = _scene(lit=True)
    root.add_child(Light("L", position=(0.5, 1.0, 2.0, 0.0)))
    tex = root.add_child(texture)
    t = tex.add_child(Transform(rotation=(20.0, 35.0, 0.0) if spin else (0.0, 0.0, 0.0),
                                translation=(0.2, 0.0, 0.0)))
    if course:
        t.add_child(Geometry("course_sphere", params={"radius": 1.1, "step": 5.0}))
    else:
        t.add_child(Geometry("sphere", params={"radius": 1.1, "slices": 64, "stacks": 64}))
    return scene, _FRONT, _PERSPECTIVE


def _planes(preset: str) -> dict:
    s, t = TEXGEN_PRESETS[preset]
    return dict(object_plane_s=s, object_plane_t=t)


def _texgen(mode: str = "object_linear", **kw) -> Texture:
    fields = dict(texgen_s=mode, texgen_t=mode, mag_filter="nearest", min_filter="nearest")
    return image_texture(rgb_image(8), "rgb8", **{**fields, **kw})


def _scope_case(kind: str) -> tuple:
    scene, root = _scene()
    outer = root.add_child(image_texture(rgb_image(8, seed=5), "outer", mag_filter="nearest",
                                         min_filter="nearest"))
    left = outer.add_child(Transform(translation=(-0.55, 0.0, 0.0)))
    right = outer.add_child(Transform(translation=(0.55, 0.0, 0.0)))
    mesh = quad_mesh(1.0)
    if kind == "nearest-wins":
        inner = left.add_child(image_texture(rgba_image(8), "inner", env_mode="replace",
                                             offset=(0.25, 0.0), min_filter="linear"))
        inner.add_child(Geometry(mesh=mesh))
    elif kind == "own-beats-scoped":
        own = image_texture(rgba_image(8), "own", env_mode="decal", rotation=30.0,
                            min_filter="linear")
        left.add_child(Geometry(mesh=mesh, texture=own, color=(0.3, 0.8, 0.4, 1)))
    elif kind == "disabled-inner":
        inner = left.add_child(Texture("off", enabled=False))
        inner.add_child(Geometry(mesh=mesh, color=(0.8, 0.4, 0.2, 1)))
    right.add_child(Geometry(mesh=mesh))  # after the inner scope: the outer texture again
    root.add_child(Transform(translation=(0.0, -1.1, 0.0))).add_child(
        Geometry(mesh=quad_mesh(0.8), color=(0.5, 0.6, 0.9, 1)))  # outside every texture
    return scene, _FRONT, _PERSPECTIVE


def _cases() -> dict:
    c: dict = {}
    wraps = ("repeat", "clamp", "clamp_to_edge", "clamp_to_border", "mirrored_repeat")
    for filt in ("nearest", "linear"):
        for w in wraps:
            c[f"wrap-{w}-{filt}"] = lambda w=w, f=filt: _wrap_case(w, w, f)
        c[f"wrap-repeat-border-{filt}"] = lambda f=filt: _wrap_case("repeat", "clamp_to_border", f)
        c[f"wrap-mirrored-edge-{filt}"] = lambda f=filt: _wrap_case("mirrored_repeat", "clamp_to_edge", f)
        c[f"wrap-clamp-repeat-{filt}"] = lambda f=filt: _wrap_case("clamp", "repeat", f)
    for filt in ("nearest", "linear"):
        c[f"mag-{filt}"] = lambda f=filt: _quad_case(_mag(mag_filter=f), tilt=20.0)
    # 3 texels a pixel on a 200-pixel window, pixel centres a quarter texel off texel centres
    # (and clear of texel edges at levels 0, 1 and 2): every filter gives its own picture.  The
    # texels keep to 96..160: linear filtering at 3 texels a pixel changes by 3 * contrast per
    # pixel moved, and the comparison must not fail for a rounding of the coordinates
    fine, lo = rgb_image(64, seed=3, lo=96, hi=160), 0.25 / 64
    for filt in MIN_FILTERS:
        c[f"min-{filt}"] = lambda f=filt: _fullscreen_case(
            image_texture(fine, "rgb64", min_filter=f), (lo, lo), (lo + 9.375, lo + 9.375))
    ground = rgb_image(64, seed=3, block=8)
    for filt in MIN_FILTERS:
        c[f"min-{filt}-ground"] = lambda f=filt: _ground_case(image_texture(ground, "rgb64g", min_filter=f))
    for filt in ("linear_mipmap_linear", "nearest_mipmap_nearest"):  # GL_CLAMP while minifying
        c[f"wrap-clamp-{filt}-ground"] = lambda f=filt: _ground_case(image_texture(
            ground, "rgb64g", min_filter=f, wrap_s="clamp", wrap_t="clamp", scale=(1.6, 1.6),
            offset=(-0.3, -0.3), border_color=(0.9, 0.1, 0.8, 1.0)))
    for a in (1.0, 4.0, 16.0):
        # 1.25 texels a pixel across, 20 up: the footprint is 16 times longer than wide
        c[f"aniso-{a:g}"] = lambda a=a: _fullscreen_case(image_texture(
            fine, "rgb64", min_filter="linear_mipmap_linear", anisotropy=a),
            (lo, lo), (lo + 3.90625, lo + 62.5))
        c[f"aniso-{a:g}-ground"] = lambda a=a: _ground_case(image_texture(
            ground, "rgb64g", min_filter="linear_mipmap_linear", anisotropy=a))
    for mf in ("box", "bilinear", "bicubic", "lanczos"):
        c[f"mipmap-{mf}"] = lambda mf=mf: _fullscreen_case(image_texture(  # level 2 everywhere
            fine, "rgb64", min_filter="linear_mipmap_nearest", mipmap_filter=mf),
            (lo, lo), (lo + 9.375, lo + 9.375))
    for w, h in ((100, 60), (64, 48), (48, 64)):  # not powers of two: resized as GLU does first
        rng = np.random.default_rng(w * h)
        npot = np.ascontiguousarray(rng.integers(0, 256, (h // 4, w // 4, 3), dtype=np.uint8)
                                    .repeat(4, 0).repeat(4, 1))
        c[f"mipmap-npot-{w}x{h}"] = lambda p=npot, w=w, h=h: _fullscreen_case(image_texture(
            p, f"npot{w}x{h}", min_filter="linear_mipmap_linear"), (0.0, 0.0), (2.0, 2.0))
    for img, pixels in (("rgb", rgb_image(16, seed=6, block=2)), ("rgba", rgba_image(16, seed=7, block=2))):
        for mode in ENV_MODES:
            c[f"env-{mode}-{img}"] = lambda m=mode, p=pixels, i=img: _lit_sphere_case(image_texture(
                p, i + "16", env_mode=m, env_color=(0.2, 0.5, 0.9, 0.4), min_filter="linear"))
    sources = dict(rgb_sources=("texture", "primary_color", "constant"),
                   rgb_operands=("src_color", "src_color", "src_alpha"))
    for fn in COMBINE_RGB:
        c[f"combine-rgb-{fn}"] = lambda fn=fn: _combine_case(_combine(combine_rgb=fn, **sources))
    alpha_sources = dict(combine_rgb="replace", rgb_sources=("texture", "previous", "constant"),
                         alpha_sources=("texture", "primary_color", "constant"),
                         alpha_operands=("src_alpha", "src_alpha", "src_alpha"))
    for fn in COMBINE_ALPHA:
        c[f"combine-alpha-{fn}"] = lambda fn=fn: _combine_case(_combine(combine_alpha=fn, **alpha_sources))
    combos = {
        "inverted-operands": dict(combine_rgb="interpolate",
                                  rgb_sources=("constant", "texture", "primary_color"),
                                  rgb_operands=("one_minus_src_color", "src_alpha", "one_minus_src_alpha")),
        "previous-alpha": dict(combine_rgb="modulate", rgb_sources=("previous", "texture", "texture"),
                               rgb_operands=("src_alpha", "one_minus_src_color", "src_color")),
        "texture-alpha-blend": dict(combine_rgb="interpolate",
                                    rgb_sources=("texture", "primary_color", "texture"),
                                    rgb_operands=("src_color", "src_color", "src_alpha")),
        "dot3-constant": dict(combine_rgb="dot3_rgb", rgb_sources=("texture", "constant", "previous"),
                              rgb_operands=("src_color", "src_color", "src_color")),
        "rgb-scale-2": dict(combine_rgb="modulate", rgb_scale=2.0, **sources),
        # scale 4 of a quarter-bright constant: the texture's contrast, not four times it
        "rgb-scale-4": dict(combine_rgb="modulate", rgb_scale=4.0, env_color=(0.25, 0.2, 0.15, 1.0),
                            rgb_sources=("texture", "constant", "previous")),
        "rgb-scale-2-add-signed": dict(combine_rgb="add_signed", rgb_scale=2.0, **sources),
        "rgb-texture-of-rgb-image": dict(combine_rgb="subtract", img="rgb",
                                         rgb_sources=("primary_color", "texture", "constant"),
                                         rgb_operands=("src_color", "src_alpha", "src_color")),
        "alpha-scale-2": dict(combine_alpha="modulate", alpha_scale=2.0, **alpha_sources),
        "alpha-operands": dict(combine_alpha="interpolate", combine_rgb="replace",
                               alpha_sources=("constant", "texture", "primary_color"),
                               alpha_operands=("one_minus_src_alpha", "src_alpha", "one_minus_src_alpha")),
    }
    for name, kw in combos.items():
        c[f"combine-src-{name}"] = lambda kw=kw: _combine_case(_combine(**kw))
    for preset in TEXGEN_PRESETS:
        slug = preset.lower().replace(" ", "").replace("(", "-").replace(")", "").replace(".", "")
        c[f"texgen-object-{slug}"] = lambda p=preset: _texgen_sphere_case(_texgen(**_planes(p)))
    eye = dict(eye_plane_s=(0.25, 0.0, 0.1, 0.5), eye_plane_t=(0.0, 0.25, 0.1, 0.5))
    c["texgen-eye-linear"] = lambda: _texgen_sphere_case(_texgen("eye_linear", **eye))
    c["texgen-eye-linear-own"] = lambda: _lit_sphere_case(None, own=_texgen("eye_linear", **eye))
    c["texgen-sphere-map"] = lambda: _texgen_sphere_case(image_texture(
        rgb_image(16, seed=8, block=2), "rgb16", texgen_s="sphere_map", texgen_t="sphere_map",
        min_filter="linear"), course=False)
    c["texgen-s-only"] = lambda: _texgen_sphere_case(_texgen(
        "object_linear", texgen_t="off", object_plane_s=(0.3, 0.1, 0.0, 0.5)))
    c["texgen-q-projective"] = lambda: _texgen_sphere_case(_texgen(
        texgen_q="object_linear", object_plane_q=(0.2, 0.0, 0.0, 1.0), **_planes("Figure 3.3 (a)")))
    coords = coordinate_image(64)
    tm = dict(wrap_s="repeat", wrap_t="mirrored_repeat", min_filter="linear")
    c["texmatrix-offset"] = lambda: _quad_case(image_texture(coords, "coords", offset=(0.3, -0.2), **tm))
    c["texmatrix-rotate"] = lambda: _quad_case(image_texture(coords, "coords", rotation=35.0, **tm))
    c["texmatrix-scale"] = lambda: _quad_case(image_texture(coords, "coords", scale=(2.0, 0.5), **tm))
    c["texmatrix-components"] = lambda: _quad_case(image_texture(
        coords, "coords", offset=(0.1, 0.2), rotation=-20.0, scale=(1.5, 2.5), **tm))
    raw = (1.0, 0.3, 0.0, 0.1, -0.2, 1.2, 0.0, 0.05, 0.0, 0.0, 1.0, 0.0, 0.4, 0.0, 0.0, 1.0)
    c["texmatrix-raw"] = lambda: _quad_case(image_texture(coords, "coords", matrix_mode="matrix",
                                                          matrix=raw, **tm), divisions=4)
    for kind in ("nearest-wins", "own-beats-scoped", "disabled-inner"):
        c[f"scope-{kind}"] = lambda k=kind: _scope_case(k)
    return c


CASES = _cases()
# the cases whose alpha is the point: the alpha combiners, and each env mode of an RGBA image
ALPHA_CASES = frozenset(k for k in CASES if k.startswith(("combine-alpha-", "combine-src-alpha-"))
                        or (k.startswith("env-") and k.endswith("-rgba")))


def params() -> list:
    """Every case as a ``pytest.param`` of its builder, with its id."""
    return [pytest.param(build, id=name) for name, build in CASES.items()]
