"""Hidden-surface removal without a z-buffer: the painter's algorithm (the course's 2.6.1).

``PainterPass`` replaces the main pass when the user picks ``depth_sort`` or ``bsp`` as the
hidden-surface method.  It paints every triangle of the scene with the depth test off, far to
near, so that what is drawn last is what shows:

* ``depth_sort``: the simple painter's algorithm of figure 2.12 (left): triangles sorted each
  frame by the eye-space depth of their centroid.  Where no single plane separates two
  polygons (figure 2.12 right: three polygons that overlap in a cycle) some pixels come out
  wrong, as the course says they must.
* ``bsp``: the course's ``Draw_BSP_Tree`` order: a BSP tree of the scene's polygons in world
  space (``renderer.spatial.bsp``), built once per arrangement of the scene, split where a
  polygon spans a partition plane, traversed back to front from the eye every frame.  Cyclic
  overlaps come out right.

Shading is exactly the main pass's: every triangle is drawn by its own draw group's program,
material, texture and lights.  Each group's triangles are copied once into a ``PainterBuffers``
(three vertices per triangle, in the instance's own coordinates, each vertex with its
instance's row of instance data), so a run of consecutive triangles of one group in the paint
order is one draw call whichever instances they belong to; the order itself is one index buffer
uploaded per frame.  BSP fragments are mapped back into their instance's coordinates, so
object-linear texture coordinates and normal matrices work as in the main pass.  Lines and
points are painted first (the painter has no depth to test them against).
"""

from __future__ import annotations

import ctypes
import itertools
from dataclasses import dataclass
from time import perf_counter

import numpy as np
from OpenGL import GL

from .. import math as fm
from .passes import Frame, MainPass, Pass, bind_group, group_inputs

__all__ = ["PainterPass", "PainterModel", "HIDDEN_SURFACE", "BSP_POLYGON_LIMIT", "eye_point"]

HIDDEN_SURFACE = ("zbuffer", "depth_sort", "bsp")
_painter_ids = itertools.count(1)
BSP_POLYGON_LIMIT = 20_000  # a BSP of more polygons than this takes too long to build in a frame
# the strategy the painter's BSP is built with: few splits and a shallow tree (the course's first
# polygon splits S1's cubes 14 times over; the BSP dock builds with any strategy to compare)
PAINT_STRATEGY = "mixed"


def eye_point(view: np.ndarray, projection: np.ndarray, scene=None) -> np.ndarray:
    """The eye in world coordinates; for an orthographic projection a point far behind the
    view plane on the view axis (every ray is parallel, the order depends on the direction
    only), far beyond the scene's bounds."""
    inv = fm.invert(np.asarray(view, dtype=np.float64))
    eye = inv[:3, 3].copy()
    p = np.asarray(projection, dtype=np.float64)
    if abs(p[3, 3]) > 1e-12 or abs(p[3, 2]) < 1e-12:  # orthographic
        back = inv[:3, 2] / np.linalg.norm(inv[:3, 2])  # the eye's +z axis in world
        reach = 1.0
        b = scene.bounds() if scene is not None else None
        if b is not None and np.all(np.isfinite(b)):
            reach = float(np.linalg.norm(b[1] - b[0]) + np.linalg.norm(np.mean(b, axis=0) - eye))
        eye = eye + back * 1e6 * max(reach, 1.0)
    return eye


@dataclass
class _Slot:
    group: object  # the DrawGroup
    arrays: dict  # per-vertex positions (and normals, uvs, colors), in the instance's own space
    rows: np.ndarray  # the instance data row of each vertex


class PainterModel:
    """The triangles of a render list, ready to be painted in any order (no GL here).

    ``slots`` are the triangle draw groups; ``tri_slot[t]``, ``tri_local[t]`` say which slot
    triangle ``t`` is drawn by and where its three vertices are in that slot's arrays;
    ``tri_world`` (T, 3, 3) holds its world corners, ``tri_instance`` its WorldCache instance;
    ``poly_tris`` (CSR ``poly_offsets``) the triangles of each BSP polygon, when built from one."""

    def __init__(self, slots, tri_slot, tri_local, tri_world, tri_instance, poly_offsets=None):
        self.slots = slots
        self.tri_slot, self.tri_local = tri_slot, tri_local
        self.tri_world, self.tri_instance = tri_world, tri_instance
        self.poly_offsets = poly_offsets
        self.tree = None  # the BSP tree, for mode bsp
        self.soup = None  # the polygons (a BSP's fragments for mode bsp)
        self.centroids = tri_world.mean(axis=1) if len(tri_world) else np.zeros((0, 3))

    @property
    def triangle_count(self) -> int:
        return len(self.tri_slot)

    # from a polygon soup (renderer.spatial.polygons) -------------------------------------------
    @classmethod
    def from_soup(cls, soup, groups, world: np.ndarray, tree=None) -> PainterModel:
        """Each polygon of ``soup`` (world space; a BSP tree's fragments when ``tree`` is
        given) drawn by the draw group of the instance it came from, mapped back into that
        instance's coordinates; polygons of instances no group draws are left out."""
        n_inst = len(world)
        group_of = np.full(n_inst, -1, dtype=np.int64)  # instance -> triangle group index
        row_of = np.zeros(n_inst, dtype=np.int64)  # instance -> its row in that group
        tri_groups = []
        for g in groups:
            if g.mesh.mode == "triangles" and g.mesh.triangle_count and g.instances:
                inst = np.asarray(g.instances, dtype=np.int64)
                group_of[inst] = len(tri_groups)
                row_of[inst] = np.arange(len(inst))
                tri_groups.append(g)
        tris, tri_poly = tree.triangulate() if tree is not None else soup.triangulate()
        tris = np.asarray(tris, dtype=np.int64).reshape(-1, 3)
        tri_poly = np.asarray(tri_poly, dtype=np.int64)
        owner = np.asarray(soup.owner, dtype=np.int64)[tri_poly]
        ok = (owner >= 0) & (owner < n_inst)
        keep = ok & (group_of[np.where(ok, owner, 0)] >= 0)
        tris, tri_poly, owner = tris[keep], tri_poly[keep], owner[keep]
        gidx, rowi = group_of[owner], row_of[owner]
        # the soup turned mirrored instances' corners round (its planes face outwards); the
        # GPU draws them through the mirroring matrix, as the main pass does, so turn them back
        mirrored = np.linalg.det(world[owner][:, :3, :3]) < 0
        tris[mirrored] = tris[mirrored][:, [0, 2, 1]]
        pos = np.asarray(soup.positions, dtype=np.float64)
        attrs = {name: soup.attributes[:, a:b] for name, (a, b) in soup.layout.items()}
        slots = []
        tslot = np.empty(len(tris), dtype=np.int64)
        tlocal = np.empty(len(tris), dtype=np.int64)
        for gi, g in enumerate(tri_groups):
            sel = np.flatnonzero(gidx == gi)
            if not len(sel):
                continue
            vid = tris[sel].ravel()  # (3n,)
            vinst = np.repeat(np.asarray(g.instances, dtype=np.int64)[rowi[sel]], 3)
            w = world[vinst]  # (3n, 4, 4)
            if "object" in attrs:  # the mesh-space position, interpolated where split
                local = attrs["object"][vid]
            else:
                inv = np.linalg.pinv(w)  # (a flattened instance draws nothing either way)
                local = np.einsum("nij,nj->ni", inv[:, :3, :3], pos[vid]) + inv[:, :3, 3]
            arrays = {"positions": local}
            mesh = _mesh_arrays(g.mesh)
            if "normals" in mesh and "normal" in attrs:
                n = np.einsum("nji,nj->ni", w[:, :3, :3], attrs["normal"][vid])  # W^T n
                arrays["normals"] = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
            for name, key in (("uvs", "uv"), ("colors", "color")):
                if name in mesh and key in attrs:
                    arrays[name] = attrs[key][vid]
            rows = np.repeat(g.instance_data(world, with_normals=True)[rowi[sel]], 3, axis=0)
            tslot[sel] = len(slots)
            tlocal[sel] = np.arange(len(sel))
            slots.append(_Slot(g, arrays, rows))
        tworld = pos[tris] if len(tris) else np.zeros((0, 3, 3))
        # the triangles of each polygon, contiguous (CSR over the soup's polygons)
        order = np.argsort(tri_poly, kind="stable")
        counts = np.bincount(tri_poly, minlength=soup.polygon_count)
        model = cls(slots, tslot[order], tlocal[order], tworld[order], owner[order],
                    np.concatenate([[0], np.cumsum(counts)]))
        model.soup, model.tree = soup, tree
        return model

    # per frame ----------------------------------------------------------------------------
    def depth_order(self, view: np.ndarray) -> np.ndarray:
        """Triangles of the polygons sorted far to near by their centroids' eye depth
        (``renderer.spatial.polygons.depth_sort``: whole polygons, as the course sorts)."""
        from ..spatial.polygons import depth_sort

        return self.triangles_of(depth_sort(self.soup, view))

    def bsp_order(self, eye: np.ndarray) -> np.ndarray:
        """Triangles in the tree's back-to-front polygon order from ``eye``."""
        return self.triangles_of(self.tree.back_to_front(eye))

    def triangles_of(self, polygons) -> np.ndarray:
        """The triangles drawing ``polygons`` in that order."""
        polys = np.asarray(polygons, dtype=np.int64)
        lo, hi = self.poly_offsets[polys], self.poly_offsets[polys + 1]
        n = hi - lo
        total = int(n.sum())
        if not total:
            return np.zeros(0, dtype=np.int64)
        starts = np.repeat(lo - np.concatenate([[0], np.cumsum(n)[:-1]]), n)
        return starts + np.arange(total)


def _mesh_arrays(m) -> dict:
    out = {"positions": m.positions}
    for name in ("normals", "uvs", "colors"):
        a = getattr(m, name)
        if a is not None:
            out[name] = a
    return out


class PainterPass(Pass):
    """Paint the render list far to near with the depth test off (``mode``: depth_sort or bsp).

    ``model_for(frame)`` builds (and keeps, until the render list, a matrix or a feature field
    changes) the painter's copy of the scene: its polygon soup (``renderer.spatial.polygons``)
    and, for bsp, a BSP tree of it (``renderer.spatial.bsp``, strategy ``PAINT_STRATEGY``).
    ``last_order`` is the triangle order of the last frame, for tests."""

    def __init__(self, mode: str):
        if mode not in HIDDEN_SURFACE[1:]:
            raise ValueError(f"painter mode must be depth_sort or bsp, got {mode!r}")
        self.name = f"painter ({mode})"
        self.mode = mode
        self._model_key = None
        self.model: PainterModel | None = None
        self.last_order = np.zeros(0, dtype=np.int64)
        self.main = MainPass()
        self._failed = None  # (model key, message) of a model that could not be built
        self.slot_key = next(_painter_ids)  # its buffers in the GPU cache: (slot_key, slot)
        self.last_used = 0.0  # perf_counter() of the last frame it painted

    def model_for(self, frame: Frame) -> PainterModel:
        rl, cache = frame.render_list, frame.cache
        key = (frame.scene.serial, rl.serial, cache.world_version, frame.scene.state_version)
        if self._failed is not None and self._failed[0] == key:
            raise ValueError(self._failed[1])
        if key != self._model_key or self.model is None:
            from ..spatial.polygons import soup_from_scene

            soup = soup_from_scene(frame.scene)
            if self.mode == "depth_sort":
                self.model = PainterModel.from_soup(soup, rl.groups, cache.world)
            else:
                from ..spatial.bsp import build_bsp

                if soup.polygon_count > BSP_POLYGON_LIMIT:
                    self._failed = (key, (
                        f"BSP painter: the scene has {soup.polygon_count:,} polygons, more than "
                        f"the {BSP_POLYGON_LIMIT:,} a BSP can be built from while drawing; use "
                        "the z-buffer or the depth sort"))
                    raise ValueError(self._failed[1])
                tree = build_bsp(soup, strategy=PAINT_STRATEGY)
                self.model = PainterModel.from_soup(tree.polygons, rl.groups, cache.world, tree)
            self._model_key = key
            self._uploaded = None
        return self.model

    def run(self, frame: Frame) -> None:
        self.last_used = perf_counter()
        model = self.model_for(frame)
        # lines and points first: the painter has nothing to order them against
        flat = [g for g in frame.render_list.groups if g.mesh.mode != "triangles"]
        if flat:
            self.main.run(frame, flat)
        if not model.triangle_count:
            return
        gpu = frame.gpu
        if self._uploaded != self._model_key:
            for s, slot in enumerate(model.slots):
                gpu.painter((self.slot_key, s)).upload(slot.arrays, slot.rows, slot.group.program.layout)
            gpu.drop_painters(self.slot_key, keep=len(model.slots))
            self._uploaded = self._model_key
        if self.mode == "depth_sort":
            order = model.depth_order(frame.view)
        else:
            order = model.bsp_order(eye_point(frame.view, frame.projection, frame.scene))
        self.last_order = order
        if not len(order):
            return
        marks = frame.marks if frame.marking else {}
        tri_slot = model.tri_slot[order]
        tri_sel = self._selected_triangles(model, order, frame) if marks else np.zeros(len(order), bool)
        run_key = tri_slot * 2 + tri_sel
        starts = np.concatenate([[0], np.flatnonzero(np.diff(run_key)) + 1])
        ends = np.concatenate([starts[1:], [len(order)]])
        local = model.tri_local[order]
        indices = (local[:, None] * 3 + np.arange(3)).astype(np.uint32).ravel()
        ebo = gpu.painter_order(indices)
        # the depth test on but always passing: the order alone decides what shows, and the last
        # fragment painted at a pixel (the one seen) leaves its depth for the overlays drawn
        # afterwards and for the depth view
        GL.glDepthFunc(GL.GL_ALWAYS)
        current, holds, textured = None, {}, None
        stats = frame.stats
        for a, b in zip(starts, ends, strict=True):
            s = int(tri_slot[a])
            g = model.slots[s].group
            prog = frame.programs.get(g.frame_program(frame.world_space))
            inputs = group_inputs(g)  # a run of a group already bound sets nothing again
            bind = holds.get(prog.id) != inputs or (g.texture is not None and textured != inputs)
            current = bind_group(frame, g, current, bind, depth_test=True)
            holds[prog.id] = inputs
            textured = inputs if g.texture is not None else textured
            GL.glBindVertexArray(gpu.painter((self.slot_key, s)).vao)
            GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, ebo)
            if frame.marking:
                GL.glStencilFunc(GL.GL_ALWAYS, int(tri_sel[a]), 0xFF)
            GL.glDrawElements(GL.GL_TRIANGLES, int(3 * (b - a)), GL.GL_UNSIGNED_INT,
                              ctypes.c_void_p(int(3 * a * 4)))
            stats.draw_calls += 1
        GL.glDepthFunc(GL.GL_LEQUAL)
        stats.triangles += len(order)
        stats.instances += sum(len(s.group.instances) for s in model.slots)
        GL.glBindVertexArray(0)
        GL.glUseProgram(0)

    @staticmethod
    def _selected_triangles(model, order, frame) -> np.ndarray:
        sel = set()
        for g in frame.render_list.groups:
            m = frame.marks.get(id(g))
            if m is None:
                continue
            o, k = m
            rows = np.arange(len(g.instances)) if o is None else np.asarray(o)[:k]
            sel.update(int(g.instances[int(r)]) for r in rows[:k])
        if not sel:
            return np.zeros(len(order), dtype=bool)
        return np.isin(model.tri_instance[order], np.fromiter(sel, dtype=np.int64))
