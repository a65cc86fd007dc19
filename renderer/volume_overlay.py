"""The bounding-volume overlay (the course's 2.4): the volumes of a BVH at one depth, as lines.

A box is drawn as its 12 edges, from its 8 corners (an oriented box: a local ``lo``..``hi`` box
under a matrix, or an axis-aligned one with no matrix); a sphere as three great circles, in the
world's xy, yz and zx planes through its centre.  Every volume is coloured by its depth in the
hierarchy (``DEPTH_COLORS``, cycling), so a level of the scene graph and a level of a mesh's
own BVH read apart.  The frozen frustum of "freeze culling" is drawn as the 12 edges of the
unit cube of normalised device coordinates taken back through ``inverse(projection @ view)``.

Corner ``c`` of a box is ``(x, y, z)`` with ``x = c >> 2 & 1``, ``y = c >> 1 & 1``, ``z = c & 1``
choosing ``lo`` or ``hi``, the order ``renderer.overlay.boxes_lines`` uses; ``BOX_EDGES`` joins
the corners that differ in one coordinate.

``VolumeOverlay`` keeps one small Scene (all boxes or all circles in one line mesh, one draw)
and rebuilds it only when what it shows changed: the volumes' source (a ``SceneBVH``), the
document's matrices or state, the depth, the kind, or the frozen camera.  No Qt here.
"""

from __future__ import annotations

import numpy as np

from . import math as fm
from .geometry import MeshData
from .scene import Geometry, Group, RenderState, Scene

__all__ = ["BOX_EDGES", "DEPTH_COLORS", "KINDS", "VolumeOverlay", "box_corners", "contrast_color",
           "boxes_mesh", "depth_color", "frustum_corners", "frustum_mesh", "spheres_mesh",
           "volumes_mesh", "shown_volumes", "MAX_VOLUMES"]

KINDS = ("off", "box", "sphere")
BOX_EDGES = np.array([(0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4),
                      (0, 4), (1, 5), (2, 6), (3, 7)], dtype=np.int64)
BOX_EDGES.flags.writeable = False
_CORNER_BITS = np.array([((c >> 2) & 1, (c >> 1) & 1, c & 1) for c in range(8)], dtype=np.int64)
# depth 0 (the root) amber, deeper levels round the hue circle (a mesh's BVH levels go on round
# it); mid-bright, saturated colours that read on a black and on a white background alike, and
# none the selection's orange
DEPTH_COLORS = np.array([
    (0.90, 0.62, 0.00, 1.0), (0.00, 0.55, 0.90, 1.0), (0.90, 0.20, 0.60, 1.0),
    (0.15, 0.70, 0.15, 1.0), (0.55, 0.35, 0.95, 1.0), (0.00, 0.65, 0.60, 1.0),
    (0.85, 0.15, 0.15, 1.0), (0.55, 0.55, 0.00, 1.0),
])
DEPTH_COLORS.flags.writeable = False


def contrast_color(background) -> tuple:
    """Black on a light ``background`` (RGB or RGBA), white on a dark one: the frozen frustum's
    colour, which must read whatever the scene's clear colour is."""
    r, g, b = (float(x) for x in tuple(background)[:3])
    return (0.0, 0.0, 0.0, 1.0) if 0.2126 * r + 0.7152 * g + 0.0722 * b > 0.5 else (1.0, 1.0, 1.0, 1.0)


def depth_color(depth) -> np.ndarray:
    """The RGBA colour of hierarchy depth ``depth`` (an int, or an array of them: (k, 4))."""
    d = np.asarray(depth, dtype=np.int64)
    if np.any(d < 0):
        raise ValueError(f"depth_color: depth {d.tolist()} must be >= 0")
    return DEPTH_COLORS[d % len(DEPTH_COLORS)]


def _finite(name, a, shape_tail) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64)
    if a.shape[1:] != shape_tail or a.ndim != len(shape_tail) + 1:
        raise ValueError(f"{name}: shape {a.shape} must be (k, {', '.join(map(str, shape_tail))})")
    if not np.isfinite(a).all():
        raise ValueError(f"{name}: values must be finite")
    return a


def box_corners(lo, hi, matrices=None) -> np.ndarray:
    """The 8 corners (k, 8, 3) of boxes ``lo``..``hi`` (each (k, 3)), in the order of the module
    docstring; with ``matrices`` (k, 4, 4) the boxes are local boxes and the corners are taken
    through each matrix (oriented boxes), else the boxes are axis-aligned."""
    lo = _finite("box lo", np.reshape(lo, (-1, 3)), (3,))
    hi = _finite("box hi", np.reshape(hi, (-1, 3)), (3,))
    if lo.shape != hi.shape:
        raise ValueError(f"box_corners: lo {lo.shape} and hi {hi.shape} differ")
    pts = np.where(_CORNER_BITS[None].astype(bool), hi[:, None, :], lo[:, None, :])  # (k, 8, 3)
    if matrices is None:
        return pts
    m = _finite("box matrices", np.reshape(matrices, (-1, 4, 4)), (4, 4))
    if len(m) != len(lo):
        raise ValueError(f"box_corners: {len(m)} matrices for {len(lo)} boxes")
    return np.matmul(pts, m[:, :3, :3].transpose(0, 2, 1)) + m[:, None, :3, 3]  # (matmul: 10x einsum)


def _lines(points, edges, colors, name) -> MeshData:
    return MeshData(points.reshape(-1, 3), edges.reshape(-1, 2), colors=colors.reshape(-1, 4),
                    mode="lines", name=name)


def boxes_mesh(corners, depths=0, name="volumes") -> MeshData | None:
    """One line mesh of the 12 edges of every box ``corners`` (k, 8, 3), vertex-coloured by
    ``depths`` (an int or (k,) ints); None for no boxes."""
    c = _finite("box corners", np.reshape(corners, (-1, 8, 3)), (8, 3))
    if not len(c):
        return None
    edges = BOX_EDGES[None] + 8 * np.arange(len(c))[:, None, None]
    col = np.repeat(depth_color(np.broadcast_to(depths, (len(c),))), 8, axis=0)
    return _lines(c, edges, col, name)


def _circle_basis():
    """The three great circles' planes: (u, v) pairs spanning xy, yz and zx."""
    e = np.eye(3)
    return [(e[0], e[1]), (e[1], e[2]), (e[2], e[0])]


def spheres_mesh(centers, radii, depths=0, segments: int = 48, name="volumes") -> MeshData | None:
    """One line mesh of three great circles (world xy, yz, zx planes) of every sphere
    (``centers`` (k, 3), ``radii`` (k,)), each circle ``segments`` segments, vertex-coloured by
    ``depths``; None for no spheres.  Every vertex lies at its sphere's radius."""
    c = _finite("sphere centers", np.reshape(centers, (-1, 3)), (3,))
    r = np.asarray(radii, dtype=np.float64).reshape(-1)
    if len(r) != len(c) or not np.isfinite(r).all() or np.any(r < 0):
        raise ValueError(f"spheres_mesh: radii must be {len(c)} finite numbers >= 0")
    segments = int(segments)
    if segments < 3:
        raise ValueError(f"spheres_mesh: segments {segments} must be >= 3")
    if not len(c):
        return None
    a = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    ring = np.concatenate([np.cos(a)[:, None] * u + np.sin(a)[:, None] * v for u, v in _circle_basis()])
    pts = c[:, None, :] + r[:, None, None] * ring[None]  # (k, 3 * segments, 3)
    loop = np.arange(segments)
    one = np.concatenate([np.stack([loop, (loop + 1) % segments], 1) + j * segments for j in range(3)])
    n = 3 * segments
    edges = one[None] + n * np.arange(len(c))[:, None, None]
    col = np.repeat(depth_color(np.broadcast_to(depths, (len(c),))), n, axis=0)
    return _lines(pts, edges, col, name)


def frustum_corners(viewproj) -> np.ndarray:
    """The 8 world corners (8, 3) of the frustum of ``viewproj`` (``projection @ view``): the
    corners of the NDC cube [-1, 1]^3 through its inverse, in the box corner order (x, y, z
    from -1 to 1; z = -1 is the near plane)."""
    m = np.asarray(viewproj, dtype=np.float64)
    if m.shape != (4, 4) or not np.isfinite(m).all():
        raise ValueError(f"frustum_corners: viewproj must be a finite 4x4 matrix, got shape {m.shape}")
    inv = fm.invert(m)
    ndc = np.hstack([2.0 * _CORNER_BITS - 1.0, np.ones((8, 1))])
    h = ndc @ inv.T
    if np.any(np.abs(h[:, 3]) < 1e-300):
        raise ValueError("frustum_corners: a corner of the frustum is at infinity")
    return h[:, :3] / h[:, 3:]


def frustum_mesh(viewproj, name="frozen frustum") -> MeshData:
    """The 12 edges of the frustum of ``viewproj`` as a line mesh."""
    pts = frustum_corners(viewproj)
    return MeshData(pts, BOX_EDGES, mode="lines", name=name)


MAX_VOLUMES = 20_000  # drawn at most (a mesh's deepest BVH level can have 100,000s of leaves)
THICK_LINES = 2_000  # up to this many volumes are drawn 1.5 px wide, more 1 px
SPHERE_VERTICES = 300_000  # the circles of all the spheres drawn have at most this many (8 segments at least)


def shown_volumes(count: int, limit: int = MAX_VOLUMES) -> np.ndarray:
    """Which of ``count`` volumes are drawn: all of them, or ``limit`` spread evenly."""
    if count <= limit:
        return np.arange(count)
    return np.unique(np.linspace(0, count - 1, limit).round().astype(np.int64))


def volumes_mesh(vols, depth: int, limit: int = MAX_VOLUMES) -> tuple[MeshData | None, int]:
    """The line mesh of ``vols`` (a ``renderer.spatial.scenebvh.Volumes``: oriented boxes
    ``matrix @ (lo..hi)`` or spheres ``center``/``radius``) coloured for ``depth``, and how many
    it draws (at most ``limit``, spread evenly over them; circles of fewer segments when there
    are many spheres)."""
    pick = shown_volumes(len(vols), limit)
    if vols.kind == "box":
        return boxes_mesh(box_corners(vols.lo[pick], vols.hi[pick], vols.matrix[pick]), depth), len(pick)
    segments = int(np.clip(SPHERE_VERTICES // max(3 * len(pick), 1), 8, 48))
    return spheres_mesh(vols.center[pick], vols.radius[pick], depth, segments=segments), len(pick)


class VolumeOverlay:
    """The overlay scene: the volumes at ``depth`` of kind ``kind`` (``"off"``, ``"box"`` or
    ``"sphere"``) and the frozen frustum, rebuilt only when one of them changed.

    ``update(source, key, frozen)`` takes the volumes' source (a ``SceneBVH``, refitted: its
    ``volumes(depth, kind=)``), a hashable ``key`` that changes whenever the source's volumes
    do (the document's versions), and the frozen ``projection @ view`` or None.  ``volumes``
    keeps the ``Volumes`` at that depth, ``count`` how many of them are drawn (``limit`` at
    most).
    """

    def __init__(self, limit: int = MAX_VOLUMES):
        root = Group("bounding volumes")
        self.limit = int(limit)
        self.scene = Scene(root)
        self.scene.settings.set_fields(lighting=False)
        self._root = root
        self.kind = "off"
        self.depth = 0
        self.count = 0  # volumes drawn
        self.rebuilds = 0
        self.volumes = None  # the Volumes drawn (None: none asked for)
        self.mesh: MeshData | None = None  # the volumes' line mesh (None: none drawn)
        self.frozen_mesh: MeshData | None = None
        self._key = None

    def set_view(self, kind: str, depth: int) -> None:
        if kind not in KINDS:
            raise ValueError(f"bounding volumes: kind {kind!r} must be one of {', '.join(KINDS)}")
        depth = int(depth)
        if depth < 0:
            raise ValueError(f"bounding volumes: depth {depth} must be >= 0")
        self.kind, self.depth = kind, depth

    @property
    def empty(self) -> bool:
        return self.mesh is None and self.frozen_mesh is None

    def update(self, source, key=None, frozen=None, background=(0.0, 0.0, 0.0)) -> bool:
        """Rebuild if anything shown changed; returns whether it rebuilt.  The frozen frustum
        is drawn black on a light ``background`` (the scene's clear colour), white on a dark."""
        fz = None if frozen is None else np.asarray(frozen, dtype=np.float64)
        color = contrast_color(background)
        full = (self.kind, self.depth, id(source), key, None if fz is None else fz.tobytes(), color)
        if full == self._key:
            return False
        self._key = full
        self.rebuilds += 1
        for c in list(self._root.children):
            self._root.remove_child(c)
        self.mesh, self.count, self.volumes = None, 0, None
        if self.kind != "off" and source is not None:
            # the drawn instances only: not hidden subtrees, a Switch's other children or a
            # CSG node's operands
            mask = source.visible() if hasattr(source, "visible") else None
            self.volumes = source.volumes(self.depth, kind=self.kind, mask=mask)
            self.mesh, self.count = volumes_mesh(self.volumes, self.depth, self.limit)
        self.frozen_mesh = None if fz is None else frustum_mesh(fz)
        if self.mesh is not None:
            # a few volumes in lines thick enough to see; many in thin ones (less clutter, and
            # Mesa's thin lines take the fast path)
            width = 1.5 if self.count <= THICK_LINES else 1.0
            holder = self._root.add_child(RenderState("volumes", line_width=width))
            holder.add_child(Geometry(mesh=self.mesh, name="volumes"))
        if self.frozen_mesh is not None:
            holder = self._root.add_child(RenderState("frozen", line_width=2.0))
            holder.add_child(Geometry(mesh=self.frozen_mesh, name="frozen frustum", color=color))
        return True
