"""Choosing view and projection matrices for a scene: its active camera, or one that frames it."""

from __future__ import annotations

import math

import numpy as np

from . import math as fm

__all__ = ["scene_camera_matrices", "framing_view", "fitted_near_far", "drawn_bounds", "mip_level_count"]


def framing_view(center, radius: float, fovy: float = 45.0, direction=(0.0, 0.0, 1.0),
                 up=(0.0, 1.0, 0.0), margin: float = 1.1) -> tuple[np.ndarray, float]:
    """A look-at view from ``direction`` that fits a sphere in a ``fovy`` frustum; also the distance."""
    radius = max(float(radius), 1e-6)
    dist = margin * radius / math.sin(math.radians(fovy) / 2.0)
    d = fm.normalize(direction, "view direction")
    eye = np.asarray(center, dtype=np.float64) + d * dist
    u = np.asarray(up, dtype=np.float64)
    if abs(float(np.dot(fm.normalize(u), d))) > 0.999:
        u = np.array([0.0, 0.0, -1.0]) if d[1] > 0 else np.array([0.0, 0.0, 1.0])
    return fm.look_at(eye, center, u), dist


def fitted_near_far(view: np.ndarray, bounds) -> tuple[float, float]:
    """Near and far planes that enclose ``bounds`` as seen by ``view`` (near never below 1e-3 x far)."""
    if bounds is None:
        return 0.1, 100.0
    lo, hi = np.asarray(bounds)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    z = -(fm.transform_points(view, corners)[:, 2])
    far = max(float(z.max()) * 1.05, 1e-3)
    near = max(float(z.min()) * 0.95, far * 1e-3)
    return near, far


def scene_camera_matrices(scene, aspect: float) -> tuple[np.ndarray, np.ndarray]:
    """``(view, projection)``: the scene's active camera, else a 45-degree camera framing it."""
    cam = scene.active_camera
    if cam is not None:
        with np.errstate(all="ignore"):
            world = scene.world_matrix(cam)
        if not fm.is_invertible(world):  # its parents' transforms overflow double precision
            raise ValueError(f"camera {cam.name!r} cannot be looked through: its place in the world "
                             "is not a finite, invertible matrix")
        return fm.invert(world), cam.projection_matrix(aspect)
    with np.errstate(all="ignore"):  # a scene out near 1e308 overflows: it gets the origin's view
        bounds = scene.bounds()
        view = None
        if bounds is not None and np.all(np.isfinite(bounds)):
            center, radius = scene.bounding_sphere()
            try:
                view, _ = framing_view(center, radius, 45.0)
                near, far = fitted_near_far(view, bounds)
            except ValueError:  # the eye, standing back, is beyond double precision
                view = None
        if view is None or not (math.isfinite(near) and math.isfinite(far)):
            view, _ = framing_view(np.zeros(3), 1.0, 45.0)
            near, far = fitted_near_far(view, None)
    return view, fm.perspective(45.0, aspect, near, far)


def drawn_bounds(scene, under=None) -> np.ndarray | None:
    """World AABB of what is drawn (hidden nodes and a Switch's other children left out), over
    every path; with ``under`` (paths of node ids from the root) only below those paths (a path
    through a hidden node draws nothing).  None if nothing is drawn there."""
    from .scene.traversal import Visitor, traverse

    def local(node):
        return node.local_matrix if hasattr(node, "_slot") else None

    los, his = [], []

    class _V(Visitor):
        def __init__(self, parent_world):
            self.m = [parent_world]

        def pre(self, node, path):
            m = self.m[-1] if local(node) is None else self.m[-1] @ local(node)
            self.m.append(m)
            if node.kind == "geometry":
                box = np.asarray(node.mesh.aabb, dtype=np.float64)
                corners = np.array([[box[i, 0], box[j, 1], box[k, 2]]
                                    for i in (0, 1) for j in (0, 1) for k in (0, 1)])
                pts = corners @ m[:3, :3].T + m[:3, 3]
                if np.all(np.isfinite(pts)):
                    los.append(pts.min(axis=0))
                    his.append(pts.max(axis=0))
            return True

        def post(self, node, path):
            self.m.pop()

    starts = [(scene.root.id,)] if under is None else [tuple(p) for p in under if p]
    for path in starts:
        try:
            nodes = [scene.find(nid) for nid in path]
        except (KeyError, ValueError):
            continue
        if not all(n.visible for n in nodes[:-1]):
            continue
        world = np.eye(4)
        for n in nodes[:-1]:
            if local(n) is not None:
                world = world @ local(n)
        traverse(nodes[-1], _V(world), drawn_only=True)
    if not los:
        return None
    return np.array([np.min(los, axis=0), np.max(his, axis=0)])


def mip_level_count(scene, max_size: int | None = None) -> int:
    """The most texture levels any texture drawn in ``scene`` has: what the mip-level debug
    view (View > Texture debug > levels) can tint, so its legend shows levels 0 .. n-1.

    Counted over the enabled Texture nodes in drawn subtrees and the own textures of drawn
    geometries, as the renderer uploads them: a mipmapped texture (a ``*_mipmap_*`` minifying
    filter) has every ``gluBuild2DMipmaps`` level of its image (scaled to ``max_size``,
    ``GL_MAX_TEXTURE_SIZE``, first): 7 for 64x64, 11 for 1024x1024; any other has level 0 only.
    0 when nothing drawn has a texture.
    """
    from .imaging import level_sizes
    from .scene.traversal import Visitor, traverse

    found = []

    class _V(Visitor):
        def pre(self, node, path):
            if node.kind == "texture":
                found.append(node)
            elif node.kind == "geometry" and getattr(node, "texture", None) is not None:
                found.append(node.texture)
            return True

    traverse(scene.root, _V(), drawn_only=True)
    most = 0
    for tex in found:
        if not tex.enabled:
            continue
        if "mipmap" not in tex.min_filter:
            most = max(most, 1)
            continue
        img = tex.resolve()  # (cached: decoded once per image)
        w, h = img.width, img.height
        if max_size and max(w, h) > max_size:  # as imaging.fit_max_size scales it
            f = max_size / max(w, h)
            w, h = min(max_size, max(1, round(w * f))), min(max_size, max(1, round(h * f)))
        most = max(most, len(level_sizes(w, h, max_size)))
    return most
