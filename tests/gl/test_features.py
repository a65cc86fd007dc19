"""The renderer made of features: uniform-only edits rebuild nothing, feature edits rebuild the
list but keep the GPU buffers, textures are cached objects, and mip levels are picked as
OpenGL's lambda says."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.gl.features import FEATURES, BuildContext, program_key
from renderer.gl.program import compose
from renderer.scene import Geometry, Group, Light, Material, RenderState, Scene, Texture, Transform


def _scene(texture=None, **state):
    root = Group("root")
    root.add_child(Light("sun", position=(0.3, 0.5, 1.0, 0.0)))
    rs = root.add_child(RenderState("state", **state))
    mat = rs.add_child(Material("m", diffuse=(0.8, 0.8, 0.8, 1.0)))
    parent = mat
    if texture is not None:
        parent = mat.add_child(texture)
    for x in (-1.2, 1.2):
        t = parent.add_child(Transform(fm.translate(x, 0.0, 0.0)))
        t.add_child(Geometry("cube", "cube"))
    return Scene(root), rs, mat


VIEW = fm.look_at((0.0, 1.5, 5.0), (0, 0, 0), (0, 1, 0))
PROJ = fm.perspective(45.0, 1.0, 1.0, 20.0)


def _uploads(renderer):
    return sum(ib.uploads for ib in renderer.gpu.instances.values())


@pytest.mark.parametrize("edit", [
    lambda s, rs, m, t: setattr(m, "diffuse", (0.9, 0.1, 0.1, 1.0)),
    lambda s, rs, m, t: setattr(m, "shininess", 90.0),
    lambda s, rs, m, t: setattr(rs, "global_ambient", (0.8, 0.2, 0.2, 1.0)),
    lambda s, rs, m, t: setattr(next(n for n in s.nodes if n.kind == "light"), "diffuse", (0.2, 1, 0.2, 1)),
    lambda s, rs, m, t: setattr(t, "offset", (0.25, 0.125)),
    lambda s, rs, m, t: setattr(t, "scale", (3.0, 2.0)),
    lambda s, rs, m, t: setattr(t, "wrap_s", "clamp_to_edge") or setattr(t, "scale", (3.0, 3.0)),
    lambda s, rs, m, t: setattr(t, "mag_filter", "nearest") or setattr(t, "scale", (0.1, 0.1)),
    lambda s, rs, m, t: setattr(t, "image", "builtin:checkerboard") or t.set_fields(rotation=45.0),
], ids=["diffuse", "shininess", "global ambient", "light colour", "tex offset", "tex scale",
        "wrap", "mag filter", "image"])
def test_uniform_only_edits_change_pixels_but_rebuild_and_upload_nothing(draw, renderer, edit):
    tex = Texture("t", scale=(2.0, 2.0))
    scene, rs, mat = _scene(tex)
    before = draw(scene, VIEW, PROJ)
    draw(scene, VIEW, PROJ)
    version, uploads = scene.state_version, _uploads(renderer)
    edit(scene, rs, mat, tex)
    after = draw(scene, VIEW, PROJ)
    assert scene.state_version == version
    assert not draw.stats.rebuilt and draw.stats.uploaded_instances == 0
    assert _uploads(renderer) == uploads
    assert (np.abs(after - before).max(axis=2) > 8).mean() > 0.005


def test_fog_density_is_uniform_only(draw):
    scene, rs, _ = _scene(fog_mode="exp", fog_density=0.05, fog_color=(1, 1, 1, 1))
    a = draw(scene, VIEW, PROJ)
    rs.fog_density = 0.4
    b = draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt and (np.abs(a - b).max(axis=2) > 8).mean() > 0.01


def test_feature_edits_rebuild_the_list_but_keep_buffers_and_vertex_arrays(draw, renderer):
    tex = Texture("t")
    scene, rs, mat = _scene(tex)
    draw(scene, VIEW, PROJ)
    vaos = {k: v.vao for k, v in renderer.gpu.vaos.items()}
    buffers = {k: v.vbo for k, v in renderer.gpu.instances.items()}
    uploads = _uploads(renderer)
    tex.env_mode = "decal"  # a feature switch: a new program
    draw(scene, VIEW, PROJ)
    assert draw.stats.rebuilt and draw.stats.uploaded_instances == 0
    tex.env_mode = "modulate"
    draw(scene, VIEW, PROJ)
    assert {k: v.vao for k, v in renderer.gpu.vaos.items() if k in vaos} == vaos
    assert {k: v.vbo for k, v in renderer.gpu.instances.items()} == buffers
    assert _uploads(renderer) == uploads  # the same groups came back: nothing re-uploaded


def test_a_new_image_uploads_the_texture_not_the_instances(draw, renderer, tmp_path):
    from PIL import Image

    paths = []
    for i, mode in enumerate(("RGB", "RGB", "RGBA")):
        p = tmp_path / f"i{i}.png"
        Image.new(mode, (16, 16), ((255, 0, 0), (0, 0, 255), (0, 255, 0, 128))[i]).save(p)
        paths.append(str(p))
    tex = Texture("t", image=paths[0], env_mode="replace")
    scene, _, _ = _scene(tex)
    red = draw(scene, VIEW, PROJ)
    obj = renderer.gpu.textures[tex.id]
    n, uploads = obj.uploads, _uploads(renderer)
    tex.image = paths[1]
    blue = draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt and obj.uploads == n + 1 and _uploads(renderer) == uploads
    assert (red[..., 0] > 200).sum() > 500 and (blue[..., 2] > 200).sum() == (red[..., 0] > 200).sum()
    tex.image = paths[2]  # RGBA: another program (replace takes the texture's alpha)
    draw(scene, VIEW, PROJ)
    assert draw.stats.rebuilt and _uploads(renderer) == uploads


def test_two_scenes_sharing_a_mesh_draw_their_own_instances(draw):
    """A group's buffers are keyed by scene too: the same cube mesh with the same (default)
    material in two scenes must not share an instance buffer (each drew the other's matrices)."""
    def one(x):
        root = Group("root")
        root.add_child(Transform(fm.translate(x, 0, 0))).add_child(Geometry("cube"))
        s = Scene(root)
        s.settings.lighting = False
        return s

    left, right = one(-1.5), one(1.5)
    a, b = draw(left, VIEW, PROJ), draw(right, VIEW, PROJ)
    assert np.array_equal(draw(left, VIEW, PROJ), a) and np.array_equal(draw(right, VIEW, PROJ), b)
    cols_a = np.nonzero(a.sum(axis=(0, 2)))[0]
    cols_b = np.nonzero(b.sum(axis=(0, 2)))[0]
    assert cols_a.max() < 100 < cols_b.min()


def test_program_key_is_the_features_keys_and_the_skeleton_gets_their_chunks():
    tex = Texture("t", texgen_s="sphere_map", texgen_t="sphere_map")
    state = {**RenderState.defaults().overrides(), "fog_mode": "linear", "alpha_test": "greater"}
    g = Geometry("color_cube")
    ctx = BuildContext(state, g.mesh, (Light(),), None, tex, {})
    key = program_key(ctx)
    assert [n for n, _ in key.parts] == [f.name for f in FEATURES if f.name != "points"]  # (filled)
    assert key.fog == "linear" and key.part("texture").texgen[:2] == ("sphere_map", "sphere_map")
    assert set(key.layout) == {"normal", "color"}  # sphere map and lighting read normals; no uv
    vert = compose("scene.vert", key.chunks())
    frag = compose("scene.frag", key.chunks())
    assert "GL_SPHERE_MAP" in vert and "light_model" in vert
    assert not any(line.strip().startswith("#pragma frustum") for line in (vert + frag).splitlines())
    assert "GL_MODULATE" in frag and "u_fog" in frag and "u_alpha_ref" in frag
    off = {**state, "fog_mode": "off", "lighting": False, "alpha_test": "always"}
    plain = program_key(BuildContext(off, g.mesh, (), None, None, {}))
    assert [n for n, _ in plain.parts] == ["core", "vertex_color"]
    assert "light_model" not in compose("scene.vert", plain.chunks())


def test_a_bad_texture_debug_view_is_a_clear_error(draw, renderer):
    scene, _, _ = _scene(Texture("t"))
    with pytest.raises(ValueError, match="texture_debug"):
        renderer.render(scene, VIEW, PROJ, overrides={"texture_debug": "mips"})


# the mip level OpenGL picks: lambda = log2(texels per pixel) ---------------------------------
def _white(tmp_path, size=256):
    from PIL import Image

    p = tmp_path / "white.png"
    Image.new("RGB", (size, size), (255, 255, 255)).save(p)
    return str(p)


def _tinted(draw, scene, view, proj, size=128):
    draw.ctx.make_current()
    if (draw.ctx.width, draw.ctx.height) != (size, size):
        draw.ctx.resize(size, size)
    stats = draw.r.render(scene, view, proj, overrides={"texture_debug": "levels"})
    assert stats.gl_errors == []
    return draw.ctx.read()[:, :, :3].astype(np.int16)


@pytest.mark.parametrize("pixels,level", [(128, 1), (64, 2), (32, 3), (16, 4), (8, 5)])
def test_the_sampled_mip_level_is_openGL_lambda(draw, renderer, tmp_path, pixels, level):
    """A 256-texel image across ``pixels`` pixels: lambda = log2(256 / pixels), and
    GL_NEAREST_MIPMAP_NEAREST samples level round(lambda); the level-tint view shows its colour."""
    from renderer.gl.textures import tint_colors

    root = Group("root")
    tex = root.add_child(Texture("t", image=_white(tmp_path), min_filter="nearest_mipmap_nearest",
                                 mag_filter="nearest", env_mode="replace"))
    half = pixels / 128  # NDC half-width of a quad ``pixels`` wide in a 128-pixel viewport
    tex.add_child(Transform(fm.scale(half / 5, half / 5, 1.0) @ fm.rotate(90, 1, 0, 0))).add_child(
        Geometry("plane", "quad"))
    scene = Scene(root)
    scene.settings.lighting = False
    img = _tinted(draw, scene, np.eye(4), np.eye(4))
    obj = renderer.gpu.textures[tex.id]
    assert (obj.width, obj.levels) == (256, 9)
    expect = tint_colors(obj.levels)[level]
    assert np.abs(img[64, 64] - expect).max() <= 1, (img[64, 64], expect)


def test_a_receding_plane_samples_deeper_levels_further_away(draw, renderer, tmp_path):
    root = Group("root")
    tex = root.add_child(Texture("t", image=_white(tmp_path), min_filter="nearest_mipmap_nearest",
                                 env_mode="replace", scale=(8.0, 8.0)))
    tex.add_child(Geometry("plane", "floor"))
    scene = Scene(root)
    scene.settings.lighting = False
    view = fm.look_at((0, 1.0, 5.0), (0, 0.6, -5.0), (0, 1, 0))
    img = _tinted(draw, scene, view, fm.perspective(60, 1, 0.5, 50))
    from renderer.gl.textures import tint_colors

    colors = tint_colors(renderer.gpu.textures[tex.id].levels).astype(np.int16)

    def level(px):
        d = np.abs(colors - px).max(axis=1)
        return int(d.argmin()) if d.min() <= 1 else None

    column = [level(img[r, 64]) for r in range(127, -1, -1)]  # bottom (near) to top (far)
    drawn = [c for c in column if c is not None]
    assert len(drawn) > 40 and len(set(drawn)) >= 3
    assert drawn == sorted(drawn)  # never a shallower level further up the floor


def test_an_image_larger_than_the_texture_limit_is_scaled_down_with_a_warning(draw, renderer, tmp_path):
    tex = Texture("big", image=_white(tmp_path, 256))
    scene, _, _ = _scene(tex)
    old = renderer.gpu._max_texture_size
    renderer.gpu._max_texture_size = 64  # as a driver with GL_MAX_TEXTURE_SIZE 64 would say
    try:
        draw(scene, VIEW, PROJ)
        warnings = draw.stats.warnings
        obj = renderer.gpu.textures[tex.id]
        assert (obj.width, obj.height) == (64, 64)
        assert len(warnings) == 1 and "'big'" in warnings[0] and "64" in warnings[0]
        draw(scene, VIEW, PROJ)
        assert draw.stats.warnings == []  # said once, not every frame
    finally:
        renderer.gpu._max_texture_size = old


def test_a_raw_texture_matrix_turning_projective_rebuilds_and_matches_opengl(draw, draw_legacy):
    """The raw matrix is uniform-only, but a last row other than (0, 0, 0, 1) makes q differ
    from 1: the program must divide by q, so that edit rebuilds the list."""
    import texture_cases

    tex = Texture("t", matrix_mode="matrix", min_filter="linear", env_mode="replace")
    scene, _, _ = _scene(tex)
    draw(scene, VIEW, PROJ)
    m = np.eye(4)
    m[3] = (0.4, 0.3, 0.0, 1.0)
    tex.matrix = tuple(m.reshape(-1))
    ours = draw(scene, VIEW, PROJ)
    assert draw.stats.rebuilt and draw.stats.uploaded_instances == 0
    texture_cases.compare(ours, draw_legacy(scene, VIEW, PROJ))
    tex.matrix = tuple(np.eye(4).reshape(-1))
    texture_cases.compare(draw(scene, VIEW, PROJ), draw_legacy(scene, VIEW, PROJ))


def test_switching_a_wrap_mode_to_gl_clamp_rebuilds_and_matches_opengl(draw, draw_legacy):
    """Wrap modes are sampler state (uniform-only), except GL_CLAMP, which the shader clamps."""
    import texture_cases

    tex = Texture("t", min_filter="linear", scale=(2.0, 2.0), offset=(-0.5, -0.5),
                  border_color=(0.9, 0.1, 0.8, 1.0))
    scene, _, _ = _scene(tex)
    draw(scene, VIEW, PROJ)
    tex.wrap_s = "clamp_to_edge"
    draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt
    tex.set_fields(wrap_s="clamp", wrap_t="clamp")
    ours = draw(scene, VIEW, PROJ)
    assert draw.stats.rebuilt and draw.stats.uploaded_instances == 0
    texture_cases.compare(ours, draw_legacy(scene, VIEW, PROJ))


def test_forty_textures_each_draw_their_own_image(draw, renderer, tmp_path):
    """40 cubes with 40 solid-colour images (more than texture units) each show their own."""
    from PIL import Image

    root = Group("root")
    colors = []
    for i in range(40):
        c = (40 + 5 * i, 255 - 5 * i, (97 * i) % 256)
        p = tmp_path / f"c{i}.png"
        Image.new("RGB", (4, 4), c).save(p)
        colors.append(c)
        x, y = i % 8, i // 8
        t = root.add_child(Transform(fm.translate(-3.5 + x, -2.0 + y, 0.0) @ fm.scale(0.4, 0.4, 0.4)))
        t.add_child(Texture(f"t{i}", image=str(p), env_mode="replace", min_filter="nearest")).add_child(
            Geometry("cube"))
    scene = Scene(root)
    scene.settings.lighting = False
    proj = fm.ortho(-4.0, 4.0, -4.0, 4.0, -10.0, 10.0)
    for _ in range(2):  # the second frame starts from the bindings the first one left
        img = draw(scene, np.eye(4), proj)
        for i, c in enumerate(colors):
            x, y = i % 8, i // 8
            col, row = int((x - 3.5 + 4) / 8 * 200), int((4 - (y - 2.0)) / 8 * 200)
            assert np.abs(img[row, col] - c).max() <= 1, (i, img[row, col], c)
