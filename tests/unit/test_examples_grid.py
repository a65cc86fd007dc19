"""No built-in example draws a surface in the viewport grid's plane (y = 0, ``renderer.overlay``):
a triangle lying there z-fights with the grid lines (the mipmap example's floor did)."""

import numpy as np
import pytest

from renderer.examples import EXAMPLES, build_example
from renderer.overlay import GRID_EXTENT
from renderer.scene import Geometry
from renderer.scene.traversal import Visitor, traverse

EPS = 1e-6


def _triangles_on_grid(scene) -> list[str]:
    """Names of the drawn geometries with a triangle in the plane y = 0 inside the grid."""
    found = []

    class _V(Visitor):
        def __init__(self):
            self.m = [np.eye(4)]

        def pre(self, node, path):
            m = self.m[-1]
            if hasattr(node, "_slot"):
                m = m @ node.local_matrix
            self.m.append(m)
            if isinstance(node, Geometry) and node.mesh.mode == "triangles":
                p = node.mesh.positions.astype(np.float64)
                w = (m @ np.c_[p, np.ones(len(p))].T).T[:, :3]
                tri = w[np.asarray(node.mesh.indices).reshape(-1, 3)]  # (n, 3 corners, xyz)
                flat = np.all(np.abs(tri[:, :, 1]) < EPS, axis=1)
                inside = np.all(np.abs(tri[:, :, [0, 2]]).min(axis=1) <= GRID_EXTENT, axis=1)
                if np.any(flat & inside):
                    found.append(node.name)
            return True

        def post(self, node, path):
            self.m.pop()

    traverse(scene.root, _V(), drawn_only=True)
    return found


@pytest.mark.parametrize("key", sorted(EXAMPLES))
def test_no_example_surface_is_coplanar_with_the_grid(key):
    assert _triangles_on_grid(build_example(key)) == []


def test_the_check_sees_a_plane_on_the_grid():
    from renderer.scene import Group, Scene

    root = Group("Root")
    root.add_child(Geometry("plane", "floor", params={"width": 4.0, "depth": 4.0}))
    assert _triangles_on_grid(Scene(root)) == ["floor"]


def test_the_mipmap_floor_is_below_the_grid():
    from renderer.scene import Transform

    scene = build_example("mipmap")
    ys = [n.translation[1] for n in scene.root.walk() if isinstance(n, Transform)]
    assert ys and max(ys) < 0.0
