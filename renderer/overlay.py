"""The viewport's overlay: grid, axes and the selection's bounding boxes, as a small scene of its own.

It is drawn by the same renderer after the document's scene (without clearing), unlit, so the
overlay costs a few draw calls and never touches the document.

The selection is shown the way Blender and three.js's ``OutlinePass`` show it: an outline round
the selected objects' visible silhouette (``renderer.gl.outline``: the main pass marks the
selected instances in the stencil buffer, an edge pass draws the ring round the mask) plus the
bounding box of each selected path.  The model itself stays visible; drawing the selection as a
wireframe used to hide it and cost more than the whole frame on dense meshes.

``update_selection`` resolves the selected paths into ``selected`` (the WorldCache instance
indices of every geometry in the selected subtrees, which the renderer marks) and ``bounds``
(their union's world AABB), and rebuilds the boxes only when the selection or the document's
matrices or state change.  No Qt here, so it is tested without a window.
"""

from __future__ import annotations

import numpy as np

from renderer.geometry import MeshData
from renderer.scene import Geometry, Group, RenderState, Scene
from renderer.view import drawn_bounds

__all__ = ["Overlay", "HIGHLIGHT", "GRID_BOUNDS", "AXES_BOUNDS", "box_lines", "boxes_lines",
           "selected_instances"]

HIGHLIGHT = (1.0, 0.55, 0.0, 1.0)
_BOX_EDGES = [(0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7)]
_NONE = np.zeros(0, dtype=np.int64)
_NONE.flags.writeable = False


AXIS_LENGTH = 1.5
GRID_EXTENT = 10.0
GRID_BOUNDS = np.array([[-GRID_EXTENT, 0.0, -GRID_EXTENT], [GRID_EXTENT, AXIS_LENGTH, GRID_EXTENT]])
AXES_BOUNDS = np.array([[0.0, 0.0, 0.0], [AXIS_LENGTH] * 3])
GRID_BOUNDS.flags.writeable = AXES_BOUNDS.flags.writeable = False


def _grid(extent=GRID_EXTENT, step=1.0, gap=AXIS_LENGTH) -> MeshData:
    """Lines on y = 0; the two through the origin leave out [0, gap], where the x and z axes
    lie (so the depth-tested axes and grid never fight over the same pixels)."""
    ticks = np.arange(-extent, extent + step / 2, step)
    pts = []
    for t in ticks:
        if abs(t) < 1e-9:
            pts += [(0, 0, -extent), (0, 0, 0), (0, 0, gap), (0, 0, extent),
                    (-extent, 0, 0), (0, 0, 0), (gap, 0, 0), (extent, 0, 0)]
        else:
            pts += [(t, 0, -extent), (t, 0, extent), (-extent, 0, t), (extent, 0, t)]
    return MeshData(pts, np.arange(len(pts)).reshape(-1, 2), mode="lines", name="grid")


def _axes(length=AXIS_LENGTH) -> MeshData:
    pts = [(0, 0, 0), (length, 0, 0), (0, 0, 0), (0, length, 0), (0, 0, 0), (0, 0, length)]
    col = [(1, 0, 0, 1)] * 2 + [(0, 0.8, 0, 1)] * 2 + [(0.2, 0.4, 1, 1)] * 2
    return MeshData(pts, [(0, 1), (2, 3), (4, 5)], colors=col, mode="lines", name="axes")


def box_lines(lo, hi) -> MeshData:
    """The 12 edges of the axis-aligned box ``lo``..``hi`` as a line mesh."""
    return boxes_lines([(lo, hi)])


def boxes_lines(boxes) -> MeshData:
    """The edges of several axis-aligned boxes ``[(lo, hi), ...]`` as one line mesh (one draw)."""
    b = np.asarray(boxes, dtype=np.float64).reshape(-1, 2, 3)
    pick = np.array([(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)])  # corner -> lo/hi
    corners = b[:, pick, [0, 1, 2]].reshape(-1, 3)  # (k * 8, 3)
    edges = (np.asarray(_BOX_EDGES)[None] + 8 * np.arange(len(b))[:, None, None]).reshape(-1, 2)
    return MeshData(corners, edges, mode="lines", name="bounds")


def instance_of(cache, path):
    """The WorldCache instance index of a path of node ids, or None."""
    if not path:
        return None
    for i in cache.by_node.get(path[-1], []):
        if tuple(n.id for n in cache.path(i)) == tuple(path):
            return i
    return None


def _shows_all(node) -> bool:
    """A node that hides nothing below it: visible, and not a Switch (which draws one child)."""
    return node.visible and node.kind != "switch"


def _drawn(path) -> bool:
    """Whether the instance at the end of ``path`` (nodes from the root) is drawn: every node on
    it visible and chosen by any Switch above it.  A hidden selection shows no box."""
    if not all(n.visible for n in path):
        return False
    return all(b in a.children_to_draw() for a, b in zip(path, path[1:], strict=False))


def selected_instances(cache, roots) -> np.ndarray:
    """Sorted instance indices of every geometry in the subtrees of instances ``roots``."""
    if not roots:
        return _NONE
    kinds = np.array([n.kind == "geometry" for n in cache.nodes], dtype=bool)
    mark = np.zeros(len(cache.nodes), dtype=bool)
    for i in roots:
        mark[i : int(cache.end[i])] = True
    out = np.flatnonzero(mark & kinds).astype(np.int64)
    out.flags.writeable = False
    return out


class Overlay:
    def __init__(self):
        root = Group("overlay")
        self.scene = Scene(root)
        self.scene.settings.set_fields(lighting=False)
        self.grid = root.add_child(Geometry(mesh=_grid(), name="grid", color=(0.55, 0.55, 0.55, 1)))
        # depth-tested, as Blender's and three.js's axes: an object in front hides them
        self.axes = root.add_child(RenderState("axes", line_width=2.0))
        self.axes.add_child(Geometry(mesh=_axes(), name="axes"))
        # depth-tested: the box's hidden edges do not cross the model it surrounds
        self.selection = root.add_child(Group("selection"))
        self.selected = _NONE  # instance indices of the selected geometry (for the outline)
        self.bounds = None  # world AABB (2, 3) of the selection, or None
        self._roots: list[int] = []
        self._key = None

    def set_visible(self, grid: bool, axes: bool) -> None:
        if self.grid.visible != grid:
            self.grid.visible = grid
        if self.axes.visible != axes:
            self.axes.visible = axes

    def update_selection(self, scene, paths) -> None:
        paths = tuple(paths)
        which = (scene.serial, paths, scene.topology_version)
        key = (*which, scene.cache.world_version, scene.state_version)
        if key == self._key:
            return
        cache = scene.cache
        cache.update()
        if self._key is None or self._key[:3] != which:  # what is selected (not where it is)
            self._roots = [i for i in (instance_of(cache, p) for p in paths) if i is not None]
            self.selected = selected_instances(cache, self._roots)
        self._key = key
        for c in self.selection.children:
            self.selection.remove_child(c)
        bounds = cache.bounds()
        boxes = []
        for i in self._roots:
            path = cache.path(i)
            if not (np.all(np.isfinite(bounds[i][0])) and _drawn(path)):
                continue
            if all(_shows_all(n) for n in cache.nodes[i : int(cache.end[i])]):
                boxes.append(bounds[i])
            else:  # something below is hidden: the box of what is drawn
                box = drawn_bounds(scene, [tuple(n.id for n in path)])
                if box is not None:
                    boxes.append(box)
        if boxes:
            self.selection.add_child(Geometry(mesh=boxes_lines(boxes), name="bounds", color=HIGHLIGHT))
        self.bounds = (
            np.array([np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)])
            if boxes
            else None
        )
