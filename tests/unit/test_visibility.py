"""renderer.spatial.visibility: hidden nodes and unchosen Switch children hide their subtrees."""

import numpy as np

from renderer.gl import renderlist
from renderer.scene import Geometry, Group, Scene, Switch, Transform
from renderer.spatial import visibility


def _scene():
    root = Group("root")
    shown = root.add_child(Transform(translation=(1, 0, 0)))
    shown.add_child(Geometry("cube"))
    hidden = root.add_child(Transform(translation=(2, 0, 0)))
    hidden.add_child(Geometry("cube"))
    hidden.visible = False
    sw = root.add_child(Switch("sw"))
    sw.add_child(Geometry("cube"))
    off = sw.add_child(Group("off"))
    off.add_child(Geometry("cube"))
    sw.active = 0
    return Scene(root)


def test_hidden_subtrees_and_switch_choices():
    scene = _scene()
    cache = scene.cache
    cache.update()
    vis = visibility(cache)
    drawn = [int(i) for i in np.flatnonzero(vis) if cache.nodes[i].kind == "geometry"]
    assert len(drawn) == 2  # the shown cube and the switch's active child
    for i in range(len(cache.nodes)):
        path = cache.path(i)
        if any(n.name == "off" for n in path) or any(not n.visible for n in path):
            assert not vis[i]


def test_the_render_list_draws_exactly_the_visible_geometry():
    scene = _scene()
    scene.cache.update()
    vis = visibility(scene.cache)
    rl = renderlist.build_render_list(scene)
    drawn = sorted(i for g in rl.groups for i in g.instances)
    assert drawn == [int(i) for i in np.flatnonzero(vis) if scene.cache.nodes[i].kind == "geometry"]
