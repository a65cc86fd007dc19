"""The viewport's overlay: grid, axes and the selection highlight, as a small scene of its own.

It is drawn by the same renderer after the document's scene (without clearing), unlit, so the
overlay costs a few draw calls and never touches the document.  The selection part is rebuilt
only when the selection or the document's matrices or state change.
"""

from __future__ import annotations

import numpy as np

from renderer.geometry import MeshData
from renderer.scene import Geometry, Group, RenderState, Scene, Transform

__all__ = ["Overlay"]

HIGHLIGHT = (1.0, 0.55, 0.0, 1.0)
_BOX_EDGES = [(0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7)]


def _grid(extent=10, step=1.0) -> MeshData:
    ticks = np.arange(-extent, extent + step / 2, step)
    pts = []
    for t in ticks:
        pts += [(t, 0, -extent), (t, 0, extent), (-extent, 0, t), (extent, 0, t)]
    return MeshData(pts, np.arange(len(pts)).reshape(-1, 2), mode="lines", name="grid")


def _axes(length=1.5) -> MeshData:
    pts = [(0, 0, 0), (length, 0, 0), (0, 0, 0), (0, length, 0), (0, 0, 0), (0, 0, length)]
    col = [(1, 0, 0, 1)] * 2 + [(0, 0.8, 0, 1)] * 2 + [(0.2, 0.4, 1, 1)] * 2
    return MeshData(pts, [(0, 1), (2, 3), (4, 5)], colors=col, mode="lines", name="axes")


def box_lines(lo, hi) -> MeshData:
    corners = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    return MeshData(corners, _BOX_EDGES, mode="lines", name="bounds")


class Overlay:
    def __init__(self):
        root = Group("overlay")
        self.scene = Scene(root)
        self.scene.settings.set_fields(lighting=False)
        self.grid = root.add_child(Geometry(mesh=_grid(), name="grid", color=(0.55, 0.55, 0.55, 1)))
        self.axes = root.add_child(RenderState("axes", depth_test=False, line_width=2.0))
        self.axes.add_child(Geometry(mesh=_axes(), name="axes"))
        self.selection = root.add_child(Group("selection"))
        self._key = None

    def set_visible(self, grid: bool, axes: bool) -> None:
        if self.grid.visible != grid:
            self.grid.visible = grid
        if self.axes.visible != axes:
            self.axes.visible = axes

    def update_selection(self, scene, paths) -> None:
        key = (
            scene.serial,
            tuple(paths),
            scene.cache.world_version,
            scene.state_version,
            scene.topology_version,
        )
        if key == self._key:
            return
        self._key = key
        for c in self.selection.children:
            self.selection.remove_child(c)
        cache = scene.cache
        cache.update()
        bounds = cache.bounds()
        for path in paths:
            inst = _instance(cache, path)
            if inst is None:
                continue
            node = cache.nodes[inst]
            lo, hi = bounds[inst]
            if np.all(np.isfinite(lo)):
                box = self.selection.add_child(RenderState("box", depth_test=False))
                box.add_child(Geometry(mesh=box_lines(lo, hi), name="bounds", color=HIGHLIGHT))
            if node.kind == "geometry" and node.mesh.mode == "triangles":
                t = self.selection.add_child(Transform(cache.world[inst]))
                wire = t.add_child(RenderState("wire", polygon_mode="line"))
                wire.add_child(Geometry(mesh=node.mesh, name="highlight", color=HIGHLIGHT))


def _instance(cache, path):
    """The WorldCache instance index of a path of node ids, or None."""
    if not path:
        return None
    for i in cache.by_node.get(path[-1], []):
        if tuple(n.id for n in cache.path(i)) == tuple(path):
            return i
    return None
