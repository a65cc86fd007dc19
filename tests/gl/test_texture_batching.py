"""Textures alike but for their pixels are drawn as one texture array in one draw call
(``renderer.gl.features.texture``: ``signature``, ``TextureKey.array``), with exactly the pixels
of one texture object and one draw per texture; edits that make them unlike split the batch."""

import numpy as np
import pytest

import renderer.gl.renderlist as renderlist
from renderer import math as fm
from renderer.gl.renderlist import build_render_list
from renderer.scene import Geometry, Group, Light, Material, Scene, Texture, Transform

VIEW = fm.look_at((0.0, 2.0, 6.0), (0, 0, 0), (0, 1, 0))
PROJ = fm.perspective(50.0, 1.0, 1.0, 30.0)
N = 5


_HUES = ((250, 40, 40), (40, 230, 60), (60, 80, 250), (240, 230, 40), (40, 230, 230),
         (230, 60, 230), (250, 150, 40))


def _images(tmp_path, n=N, size=16, mode="RGB", tag="i"):
    """``n`` different checker images of ``size`` x ``size`` (``mode`` RGB or RGBA)."""
    from PIL import Image

    paths = []
    y, x = np.mgrid[0:size, 0:size]
    for i in range(n):
        on = ((x // (1 + i % 4) + y // 2) % 2).astype(bool)
        px = np.zeros((size, size, len(mode)), np.uint8)
        px[on] = (_HUES[i % len(_HUES)] + (200,))[:len(mode)]
        px[~on] = (30 + 15 * i, 40, 60, 90)[:len(mode)]
        p = tmp_path / f"{tag}{i}.png"
        Image.fromarray(px, mode).save(p)
        paths.append(str(p))
    return paths


def _scene(paths, **fields):
    """A lit row of cubes, cube i under Texture i (``fields`` for every texture)."""
    root = Group("root")
    root.add_child(Light("sun", position=(0.3, 0.6, 1.0, 0.0)))
    mat = root.add_child(Material("m", diffuse=(0.9, 0.9, 0.9, 1.0)))
    textures = []
    for i, p in enumerate(paths):
        t = mat.add_child(Texture(f"t{i}", image=p, **fields))
        x = (i - (len(paths) - 1) / 2) * 1.15
        tr = t.add_child(Transform(fm.translate(x, 0.0, 0.0) @ fm.rotate(30.0, 1.0, 1.0, 0.0)
                                   @ fm.scale(0.45, 0.45, 0.45)))
        tr.add_child(Geometry("cube", "cube"))
        textures.append(t)
    return Scene(root), textures


def _array(renderer, textures):
    """The texture array whose layers are ``textures`` (None when there is none)."""
    ids = tuple(t.id for t in textures)
    found = [a for (layers, _shape), a in renderer.gpu.arrays.items() if layers == ids]
    assert len(found) <= 1
    return found[0] if found else None


VARIANTS = {
    "modulate": {},
    "trilinear": {"min_filter": "linear_mipmap_linear", "scale": (3.0, 3.0)},
    "nearest": {"mag_filter": "nearest", "min_filter": "nearest"},
    "GL_CLAMP": {"wrap_s": "clamp", "wrap_t": "clamp", "border_color": (1.0, 0.0, 1.0, 1.0),
                 "scale": (1.6, 1.6), "offset": (-0.3, -0.3)},
    "blend": {"env_mode": "blend", "env_color": (0.1, 0.9, 0.2, 1.0)},
    "combine": {"env_mode": "combine", "combine_rgb": "interpolate",
                "rgb_sources": ("texture", "primary_color", "constant"),
                "env_color": (0.3, 0.3, 0.7, 0.5)},
    "object linear": {"texgen_s": "object_linear", "texgen_t": "object_linear",
                      "object_plane_s": (0.5, 0.25, 0.0, 0.0), "rotation": 20.0},
    "animated": {"scroll": (0.5, 0.0), "spin": 30.0},
}


@pytest.mark.parametrize("rgba", [False, True], ids=["rgb", "rgba"])
@pytest.mark.parametrize("variant", list(VARIANTS))
def test_a_batch_draws_in_one_call_exactly_what_one_texture_per_draw_draws(
        draw, renderer, tmp_path, monkeypatch, variant, rgba):
    paths = _images(tmp_path, mode="RGBA" if rgba else "RGB")
    scene, _ = _scene(paths, **VARIANTS[variant])
    batched = draw(scene, VIEW, PROJ)
    assert draw.stats.draw_calls == 1 and draw.stats.groups == 1
    assert len(renderer.gpu.arrays) >= 1
    monkeypatch.setattr(renderlist, "MAX_LAYERS", 1)  # no batching: one texture object each
    scene2, _ = _scene(paths, **VARIANTS[variant])
    single = draw(scene2, VIEW, PROJ)
    assert draw.stats.draw_calls == N
    assert (np.abs(single - batched).max(axis=2) > 8).mean() == 0.0  # the same picture
    assert np.abs(single - batched).max() <= 1
    # and each cube shows its own image: not one image drawn five times
    means = [batched[80:120, 40 * c + 5:40 * c + 35].reshape(-1, 3).mean(axis=0) for c in range(N)]
    assert min(np.abs(a - b).max() for i, a in enumerate(means) for b in means[:i]) > 6


def test_the_render_list_merges_only_groups_that_differ_in_their_pixels(tmp_path):
    paths = _images(tmp_path)
    scene, textures = _scene(paths)
    rl = build_render_list(scene)
    (g,) = rl.groups
    assert g.program.part("texture").array and g.textures == tuple(textures)
    assert g.layers == [0, 1, 2, 3, 4] and len(g.instances) == N
    textures[1].env_mode = "decal"  # a feature field: another program
    textures[3].wrap_s = "mirrored_repeat"  # uniform-only, but no longer alike
    rl = build_render_list(scene)
    arrays = [g for g in rl.groups if g.textures]
    assert len(rl.groups) == 3 and len(arrays) == 1
    assert arrays[0].textures == (textures[0], textures[2], textures[4])
    small = _images(tmp_path, 1, size=8, tag="small")[0]
    textures[2].image = small  # another size: not alike either
    assert len(build_render_list(scene).groups) == 4


def test_batches_are_split_at_the_layer_limit(draw, renderer, tmp_path, monkeypatch):
    paths = _images(tmp_path, 7)
    monkeypatch.setattr(renderlist, "MAX_LAYERS", 3)
    scene, _ = _scene(paths)
    img = draw(scene, VIEW, PROJ)
    assert draw.stats.draw_calls == 3  # 3 + 3 + 1
    monkeypatch.setattr(renderlist, "MAX_LAYERS", 1)
    scene2, _ = _scene(paths)
    assert np.abs(draw(scene2, VIEW, PROJ) - img).max() <= 1


def test_batches_of_large_images_are_split_by_size(tmp_path, monkeypatch):
    """No texture array holds more than ARRAY_BYTES of level 0 (16 x 16 RGB is 768 bytes)."""
    monkeypatch.setattr(renderlist, "ARRAY_BYTES", 2 * 768)
    scene, _ = _scene(_images(tmp_path))
    assert sorted(len(g.textures) for g in build_render_list(scene).groups) == [0, 2, 2]


def test_a_new_image_of_the_same_size_uploads_one_layer_and_no_instance(draw, renderer, tmp_path):
    paths = _images(tmp_path)
    scene, textures = _scene(paths, env_mode="replace")
    draw(scene, VIEW, PROJ)
    before = draw(scene, VIEW, PROJ)
    arr = _array(renderer, textures)
    layers = arr.uploads
    textures[2].image = _images(tmp_path, 1, tag="other")[0]
    after = draw(scene, VIEW, PROJ)
    assert not draw.stats.rebuilt and draw.stats.uploaded_instances == 0
    assert arr.uploads == layers + 1 and draw.stats.draw_calls == 1
    changed = np.flatnonzero((np.abs(after - before).max(axis=2) > 8).any(axis=0))
    assert changed.size and 70 < changed.min() and changed.max() < 130  # only the middle cube


@pytest.mark.parametrize("edit", [
    lambda t, tmp: setattr(t, "image", _images(tmp, 1, size=32, tag="big")[0]),
    lambda t, tmp: setattr(t, "env_color", (1.0, 0.0, 0.0, 1.0)) or setattr(t, "env_mode", "blend"),
    lambda t, tmp: setattr(t, "wrap_s", "clamp_to_border") or t.set_fields(
        border_color=(1.0, 0.0, 1.0, 1.0), scale=(2.0, 2.0)),
    lambda t, tmp: setattr(t, "offset", (0.5, 0.25)),
], ids=["image of another size", "env mode and colour", "wrap and border", "offset"])
def test_an_edit_that_makes_one_texture_unlike_splits_the_batch(draw, renderer, tmp_path, monkeypatch, edit):
    paths = _images(tmp_path)
    scene, textures = _scene(paths)
    draw(scene, VIEW, PROJ)
    edit(textures[1], tmp_path)
    img = draw(scene, VIEW, PROJ)
    assert draw.stats.rebuilt and draw.stats.draw_calls == 2
    monkeypatch.setattr(renderlist, "MAX_LAYERS", 1)
    scene2, textures2 = _scene(paths)
    edit(textures2[1], tmp_path)
    assert np.abs(draw(scene2, VIEW, PROJ) - img).max() <= 1


def test_eye_linear_textures_are_not_batched(draw, tmp_path):
    """Each Texture's eye planes are given where the node sits: they are not alike."""
    scene, _ = _scene(_images(tmp_path), texgen_s="eye_linear", texgen_t="eye_linear")
    draw(scene, VIEW, PROJ)
    assert draw.stats.draw_calls == N


def test_selecting_an_instance_of_a_batch_keeps_every_instance_its_texture(draw, renderer, tmp_path):
    scene, _ = _scene(_images(tmp_path))
    plain = draw(scene, VIEW, PROJ)
    cubes = [i for i, n in enumerate(scene.cache.nodes) if n.kind == "geometry"]
    renderer.render(scene, VIEW, PROJ, selected=np.array([cubes[3]]))
    draw.ctx.make_current()
    marked = draw.ctx.read()[:, :, :3].astype(np.int16)
    assert renderer.stats.draw_calls == 2  # the selected instance first, then the others
    assert np.abs(marked - plain).max() <= 1


def test_removed_batches_free_their_texture_arrays(draw, renderer, tmp_path):
    scene, textures = _scene(_images(tmp_path))
    draw(scene, VIEW, PROJ)
    ids = [_array(renderer, textures).id]
    for t in textures:
        t.parents[0].remove_child(t)
    draw(scene, VIEW, PROJ)
    assert _array(renderer, textures) is None

    from OpenGL import GL

    assert not any(GL.glIsTexture(i) for i in ids)


@pytest.mark.parametrize("edit", [
    lambda ts, tmp: [t.set_fields(image=p)
                     for t, p in zip(ts, _images(tmp, size=32, tag="big"), strict=True)],
    lambda ts, tmp: [setattr(t, "min_filter", "linear_mipmap_linear") for t in ts],
    lambda ts, tmp: [t.set_fields(image=p)  # (other images: each texture gets another's colours)
                     for t, p in zip(ts, _images(tmp, mode="RGBA", tag="a")[::-1], strict=True)],
], ids=["all images of another size", "all mipmapped now", "all RGBA now"])
def test_an_edit_to_every_texture_of_a_batch_gets_an_array_of_the_new_shape(
        draw, renderer, tmp_path, monkeypatch, edit):
    """The textures stay alike, so they stay one batch: its array must be made anew, not the
    old one kept (it would show the old pixels, or no mipmaps)."""
    paths = _images(tmp_path)
    scene, textures = _scene(paths, min_filter="linear")
    draw(scene, VIEW, PROJ)
    edit(textures, tmp_path)
    draw(scene, VIEW, PROJ)
    img = draw(scene, VIEW, PROJ)
    assert draw.stats.draw_calls == 1
    monkeypatch.setattr(renderlist, "MAX_LAYERS", 1)
    scene2, textures2 = _scene(paths, min_filter="linear")
    edit(textures2, tmp_path)
    assert np.abs(draw(scene2, VIEW, PROJ) - img).max() <= 1


def test_a_uniform_edit_made_to_every_texture_of_a_batch_rebuilds_nothing(draw, renderer, tmp_path):
    """Alike before and after (an offset scrolled on all of them): the batch reads it as a
    uniform, as one texture would."""
    scene, textures = _scene(_images(tmp_path))
    before = draw(scene, VIEW, PROJ)
    for frame in range(3):
        for t in textures:
            t.offset = (0.1 * (frame + 1), 0.05)
        after = draw(scene, VIEW, PROJ)
        assert not draw.stats.rebuilt and draw.stats.uploaded_instances == 0
    assert (np.abs(after - before).max(axis=2) > 8).mean() > 0.002


def _render(draw, scene, debug):
    draw.ctx.make_current()
    st = draw.r.render(scene, VIEW, PROJ, overrides={"texture_debug": debug})
    assert st.gl_errors == []
    return st, draw.ctx.read()[:, :, :3].astype(np.int16)


@pytest.mark.parametrize("debug", ["levels", "texel_ratio"])
def test_the_debug_views_of_a_batch_equal_one_texture_per_draw(draw, renderer, tmp_path, monkeypatch, debug):
    paths = _images(tmp_path, size=64)
    scene, _ = _scene(paths, scale=(4.0, 4.0))
    st, batched = _render(draw, scene, debug)
    assert st.draw_calls == 1
    monkeypatch.setattr(renderlist, "MAX_LAYERS", 1)
    scene2, _ = _scene(paths, scale=(4.0, 4.0))
    st, single = _render(draw, scene2, debug)
    assert st.draw_calls == N
    assert np.abs(single - batched).max() <= 1
    if debug == "levels":  # more than one level's tint shows
        assert len({tuple(p) for p in batched[80:120].reshape(-1, 3).tolist()}) > 20


def test_switching_a_debug_view_keeps_the_arrays_and_instance_buffers(draw, renderer, tmp_path):
    scene, textures = _scene(_images(tmp_path))
    _render(draw, scene, "off")
    arr = _array(renderer, textures)
    layers, buffers = arr.uploads, {k: v.vbo for k, v in renderer.gpu.instances.items()}
    for debug in ("levels", "texel_ratio", "off"):
        st, _ = _render(draw, scene, debug)
        assert st.rebuilt and st.uploaded_instances == 0 and st.draw_calls == 1
        assert _array(renderer, textures) is arr and arr.uploads == layers
    assert {k: v.vbo for k, v in renderer.gpu.instances.items() if k in buffers} == buffers
