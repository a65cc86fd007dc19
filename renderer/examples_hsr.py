"""The hidden-surface examples of the course's section 2.6 (figures 2.11 and 2.12).

* ``example_cyclic_overlap`` (figure 2.12, right): three long polygons, each lying over the next
  and under the one before, so that no order of whole polygons paints them right.  Drawn with
  the depth sort (View > Hidden surfaces, or ``frustum render --hidden-surface depth-sort``) one
  of the three crossings comes out wrong; the z-buffer and the BSP order (which splits the
  polygons where they span a partition plane) draw all three right.  ``--hidden-surface
  compare`` draws the three side by side.
* ``example_zbuffer`` (figure 2.11): a small test scene whose depth buffer is worth looking at
  (View > Depth buffer, or ``--depth-view linear``).
"""

from __future__ import annotations

import numpy as np

from . import math as fm
from .geometry import MeshData
from .scene import Camera, Geometry, Group, Light, Scene, Transform

__all__ = ["example_cyclic_overlap", "example_zbuffer", "cyclic_bars"]

RED, GREEN, BLUE = (0.9, 0.15, 0.1, 1.0), (0.1, 0.75, 0.2, 1.0), (0.15, 0.3, 0.95, 1.0)


def cyclic_bars(length: float = 2.6, width: float = 0.5, tilt: float = 0.6) -> list[np.ndarray]:
    """Three bars (each a (4, 3) quad) along the sides of an equilateral triangle centred on the
    origin in the xy plane, each running from near (z = +tilt) at its start to far (z = -tilt)
    at its end, so at every corner the bar that starts there lies over the bar that ends there."""
    bars = []
    r = 0.75  # the triangle's circumradius
    corners = [np.array([r * np.cos(a), r * np.sin(a)]) for a in np.radians([90.0, 210.0, 330.0])]
    for i in range(3):
        a, b = corners[i], corners[(i + 1) % 3]
        d = (b - a) / np.linalg.norm(b - a)
        n = np.array([-d[1], d[0]])
        mid = (a + b) / 2
        s, e = mid - d * length / 2, mid + d * length / 2
        quad = [(*(s - n * width / 2), tilt), (*(e - n * width / 2), -tilt),
                (*(e + n * width / 2), -tilt), (*(s + n * width / 2), tilt)]
        bars.append(np.array(quad, dtype=np.float64))
    return bars


def _quad_mesh(q: np.ndarray, name: str) -> MeshData:
    n = np.cross(q[1] - q[0], q[3] - q[0])
    n /= np.linalg.norm(n)
    return MeshData(q, [[0, 1, 2], [0, 2, 3]], normals=np.tile(n, (4, 1)), name=name,
                    edges=[[0, 1], [1, 2], [2, 3], [3, 0]])


def example_cyclic_overlap() -> Scene:
    """Figure 2.12 (right): three mutually overlapping polygons, unlit, seen from the front."""
    root = Group("Root")
    s = Scene(root)
    s.settings.clear_color = (1.0, 1.0, 1.0, 1.0)
    s.settings.lighting = False
    cam = root.add_child(Camera("Camera", fovy=40, near=1, far=20, eye=(0, 0, 6), center=(0, 0, 0)), 0)
    s.active_camera = cam
    for bar, label, col in zip(cyclic_bars(), "ABC", (RED, GREEN, BLUE), strict=True):
        root.add_child(Geometry(mesh=_quad_mesh(bar, f"Polygon {label}"), name=f"Polygon {label}", color=col))
    return s


def example_zbuffer() -> Scene:
    """Figure 2.11: a floor, a cube, a sphere and a cone at different depths, lit; its depth
    buffer (linearised) shows near things dark and far things light."""
    root = Group("Root")
    s = Scene(root)
    s.settings.clear_color = (0.1, 0.1, 0.12, 1.0)
    cam = root.add_child(Camera("Camera", fovy=45, near=2, far=14, eye=(0, 3, 7), center=(0, 0, 0)), 0)
    s.active_camera = cam
    root.add_child(Light("GL_LIGHT0", position=(2.0, 4.0, 3.0, 0.0)))
    # the floor just below y = 0, where the viewport's grid lies (they would z-fight)
    low = root.add_child(Transform(translation=(0.0, -0.01, 0.0), name="glTranslatef(0, -0.01, 0)"))
    floor = low.add_child(Geometry("plane", "Floor", params={"width": 8.0, "depth": 8.0, "divisions": 8}))
    floor.get_material().diffuse = (0.6, 0.6, 0.55, 1.0)
    for prim, name, pos, col, params in (
        ("cube", "Cube (near)", (-1.2, 0.52, 1.5), (0.8, 0.3, 0.2, 1.0), {"size": 1.0}),
        ("sphere", "Sphere (middle)", (1.0, 0.8, -0.5), (0.2, 0.5, 0.8, 1.0), {"radius": 0.8}),
        ("cone", "Cone (far)", (-0.8, 0.02, -2.5), (0.3, 0.7, 0.3, 1.0), {"base": 0.7, "height": 1.8}),
    ):
        t = root.add_child(Transform(translation=pos, name=f"glTranslatef{pos}"))
        if prim == "cone":  # glutSolidCone points along +z: stand it up
            t = t.add_child(Transform(fm.rotate(-90.0, 1, 0, 0), name="glRotatef(-90, 1, 0, 0)"))
        g = t.add_child(Geometry(prim, name, params=params))
        g.get_material().diffuse = col
    return s
