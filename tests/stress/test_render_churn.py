"""2,000 frames of the offscreen renderer while nodes are added, removed and edited between
frames: no GL error in any frame, and every 250 frames, once what was added is removed again,
the GPU cache holds as many meshes and draw groups as at the start and every buffer, VAO and
texture it ever made for the removed nodes is deleted (``glIsBuffer``/``glIsVertexArray``/
``glIsTexture`` false).  Textures come and go too: Texture nodes, own textures, new images.
Prints the numbers."""

import random

import numpy as np
import pytest
from OpenGL import GL

from renderer.examples import build_example
from renderer.scene import Geometry, Group, Light, Material, RenderState, Texture, Transform

FRAMES, ROUND = 2000, 250
_IMAGES = ["builtin:checkerboard", "builtin:bricks", "builtin:uv_grid", "builtin:decal", "builtin:mip_test"]
_MINS = ["linear", "nearest_mipmap_nearest", "linear_mipmap_linear"]
_PRIMS = [("sphere", {"slices": (3, 24), "stacks": (2, 12)}), ("torus", {"sides": (3, 12), "rings": (3, 16)}),
          ("plane", {"divisions": (1, 8)}), ("cone", {"slices": (3, 16)}), ("cube", {}),
          ("course_sphere", {}), ("cylinder", {"slices": (3, 16)})]


@pytest.fixture()
def gl_renderer():
    from renderer.gl import Renderer
    from renderer.offscreen import OffscreenContext

    ctx = OffscreenContext(96, 72, profile="core")
    ctx.make_current()
    ctx.bind()
    r = Renderer()
    yield ctx, r
    ctx.make_current()
    r.release()
    ctx.release()


def _geometry(rng):
    name, ranges = rng.choice(_PRIMS)
    params = {k: rng.randint(*lim) for k, lim in ranges.items()}
    g = Geometry(name, params=params, color=(rng.random(), rng.random(), rng.random(), 1.0))
    if rng.random() < 0.3:
        g.get_material().set_fields(diffuse=(rng.random(), 0.5, 0.5, 1.0), shininess=rng.uniform(0, 128))
    return g


def _live_ids(r):
    bufs = {b for mb in r.gpu.meshes.values() for b in mb.buffers()}
    bufs |= {ib.vbo for ib in r.gpu.instances.values()}
    vaos = {va.vao for va in r.gpu.vaos.values()} | ({r.gpu._empty_vao} - {0})
    texs = {t.id for t in r.gpu.textures.values()} | {t.id for t in r.gpu.tints.values()}
    texs |= {t.id for t in r.gpu.arrays.values()}
    return bufs, vaos, texs


@pytest.mark.timeout(3600)
def test_two_thousand_frames_of_churn_return_the_gpu_cache_to_its_baseline(gl_renderer):
    from renderer.view import scene_camera_matrices

    ctx, r = gl_renderer
    scene = build_example("6")
    holders = [n for n in scene.nodes if isinstance(n, Group | Transform)]
    base_translations = {t.id: t.translation for t in holders if isinstance(t, Transform)
                         and t.mode == "components"}
    view, proj = scene_camera_matrices(scene, 96 / 72)

    def frame():
        stats = r.render(scene, view, proj)
        assert stats.gl_errors == [], f"GL errors {stats.gl_errors}"
        return stats

    for _ in range(3):
        frame()
    baseline = (len(r.gpu.meshes), len(r.gpu.instances))
    rng = random.Random(2026)
    added: list[tuple] = []  # (parent, node) added by the churn
    seen_bufs, seen_vaos, seen_texs = set(), set(), set()
    counts = {"added": 0, "removed": 0, "edited": 0, "rounds": 0, "draw_calls": 0}
    peak = baseline
    for f in range(1, FRAMES + 1):
        op = rng.random()
        if op < 0.35 or not added:
            parent = rng.choice(holders + [n for _, n in added if isinstance(n, Group | Transform)])
            node = rng.choice([_geometry, _geometry, _geometry,
                               lambda rg: Transform(translation=(rg.uniform(-2, 2), 0, 0)),
                               lambda rg: RenderState(polygon_mode=rg.choice(["line", "fill", "point"])),
                               lambda rg: Light(position=(0, 2, 2, 1.0)),
                               lambda rg: Material(diffuse=(rg.random(), 0, 0, 1)),
                               lambda rg: Texture(image=rg.choice(_IMAGES), min_filter=rg.choice(_MINS),
                                                  texgen_s=rg.choice(("off", "object_linear")))])(rng)
            if rng.random() < 0.2 and isinstance(node, Geometry):
                node.texture = Texture(image=rng.choice(_IMAGES), env_mode=rng.choice(("decal", "add")))
            if isinstance(node, Transform | RenderState | Texture):
                node.add_child(_geometry(rng))
            parent.add_child(node)
            added.append((parent, node))
            counts["added"] += 1
        elif op < 0.55:
            parent, node = added.pop(rng.randrange(len(added)))
            if node in parent.children:
                parent.remove_child(node)
            counts["removed"] += 1
        else:
            geoms = [n for _, n in added for n in n.walk() if isinstance(n, Geometry)]
            kind = rng.choice(["color", "params", "material", "visible", "move", "texture"])
            if kind == "move":
                t = rng.choice([scene.find(i) for i in base_translations])
                t.translation = (rng.uniform(-1, 1), rng.uniform(-1, 1), 0)
            elif geoms:
                g = rng.choice(geoms)
                if kind == "color":
                    g.color = (rng.random(), rng.random(), rng.random(), 1.0)
                elif kind == "params" and g.primitive in ("sphere", "torus", "plane"):
                    key = {"sphere": "slices", "torus": "sides", "plane": "divisions"}[g.primitive]
                    g.set_params(**{key: rng.randint(3, 12)})
                elif kind == "material":
                    g.get_material().shininess = rng.uniform(0, 128)
                elif kind == "texture":  # an own texture added, re-imaged, re-filtered or dropped
                    if g.texture is None or rng.random() < 0.3:
                        g.texture = None if g.texture is not None else Texture(image=rng.choice(_IMAGES))
                    else:
                        g.texture.set_fields(image=rng.choice(_IMAGES), min_filter=rng.choice(_MINS))
                else:
                    g.visible = not g.visible
            counts["edited"] += 1
        stats = frame()
        counts["draw_calls"] += stats.draw_calls
        bufs, vaos, texs = _live_ids(r)
        seen_bufs |= bufs
        seen_vaos |= vaos
        seen_texs |= texs
        peak = (max(peak[0], len(r.gpu.meshes)), max(peak[1], len(r.gpu.instances)))
        if f % ROUND == 0:  # take everything added away again: back to the baseline
            for parent, node in reversed(added):
                if node in parent.children:
                    parent.remove_child(node)
            added.clear()
            for tid, tr in base_translations.items():
                scene.find(tid).translation = tr
            frame()
            frame()
            assert (len(r.gpu.meshes), len(r.gpu.instances)) == baseline, f"frame {f}: cache not at baseline"
            bufs, vaos, texs = _live_ids(r)
            leaked_t = [t for t in seen_texs - texs if GL.glIsTexture(t)]
            assert not leaked_t and not r.gpu.textures and not r.gpu.arrays, \
                f"frame {f}: {len(leaked_t)} textures left"
            leaked_b = [b for b in seen_bufs - bufs if GL.glIsBuffer(b)]
            leaked_v = [v for v in seen_vaos - vaos if GL.glIsVertexArray(v)]
            assert not leaked_b and not leaked_v, f"frame {f}: {len(leaked_b)} buffers, {len(leaked_v)} VAOs"
            counts["rounds"] += 1
    img = ctx.read()
    assert img.shape[:2] == (72, 96) and np.ptp(img[:, :, :3]) > 0  # it still draws something
    print(f"\nstress churn: {FRAMES} frames, {counts['added']} nodes added, {counts['removed']} removed, "
          f"{counts['edited']} edits, {counts['draw_calls']} draw calls; {counts['rounds']} returns to the "
          f"baseline of {baseline[0]} meshes and {baseline[1]} draw groups (peak {peak[0]} and {peak[1]}), "
          f"{len(seen_bufs)} buffers, {len(seen_vaos)} VAOs and {len(seen_texs)} textures made, "
          "all of the removed ones deleted; "
          f"{len(r.programs)} programs; 0 GL errors")
    assert counts["rounds"] == FRAMES // ROUND and peak[0] > baseline[0] + 5
