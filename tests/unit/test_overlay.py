"""The overlay's Qt-free part (renderer.overlay): which instances a selection marks, its boxes."""

import numpy as np

from renderer import math as fm
from renderer.overlay import Overlay, boxes_lines, selected_instances
from renderer.scene import Geometry, Group, Light, Scene, Transform


def _scene():
    root = Group("root")
    root.add_child(Light("sun"))
    g = root.add_child(Group("pair"))
    a = g.add_child(Transform(fm.translate(3, 0, 0), name="a"))
    cube = a.add_child(Geometry("cube", "cube"))
    b = g.add_child(Transform(fm.translate(-3, 0, 0), name="b"))
    b.add_child(cube)  # the same cube on two paths
    return Scene(root), g, cube


def _path(scene, node, k=0):
    return tuple(n.id for n in scene.paths(node)[k])


def test_a_group_selects_every_geometry_under_it_and_one_path_only_its_instance():
    scene, pair, cube = _scene()
    cache = scene.cache
    cache.update()
    ov = Overlay()
    ov.update_selection(scene, [_path(scene, pair)])
    assert sorted(ov.selected) == sorted(cache.instances(cube))
    np.testing.assert_allclose(ov.bounds, [[-3.5, -0.5, -0.5], [3.5, 0.5, 0.5]])
    ov.update_selection(scene, [_path(scene, cube, 1)])
    assert list(ov.selected) == [cache.instances(cube)[1]]
    assert len(ov.selection.children) == 1  # one line mesh for all the boxes
    ov.update_selection(scene, [])
    assert len(ov.selected) == 0 and ov.bounds is None and not ov.selection.children
    assert not ov.selected.flags.writeable
    assert len(selected_instances(cache, [])) == 0


def test_boxes_lines_makes_twelve_edges_per_box():
    m = boxes_lines([((0, 0, 0), (1, 2, 3)), ((5, 5, 5), (6, 7, 8))])
    assert m.mode == "lines" and len(m.positions) == 16 and m.indices.shape == (24, 2)
    seg = m.positions[m.indices[12:]]  # the second box's edges
    assert np.all(np.isin(seg[..., 0], (5, 6))) and np.all(np.isin(seg[..., 2], (5, 8)))
    lengths = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1)
    assert sorted(set(np.round(lengths, 6))) == [1.0, 2.0, 3.0]


def test_a_hidden_selection_draws_no_box():
    from renderer.overlay import Overlay
    from renderer.scene import Geometry, Group, Scene, Switch

    root = Group("Root")
    cube = root.add_child(Geometry("cube", "Cube", params={"size": 4.0}))
    sw = root.add_child(Switch("Sw", active=0))
    a, b = sw.add_child(Geometry("sphere", "A")), sw.add_child(Geometry("cone", "B"))
    scene = Scene(root)
    ov = Overlay()
    paths = [(root.id, cube.id), (root.id, sw.id, a.id), (root.id, sw.id, b.id)]
    ov.update_selection(scene, paths)
    assert len(ov.selection.children) == 1 and ov.bounds is not None  # cube and A: B is not drawn
    full = ov.bounds.copy()
    cube.visible = False
    ov.update_selection(scene, paths)
    assert not np.allclose(ov.bounds, full)  # only A's box now
    a.visible = False
    ov.update_selection(scene, paths)
    assert ov.bounds is None and not ov.selection.children


def test_a_selected_parent_boxes_only_what_is_drawn_below_it():
    from renderer.overlay import Overlay
    from renderer.scene import Geometry, Group, Scene

    root = Group("Root")
    g = root.add_child(Group("G"))
    g.add_child(Geometry("cube", "Small"))  # size 1: [-0.5, 0.5]
    big = g.add_child(Geometry("cube", "Big", params={"size": 6.0}))
    scene = Scene(root)
    ov = Overlay()
    ov.update_selection(scene, [(root.id, g.id)])
    assert np.allclose(ov.bounds, [[-3] * 3, [3] * 3])
    big.visible = False
    ov.update_selection(scene, [(root.id, g.id)])
    assert np.allclose(ov.bounds, [[-0.5] * 3, [0.5] * 3])  # the hidden big cube is left out
