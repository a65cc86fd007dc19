"""The normals overlay (the course's 1.6): each normal drawn as a short line in the viewport.

``kind`` ``"vertex"`` draws the normal of every vertex (the mesh's ``normals``, what lighting
reads), from the vertex; ``"face"`` draws every triangle's geometric normal
``(p1 - p0) x (p2 - p0)`` (counter-clockwise: the front side) from its centroid.  Both are taken
to world space as the renderer takes them (positions through the instance's world matrix,
normals through its inverse transpose, then made unit length), and drawn ``length`` world units
long, darker at the foot and bright at the tip, so the direction reads at a glance; a flipped
mesh's normals visibly point inwards.

``NormalsOverlay`` keeps one small unlit Scene with all the lines in one line mesh (one draw),
rebuilt only when what it shows changed: the scene's topology, state or matrices, the kind, the
length, or the geometry it is limited to (``only``: the selected nodes' ids, None for every
drawn geometry).  At most ``MAX_NORMALS`` lines are drawn, spread evenly over the instances'
normals.  No Qt here.
"""

from __future__ import annotations

import numpy as np

from .geometry import MeshData
from .geometry.normals import face_normals
from .scene import Geometry, Group, RenderState, Scene
from .spatial.visibility import visibility

__all__ = ["KINDS", "COLORS", "MAX_NORMALS", "NormalsOverlay", "normal_lines", "lines_mesh"]

KINDS = ("off", "vertex", "face")
COLORS = {"vertex": (0.25, 0.95, 1.0, 1.0), "face": (1.0, 0.45, 0.9, 1.0)}  # the tips' colours
FOOT = 0.45  # the foot of a line is its tip's colour times this
MAX_NORMALS = 200_000


def normal_lines(mesh: MeshData, world, kind: str, length: float) -> np.ndarray:
    """``(k, 2, 3)`` world-space (foot, tip) of the normals of ``mesh`` drawn with the 4x4
    ``world`` matrix: per vertex or per face (``kind``), ``length`` long.  Empty for a mesh
    without normals (vertex) or triangles (face)."""
    if kind not in ("vertex", "face"):
        raise ValueError(f"normals overlay: kind {kind!r} must be vertex or face")
    length = float(length)
    if not (np.isfinite(length) and length > 0):
        raise ValueError(f"normals overlay: length {length!r} must be a positive number")
    m = np.asarray(world, dtype=np.float64)
    if kind == "vertex":
        if mesh.normals is None or not mesh.vertex_count:
            return np.zeros((0, 2, 3))
        p = mesh.positions.astype(np.float64)
        n = mesh.normals.astype(np.float64)
    else:
        if mesh.mode != "triangles" or not len(mesh.indices):
            return np.zeros((0, 2, 3))
        p3 = mesh.positions.astype(np.float64)[mesh.indices]
        p = p3.mean(axis=1)
        n = face_normals(mesh.positions, mesh.indices)
    a = m[:3, :3]
    foot = p @ a.T + m[:3, 3]
    try:
        nt = np.linalg.inv(a)  # normals go through the inverse transpose: n' = inv(A)^T n
    except np.linalg.LinAlgError:
        return np.zeros((0, 2, 3))
    nw = n @ nt
    ln = np.linalg.norm(nw, axis=1, keepdims=True)
    nw = np.divide(nw, ln, out=np.zeros_like(nw), where=ln > 0)
    keep = ln[:, 0] > 0
    return np.stack([foot[keep], foot[keep] + length * nw[keep]], axis=1)


def lines_mesh(lines: np.ndarray, kind: str, name: str = "normals") -> MeshData | None:
    """One line mesh of ``lines`` (k, 2, 3), coloured foot to tip; None for no lines."""
    if not len(lines):
        return None
    tip = np.asarray(COLORS[kind], dtype=np.float32)
    foot = tip * np.float32(FOOT)
    foot[3] = 1.0
    colors = np.tile(np.stack([foot, tip]), (len(lines), 1))
    return MeshData(lines.reshape(-1, 3), np.arange(2 * len(lines)).reshape(-1, 2),
                    colors=colors, mode="lines", name=name)


class NormalsOverlay:
    """The overlay scene of the normals of a scene's drawn geometry (see the module docstring).

    ``set_view(kind, length)`` chooses what is drawn; ``update(scene, only)`` rebuilds when
    anything shown changed and returns whether it did; ``count`` is the lines drawn and
    ``total`` the normals there were."""

    def __init__(self, limit: int = MAX_NORMALS):
        self.limit = int(limit)
        root = Group("normals")
        self.scene = Scene(root)
        self.scene.settings.set_fields(lighting=False)
        self._root = root
        self.kind = "off"
        self.length = 0.2
        self.count = self.total = 0
        self.rebuilds = 0
        self.mesh: MeshData | None = None
        self._key = None

    def set_view(self, kind: str, length: float | None = None) -> None:
        if kind not in KINDS:
            raise ValueError(f"normals overlay: kind {kind!r} must be one of {', '.join(KINDS)}")
        if length is not None:
            length = float(length)
            if not (np.isfinite(length) and length > 0):
                raise ValueError(f"normals overlay: length {length!r} must be a positive number")
            self.length = length
        self.kind = kind

    @property
    def empty(self) -> bool:
        return self.mesh is None

    def update(self, scene, only=None) -> bool:
        """Rebuild from ``scene`` (None: nothing) if anything shown changed; ``only`` limits it
        to the geometry at or below the nodes with those ids."""
        cache = None if scene is None else scene.cache
        if cache is not None:
            cache.update()
        key = (self.kind, self.length, None if only is None else frozenset(only)) + (
            () if scene is None else (scene.serial, scene.topology_version, scene.state_version,
                                      cache.world_version))
        if key == self._key:
            return False
        self._key = key
        self.rebuilds += 1
        for c in list(self._root.children):
            self._root.remove_child(c)
        self.mesh, self.count, self.total = None, 0, 0
        if self.kind == "off" or scene is None:
            return True
        parts = [normal_lines(node.mesh, cache.world[i], self.kind, self.length)
                 for i, node in _instances(cache, only)]
        lines = np.concatenate(parts) if parts else np.zeros((0, 2, 3))
        self.total = len(lines)
        if len(lines) > self.limit:
            lines = lines[np.unique(np.linspace(0, len(lines) - 1, self.limit).round().astype(np.int64))]
        self.count = len(lines)
        self.mesh = lines_mesh(lines, self.kind)
        if self.mesh is not None:
            holder = self._root.add_child(RenderState("normals", line_width=1.0))
            holder.add_child(Geometry(mesh=self.mesh, name="normals", normals="as built"))
        return True


def _instances(cache, only):
    """(instance, geometry node) of the drawn geometry, limited to the subtrees of ``only``."""
    drawn = visibility(cache)
    nodes, end = cache.nodes, cache.end
    inside = np.zeros(len(nodes), dtype=bool) if only is not None else drawn
    if only is not None:
        for i, nd in enumerate(nodes):
            if nd.id in only and drawn[i]:
                inside[i:int(end[i])] = True
        inside &= drawn
    return [(i, nodes[i]) for i in np.flatnonzero(inside) if nodes[i].kind == "geometry"]
