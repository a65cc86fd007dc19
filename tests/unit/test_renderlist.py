"""The render list without a GL context: state scoping, light scopes, visibility, batching."""

import numpy as np

from renderer import math as fm
from renderer.gl.renderlist import MAX_LIGHTS, build_render_list
from renderer.scene import Camera, Geometry, Group, Light, Material, RenderState, Scene, Switch, Transform


def _group_of(rl, node):
    return next(g for g in rl.groups if node.id in g.node_ids)


def test_state_applies_to_the_subtree_and_never_to_siblings():
    root = Group("root")
    wire = root.add_child(RenderState("wire", polygon_mode="line"))
    a = wire.add_child(Geometry("cube", "a"))
    b = root.add_child(Geometry("sphere", "b"))
    red = root.add_child(Material("red", diffuse=(1, 0, 0, 1)))
    c = red.add_child(Transform()).add_child(Geometry("cone", "c"))
    d = root.add_child(Geometry("torus", "d"))
    own = red.add_child(Geometry("cylinder", "own"))
    own.get_material().diffuse = (0, 0, 1, 1)
    rl = build_render_list(Scene(root))
    assert _group_of(rl, a).settings["polygon_mode"] == "line"
    assert _group_of(rl, b).settings["polygon_mode"] == "fill"
    assert _group_of(rl, c).material[1] == (1, 0, 0, 1)
    assert _group_of(rl, d).material == Material.opengl_default().values()
    assert _group_of(rl, own).material[1] == (0, 0, 1, 1)  # its own beats the one in scope


def test_lights_light_the_group_they_sit_in():
    root = Group("root")
    left = root.add_child(Group("left"))
    lamp = left.add_child(Light("lamp"))
    lit = left.add_child(Transform()).add_child(Geometry("cube", "lit"))
    dark = root.add_child(Geometry("sphere", "dark"))
    cam = root.add_child(Camera())
    head = cam.add_child(Light("head"))
    scene = Scene(root)
    rl = build_render_list(scene)
    idx = {n.id: i for i, n in enumerate(scene.cache.nodes)}
    assert _group_of(rl, lit).lights == (idx[lamp.id], idx[head.id])
    assert _group_of(rl, dark).lights == (idx[head.id],)  # only the head-light reaches it
    head.enabled = False
    lamp.visible = False
    rl = build_render_list(scene)
    assert _group_of(rl, lit).lights == () and _group_of(rl, lit).program.lights == 0


def test_at_most_eight_lights_per_draw():
    root = Group("root")
    for i in range(10):
        root.add_child(Light(f"l{i}"))
    g = root.add_child(Geometry("cube"))
    rl = build_render_list(Scene(root))
    assert len(_group_of(rl, g).lights) == MAX_LIGHTS and rl.lights_dropped == 2


def test_hidden_subtrees_and_switch_children_are_skipped():
    root = Group("root")
    hidden = root.add_child(Group("hidden", visible=False))
    hidden.add_child(Geometry("cube", "under hidden"))
    sw = root.add_child(Switch(active=1))
    off = sw.add_child(Geometry("cube", "off"))
    on = sw.add_child(Geometry("sphere", "on"))
    rl = build_render_list(Scene(root))
    ids = {i for g in rl.groups for i in g.node_ids}
    assert ids == {on.id} and off.id not in ids


def test_shared_geometry_is_instanced_per_path_with_per_path_matrices():
    root = Group("root")
    wheel = Geometry("cylinder", "wheel")
    for x in (-1, 1):
        for z in (-1, 1):
            root.add_child(Transform(translation=(x, 0, z))).add_child(wheel)
    scene = Scene(root)
    rl = build_render_list(scene)
    assert len(rl.groups) == 1 and len(rl.groups[0].instances) == 4
    data = rl.groups[0].instance_data(scene.cache.world)
    model = data[:, :16].reshape(4, 4, 4).transpose(0, 2, 1)  # back from column-major
    assert sorted(map(tuple, model[:, :3, 3])) == [(-1, 0, -1), (-1, 0, 1), (1, 0, -1), (1, 0, 1)]


def test_instance_normal_matrix_is_the_inverse_transpose_up_to_scale():
    root = Group("root")
    m = fm.translate(1, 2, 3) @ fm.rotate(30, 1, 2, 3) @ fm.scale(2, -1, 0.5)
    g = root.add_child(Transform(m)).add_child(Geometry("cube"))
    scene = Scene(root)
    rl = build_render_list(scene)
    nm = rl.groups[0].instance_data(scene.cache.world)[0, 16:25].reshape(3, 3).T
    want = fm.normal_matrix(m)
    ratio = nm / want
    assert np.allclose(ratio, ratio[0, 0], rtol=1e-4) and ratio[0, 0] > 0  # same directions
    assert g


def test_program_key_follows_features():
    root = Group("root")
    root.add_child(Light(position=(0, 0, 5, 1), spot_cutoff=30))
    fogged = root.add_child(RenderState(fog_mode="exp", shading="phong"))
    g = fogged.add_child(Geometry("color_cube"))
    rl = build_render_list(Scene(root))
    k = _group_of(rl, g).program
    assert (k.shading, k.fog, k.positional, k.spots, k.vertex_colors, k.lights) == \
        ("phong", "exp", True, True, True, 1)
    assert k.needs_eye_position
