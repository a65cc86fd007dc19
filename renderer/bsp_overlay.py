"""What the BSP tree panel draws in the viewport, as a small overlay scene (no Qt here).

The viewport draws each of its ``extra_overlays`` unlit after the grid, without clearing.
``BSPOverlay.planes_or_none``, ``fill_or_none`` and ``highlight_or_none`` are three such
callables (registered in that order, so that the highlight is drawn over the planes and its
outline over its fill, whatever order the renderer sorts one scene's draws in): each returns
``None`` while it has nothing to show, otherwise a small ``Scene``:

- the partition planes (``show_planes``): every node's plane clipped to the box and to the
  node's cell (``BSPTree.partition_planes``), down to ``max_depth``, each outline coloured by
  its node's depth (root red, through yellow and green, to blue at the deepest level shown);
  depth-tested, so the model hides the planes behind it.  Outlines only: the renderer has no
  blending yet, and an opaque fill would hide the model.
- the highlighted node (``set_highlight``): its coincident polygons filled in gold and outlined
  in bright yellow (a face of a fine mesh is small: the fill makes it findable), its partition
  plane clipped to its cell (the half-space boundary) in cyan, and an arrow along
  the plane's normal from the middle of that outline into the node's front half-space; drawn
  with the depth test off, so that a node inside the model still shows.

The box is the polygons' own box (``tree_box``), padded so that a plane lying on a face of the
box (a polygon on the scene's outside) is still cut to a polygon.  For the whole scene that is
the scene's box; for a subtree, the subtree's.  The planes are clipped per tree and box to the
depth shown (all of a deep tree takes about a second) and cached, so a shallower depth is a
filter; one node's cell is clipped on its own (``cell_polygon``, one small clip per ancestor),
which is what a hover needs.

``visibility_runs`` and ``node_text`` are what the panel lists: the runs of the front-to-back
order as ``BSPTree.object_order`` gives them, with the split pieces marked; a node's one-line
label and its tooltip.

``scene_soup`` gives the input of a build: the whole scene's polygons, or those of one selected
path (one instance of a shared node, not every place it appears).  It checks first that some
drawn triangle geometry is there, so that the refusal names what has none.
"""

from __future__ import annotations

import numpy as np

from renderer.geometry import MeshData
from renderer.scene import Geometry, Group, RenderState, Scene

__all__ = ["BSPOverlay", "tree_box", "clip_convex", "cell_polygon", "plane_outlines",
           "node_highlight", "fans", "depth_colours", "scene_soup", "loops_lines",
           "visibility_runs", "node_text", "POLYGON_COLOUR", "FILL_COLOUR",
           "HALFSPACE_COLOUR"]

POLYGON_COLOUR = (1.0, 1.0, 0.1, 1.0)
FILL_COLOUR = (0.85, 0.7, 0.1, 1.0)
HALFSPACE_COLOUR = (0.1, 0.95, 1.0, 1.0)
PAD = 0.02  # of the box's diagonal, on every side


def tree_box(tree, pad: float = PAD) -> np.ndarray:
    """``(2, 3)`` box of the tree's polygons, padded by ``pad`` of its diagonal (at least a
    small absolute margin, so a flat scene still has a box with volume)."""
    pos = tree.polygons.positions
    if len(pos) == 0:
        raise ValueError("BSP overlay: the tree has no polygons, so no box")
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    m = max(pad * float(np.linalg.norm(hi - lo)), 1e-6)
    return np.array([lo - m, hi + m])


def clip_convex(corners, plane, eps: float = 0.0) -> np.ndarray:
    """The part of convex polygon ``corners`` ``(k, 3)`` where ``plane`` ``(a, b, c, d)`` gives
    ``a x + b y + c z + d >= 0`` (Sutherland-Hodgman against one plane); ``(0, 3)`` if none."""
    p = np.asarray(corners, dtype=np.float64).reshape(-1, 3)
    pl = np.asarray(plane, dtype=np.float64).reshape(4)
    if len(p) == 0:
        return p
    s = p @ pl[:3] + pl[3]
    s[np.abs(s) <= eps] = 0.0
    if (s >= 0).all():
        return p
    if (s <= 0).all():
        return np.zeros((0, 3))
    out = []
    k = len(p)
    for i in range(k):
        j = (i + 1) % k
        if s[i] >= 0:
            out.append(p[i])
        if (s[i] > 0 > s[j]) or (s[i] < 0 < s[j]):
            t = s[i] / (s[i] - s[j])
            out.append(p[i] + t * (p[j] - p[i]))
    return np.array(out) if len(out) >= 3 else np.zeros((0, 3))


def _box_planes(lo, hi):
    out = []
    for k in range(3):
        e = np.eye(3)[k]
        out.append(np.r_[e, -lo[k]])
        out.append(np.r_[-e, hi[k]])
    return out


def cell_polygon(tree, node: int, lo, hi) -> np.ndarray:
    """Node ``node``'s partition plane clipped to the box ``lo..hi`` and to its cell (the front
    or back half-space of every ancestor, whichever side the node is on): ``(k, 3)`` corners,
    or ``(0, 3)`` where nothing of the plane is left."""
    if not 0 <= int(node) < tree.node_count:
        raise ValueError(f"BSP overlay: node {node!r} out of range for {tree.node_count} nodes")
    lo = np.asarray(lo, dtype=np.float64).reshape(3)
    hi = np.asarray(hi, dtype=np.float64).reshape(3)
    pl = tree.plane[node]
    n, d = pl[:3], pl[3]
    centre = (lo + hi) / 2
    r = max(float(np.linalg.norm(hi - lo)), 1e-9)
    c = centre - (n @ centre + d) * n
    u = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    poly = np.array([c + r * (a * u + b * v) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    eps = tree.eps
    for bp in _box_planes(lo, hi):
        poly = clip_convex(poly, bp, eps)
    child = int(node)
    parent = int(tree.parent[child])
    while parent >= 0 and len(poly):
        sign = 1.0 if int(tree.front[parent]) == child else -1.0
        poly = clip_convex(poly, sign * tree.plane[parent], eps)
        child, parent = parent, int(tree.parent[parent])
    return poly


def plane_outlines(tree, lo, hi, max_depth: int | None = None, cache: dict | None = None):
    """``[(corners, depth, node), ...]``: ``tree.partition_planes(lo, hi)`` down to
    ``max_depth`` (all levels for None).  ``cache`` (a dict) keeps the clip between calls for
    the same tree and box: a request no deeper than one already clipped is a filter of it."""
    key = (id(tree), tuple(np.round(np.ravel([lo, hi]), 12)))
    deep = np.inf if max_depth is None else int(max_depth)
    if cache is not None and cache.get("key") == key and cache["depth"] >= deep:
        planes = cache["planes"]
    else:
        planes = tree.partition_planes(lo, hi, max_depth=max_depth)
        if cache is not None:
            cache.clear()
            cache.update(key=key, planes=planes, tree=tree, depth=deep)
    return [p for p in planes if p[1] <= deep]


def depth_colours(depths, max_depth: int) -> np.ndarray:
    """``(n, 4)`` RGBA per depth: a hue ramp from red (the root, depth 0) to blue at
    ``max_depth`` (and beyond)."""
    t = np.clip(np.asarray(depths, dtype=np.float64) / max(int(max_depth), 1), 0.0, 1.0)
    h = (2.0 / 3.0) * t * 6.0  # hue 0 (red) .. 240 degrees (blue), in sixths
    x = 1.0 - np.abs(h % 2.0 - 1.0)
    sector = np.minimum(h.astype(int), 5)
    rgb = np.zeros((len(t), 3))
    table = [(1, x, 0), (x, 1, 0), (0, 1, x), (0, x, 1), (x, 0, 1), (1, 0, x)]
    for s, (r, g, b) in enumerate(table):
        m = sector == s
        for k, ch in enumerate((r, g, b)):
            rgb[m, k] = ch[m] if isinstance(ch, np.ndarray) else ch
    return np.column_stack([rgb, np.ones(len(t))])


def loops_lines(loops, colours, name: str) -> MeshData | None:
    """Closed outlines of polygons ``loops`` (each ``(k, 3)``) as one line mesh, polygon ``i``
    in ``colours[i]``; None when there is no loop."""
    loops = [np.asarray(lp, dtype=np.float64).reshape(-1, 3) for lp in loops]
    keep = [i for i, lp in enumerate(loops) if len(lp) >= 2]
    if not keep:
        return None
    pos, col, edges = [], [], []
    base = 0
    for i in keep:
        lp = loops[i]
        k = len(lp)
        pos.append(lp)
        col.append(np.repeat(np.asarray(colours[i], dtype=np.float64)[None], k, axis=0))
        a = base + np.arange(k)
        edges.append(np.column_stack([a, base + (np.arange(k) + 1) % k]))
        base += k
    return MeshData(np.concatenate(pos), np.concatenate(edges), colors=np.concatenate(col),
                    mode="lines", name=name)


def fans(loops, colour) -> MeshData:
    """Convex polygons ``loops`` (each ``(k, 3)``, at least one) as one triangle mesh of fans,
    every vertex ``colour``."""
    pos, tris, base = [], [], 0
    for lp in loops:
        lp = np.asarray(lp, dtype=np.float64).reshape(-1, 3)
        k = len(lp)
        pos.append(lp)
        tris += [(base, base + j, base + j + 1) for j in range(1, k - 1)]
        base += k
    p = np.concatenate(pos)
    return MeshData(p, np.array(tris, dtype=np.int64).reshape(-1, 3),
                    colors=np.repeat([colour], len(p), 0), name="bsp fill")


def node_highlight(tree, node: int, lo, hi) -> dict:
    """What the overlay draws for node ``node``: ``polygons`` (the corners of each of its
    coincident fragments), ``cell`` (its plane clipped to its cell and the box) and ``arrow``
    (``(start, tip)`` along the plane's normal, into the front half-space, from the middle of
    the cell outline, or of the node's polygons when the cell is empty)."""
    frags = range(int(tree.node_offsets[node]), int(tree.node_offsets[node + 1]))
    polys = [np.asarray(tree.polygons.corners(f), dtype=np.float64) for f in frags]
    cell = cell_polygon(tree, node, lo, hi)
    n = tree.plane[node, :3]
    if len(cell):
        start = cell.mean(axis=0)
    elif polys:
        start = np.concatenate(polys).mean(axis=0)
    else:
        start = None
    size = float(np.linalg.norm(np.subtract(hi, lo)))
    arrow = None if start is None else (start, start + 0.15 * size * n)
    return dict(polygons=polys, cell=cell, arrow=arrow)


def _arrow_lines(start, tip, normal) -> tuple[np.ndarray, np.ndarray]:
    """A shaft and a four-barbed head, as line-segment positions and edges."""
    axis = tip - start
    length = float(np.linalg.norm(axis))
    u = np.cross(normal, [1.0, 0, 0] if abs(normal[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    back = tip - 0.25 * axis
    barbs = [back + 0.12 * length * w for w in (u, -u, v, -v)]
    pos = np.array([start, tip, *barbs])
    edges = np.array([(0, 1), (1, 2), (1, 3), (1, 4), (1, 5)])
    return pos, edges


def _drawn_triangles(cache, lo: int, hi: int) -> bool:
    """Whether any drawn triangle geometry lies in instances ``lo..hi``."""
    from renderer.spatial.visibility import visibility

    vis = visibility(cache)
    for i in range(lo, hi):
        nd = cache.nodes[i]
        if (vis[i] and nd.kind == "geometry" and nd.mesh.mode == "triangles"
                and nd.mesh.triangle_count > 0):
            return True
    return False


def scene_soup(scene, path=None):
    """The polygon soup a BSP is built from: the whole scene's (``path`` None), or that of one
    selected ``path`` (node ids from the root), keeping only the geometry instances below that
    path (a shared node has other instances elsewhere).  ``ValueError`` (one line) when nothing
    is selected or there is no drawn polygon to build from."""
    from renderer.overlay import instance_of
    from renderer.spatial.polygons import PolygonSoup, csr_take, soup_from_scene

    cache = scene.cache
    cache.update()
    if path is None:
        if not _drawn_triangles(cache, 0, len(cache.nodes)):
            raise ValueError("BSP: the scene has no polygons to build from (no visible "
                             "triangle geometry)")
        return soup_from_scene(scene)
    if not path:
        raise ValueError("BSP of the selected subtree: nothing is selected")
    node = scene.find(path[-1])
    i = instance_of(cache, tuple(path))
    if i is None:
        raise ValueError(f"BSP of the selected subtree: {node.name!r} is not drawn there")
    if not _drawn_triangles(cache, i, int(cache.end[i])):
        raise ValueError(f"BSP: the selected subtree ({node.name}) has no polygons to build "
                         "from (no visible triangle geometry)")
    soup = soup_from_scene(scene, root=node)
    keep = np.flatnonzero((soup.owner >= i) & (soup.owner < int(cache.end[i])))
    if len(keep) == soup.polygon_count:
        return soup
    off, idx = csr_take(soup.offsets, soup.indices, keep)
    return PolygonSoup.from_arrays(soup.positions, off, idx, soup.attributes, soup.owner[keep],
                                   soup.source[keep], None, soup.layout, soup.plane[keep])


# what the panel lists (no Qt, so tested without a window) ----------------------------------
def visibility_runs(tree, eye):
    """``(owners, split)``: the owners of the runs of ``tree.front_to_back(eye)`` as
    ``tree.object_order(eye)`` lists them, and for each run whether it holds a piece of a
    polygon the build split (the course's E*)."""
    order = tree.front_to_back(eye)
    if len(order) == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=bool)
    owner = tree.polygons.owner[order]
    origin = tree.polygons.origin[order]
    brk = np.r_[True, (owner[1:] != owner[:-1]) | (origin[1:] == origin[:-1])]
    pieces = np.bincount(tree.polygons.origin, minlength=int(tree.polygons.origin.max()) + 1)
    is_piece = (pieces[origin] > 1).astype(np.int8)
    starts = np.flatnonzero(brk)
    return owner[brk], np.maximum.reduceat(is_piece, starts).astype(bool)


def node_text(tree, node: int, side: str, names: dict) -> tuple[str, str]:
    """An item's text (short) and tooltip (all of it) for node ``node`` of ``tree``."""
    info = tree.node_info(node)
    # (rounding noise of a plane through the origin shows as 0, not -2.9e-09)
    a, b, c, d = (0.0 if abs(x) < max(tree.eps, 1e-12) else float(x) for x in info["plane"])
    k = len(info["polygons"])
    owners = [names.get(o, f"#{o}") for o in info["owners"]]
    shown = ", ".join(owners[:2]) + (f" +{len(owners) - 2}" if len(owners) > 2 else "")
    text = (f"{side}: ({a:+.2f}, {b:+.2f}, {c:+.2f}) d={d:+.3g}, "
            f"{k} polygon{'' if k == 1 else 's'}" + (f": {shown}" if owners else ""))
    tip = (f"node {node} ({side}), depth {info['depth']}\nplane n = ({a:+.4g}, {b:+.4g}, "
           f"{c:+.4g}), d = {d:+.4g}: {a:+.4g}x {b:+.4g}y {c:+.4g}z "
           f"{d:+.4g} = 0 (front: positive side)\n{k} coincident polygon{'' if k == 1 else 's'}"
           + (f" of {', '.join(owners)}" if owners else "")
           + f"\n{info['subtree_polygons']} polygons in its subtree")
    return text, tip



class BSPOverlay:
    """The overlay scene of one BSP tree: partition planes and a highlighted node."""

    def __init__(self):
        # two scenes, drawn one after the other: the highlight over the planes, whatever order
        # the renderer sorts one scene's draws in
        self.planes_scene = Scene(Group("bsp planes"))
        self.fill_scene = Scene(Group("bsp highlight fill"))
        self.highlight_scene = Scene(Group("bsp highlight"))
        for sc in (self.planes_scene, self.fill_scene, self.highlight_scene):
            sc.settings.set_fields(lighting=False)
        self.fill_group = self.fill_scene.root.add_child(
            RenderState("bsp fill", depth_test=False, cull="none"))
        self.planes_group = self.planes_scene.root.add_child(
            RenderState("bsp planes", line_width=1.5))
        self.highlight_group = self.highlight_scene.root.add_child(
            RenderState("bsp highlight", line_width=3.0, depth_test=False))
        self.tree = None
        self.box = None
        self.show_planes = False
        self.max_depth = 8
        self.highlight: int | None = None
        self.planes_shown: list = []  # [(corners, depth, node)] drawn now
        self.highlight_shown: dict | None = None
        self._cache: dict = {}

    # state ----------------------------------------------------------------------------------
    def set_tree(self, tree, box=None) -> None:
        """A new tree (or None); ``box`` defaults to ``tree_box(tree)``."""
        self.tree = tree
        self.box = None if tree is None or tree.node_count == 0 else (
            np.asarray(box, dtype=np.float64) if box is not None else tree_box(tree))
        self.highlight = None
        self._cache.clear()
        self._rebuild_planes()
        self._rebuild_highlight()

    def set_planes(self, on: bool, max_depth: int | None = None) -> None:
        if max_depth is not None:
            if not 0 <= int(max_depth) <= 1_000_000:
                raise ValueError(f"BSP overlay max depth must be 0 or more, not {max_depth!r}")
            self.max_depth = int(max_depth)
        self.show_planes = bool(on)
        self._rebuild_planes()

    def set_highlight(self, node: int | None) -> None:
        if node is not None and self.tree is not None and not 0 <= int(node) < self.tree.node_count:
            raise ValueError(f"BSP overlay: node {node!r} out of range")
        if node == self.highlight:
            return
        self.highlight = None if node is None else int(node)
        self._rebuild_highlight()

    def planes_or_none(self):
        """For ``Viewport.extra_overlays``: the planes' scene while it shows some, else None."""
        return self.planes_scene if self.planes_shown else None

    def fill_or_none(self):
        """For ``Viewport.extra_overlays`` (after the planes): the node's polygons filled."""
        return self.fill_scene if self.highlight_shown and self.highlight_shown["polygons"] else None

    def highlight_or_none(self):
        """For ``Viewport.extra_overlays`` (after the planes): the highlighted node, or None."""
        return self.highlight_scene if self.highlight_shown else None

    # geometry -------------------------------------------------------------------------------
    @staticmethod
    def _clear(group) -> None:
        for c in list(group.children):
            group.remove_child(c)

    def _rebuild_planes(self) -> None:
        self._clear(self.planes_group)
        self.planes_shown = []
        if not self.show_planes or self.tree is None or self.box is None:
            return
        planes = plane_outlines(self.tree, *self.box, self.max_depth, self._cache)
        self.planes_shown = planes
        if not planes:
            return
        deepest = min(self.max_depth, max(p[1] for p in planes))
        cols = depth_colours([p[1] for p in planes], deepest)
        mesh = loops_lines([p[0] for p in planes], cols, "bsp planes")
        self.planes_group.add_child(Geometry(mesh=mesh, name="partition planes"))

    def _rebuild_highlight(self) -> None:
        self._clear(self.highlight_group)
        self._clear(self.fill_group)
        self.highlight_shown = None
        if self.highlight is None or self.tree is None or self.box is None:
            return
        h = node_highlight(self.tree, self.highlight, *self.box)
        self.highlight_shown = h
        loops = list(h["polygons"])
        cols = [POLYGON_COLOUR] * len(loops)
        if len(h["cell"]):
            loops.append(h["cell"])
            cols.append(HALFSPACE_COLOUR)
        if h["polygons"]:
            self.fill_group.add_child(Geometry(mesh=fans(h["polygons"], FILL_COLOUR),
                                               name="bsp fill"))
        mesh = loops_lines(loops, cols, "bsp node")
        if mesh is not None:
            self.highlight_group.add_child(Geometry(mesh=mesh, name="bsp node"))
        if h["arrow"] is not None:
            pos, edges = _arrow_lines(*h["arrow"], self.tree.plane[self.highlight, :3])
            arrow = MeshData(pos, edges, colors=np.repeat([HALFSPACE_COLOUR], len(pos), 0),
                             mode="lines", name="bsp front")
            self.highlight_group.add_child(Geometry(mesh=arrow, name="front side"))
