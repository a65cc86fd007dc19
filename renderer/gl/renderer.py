"""``Renderer``: draws a scene into whatever framebuffer is bound, with OpenGL 3.3 core.

One frame: refresh world matrices (dirty subtrees only) -> rebuild the render list if the
scene's topology or a feature field changed (a uniform-only field changes nothing here) ->
cull -> order big opaque groups nearest first (``frontorder``) -> upload the instance data
that changed -> put the lights into the lighting frame (``camera_parts``, kept while the camera
and the lights stay) -> run the passes (``renderer.gl.passes``: the main pass draws each group
instanced, each shader feature binding its own uniforms, with fixed-function state changes
only where they differ).

The viewport (Qt binds its FBO) and the offscreen tests/CLI (``renderer.offscreen`` binds its
own) call the same ``render``.  Errors: no current context or one older than 3.3 is a
``ContextError`` at construction; ``FrameStats.gl_errors`` lists anything glGetError reported.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from time import perf_counter as _clock

import numpy as np
from OpenGL import GL

from ..errors import CONTEXT_HELP, ContextError
from ..spatial.culling import cull
from ..spatial.scenebvh import scene_bvh
from .camera_parts import CameraParts, _is_rigid  # noqa: F401  (tests import it here)
from .cullset import cull_orders
from .depthview import DEPTH_VIEWS, DepthViewPass
from .features.texture import DEBUG_VIEWS
from .features.texture import stale as texture_stale
from .frontorder import eligible, front_to_back
from .glstate import StateTracker
from .outline import OutlinePass, partition
from .painter import HIDDEN_SURFACE, PainterPass
from .passes import Frame, MainPass, TransparentPass
from .program import ProgramCache
from .renderlist import build_render_list
from .resources import GpuCache

__all__ = ["Renderer", "FrameStats", "check_context"]

PAINTER_IDLE = 10.0  # seconds a painter's copies of a scene are kept once it stopped painting


@dataclass
class FrameStats:
    draw_calls: int = 0
    triangles: int = 0
    instances: int = 0
    groups: int = 0
    nodes_visited: int = 0
    rebuilt: bool = False
    uploaded_instances: int = 0
    programs: int = 0
    cpu_ms: float = 0.0
    # view-frustum culling (renderer.spatial.culling): bounding volumes tested, instances
    # skipped (whole subtrees), geometry instances and triangles not drawn, the time it took
    cull_tested: int = 0
    culled_nodes: int = 0
    culled_geometry: int = 0
    culled_triangles: int = 0
    cull_ms: float = 0.0
    animated: bool = False  # something drawn moves with ``time`` (redraw to animate)
    gl_errors: list[int] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)  # e.g. an image cut to GL_MAX_TEXTURE_SIZE


def check_context() -> str:
    """Return the GL version string, or raise ``ContextError`` if it cannot run the renderer."""
    try:
        raw = GL.glGetString(GL.GL_VERSION)
    except Exception as exc:
        raise ContextError(f"no current OpenGL context ({exc}). {CONTEXT_HELP}") from None
    if not raw:
        raise ContextError(f"no current OpenGL context. {CONTEXT_HELP}")
    version = raw.decode(errors="replace")
    renderer = (GL.glGetString(GL.GL_RENDERER) or b"?").decode(errors="replace")
    try:
        major = int(GL.glGetIntegerv(GL.GL_MAJOR_VERSION))
        minor = int(GL.glGetIntegerv(GL.GL_MINOR_VERSION))
    except Exception:
        major, minor = 2, 0
    while GL.glGetError() != GL.GL_NO_ERROR:
        pass
    if (major, minor) < (3, 3):
        raise ContextError(f"found OpenGL {version} ({renderer}). {CONTEXT_HELP}")
    return version


def _textures_stale(rl) -> bool:
    """True when a texture no longer fits the program made for it (``features.texture.stale``:
    a new image of another base format, a raw matrix that became projective): those are
    uniform-only fields unless that happens."""
    return any(g.texture is not None and texture_stale(g) for g in rl.groups)


class Renderer:
    """Draws scenes; create it (and call it) with the target GL context current."""

    def __init__(self):
        self.gl_version = check_context()
        self.programs = ProgramCache()
        self.gpu = GpuCache()
        # per scene: [weak ref, list key, RenderList, world_version uploaded, selection key,
        #             {id(group): (order, k)} of the selected instances (outline.partition),
        #             the culling result the instance buffers were last filled for,
        #             (what the nearest-first orders were made for, the orders)]
        self._lists: dict[int, list] = {}
        self._outline = None
        self._frame = 0
        self._state = StateTracker()
        self.stats = FrameStats()
        # draw the instances of big opaque groups nearest first (``renderer.gl.frontorder``:
        # the same picture, less shading); False keeps every group in its tree order
        self.front_to_back = True
        self.passes = [MainPass(), TransparentPass()]  # run in order every frame (renderer.gl.passes)
        # (scene serial, hidden_surface) -> the pass replacing main; one not used for
        # PAINTER_IDLE seconds is freed (its copies of the scene can be large)
        self._painters: dict[tuple, PainterPass] = {}
        self._depth_views = {m: DepthViewPass(m) for m in DEPTH_VIEWS[1:]}
        self._culled: dict[int, tuple] = {}  # scene serial -> (key, CullResult)
        self._camera = CameraParts()  # what a frame derives from the camera and the lights

    # the frame -------------------------------------------------------------------------------
    def render(
        self,
        scene,
        view: np.ndarray,
        projection: np.ndarray,
        clear: bool = True,
        overrides: dict | None = None,
        selected: np.ndarray | None = None,
        time: float = 0.0,
        cull_viewproj: np.ndarray | None = None,
    ) -> FrameStats:
        """Draw ``scene`` seen through ``view`` and ``projection`` into the bound framebuffer.

        ``overrides`` are display settings (polygon_mode, shading, cull, depth_test, ...,
        ``texture_debug``: off, levels, texel_ratio) that beat the scene's own for this drawing
        only; two of them choose passes: ``hidden_surface`` (zbuffer, depth_sort or bsp: the
        painter's algorithm, ``renderer.gl.painter``) and ``depth_view`` (off, raw, linear:
        the depth buffer shown instead of the colours, ``renderer.gl.depthview``).
        ``selected`` (WorldCache instance indices) marks those instances in the stencil buffer
        (1 where one is the visible surface, 0 elsewhere) for ``outline``; without it the
        stencil is not touched.  ``time`` (seconds) drives animated uniforms such as a
        texture's scroll and spin; ``FrameStats.animated`` says whether anything used it.

        Instances outside the view frustum are not drawn (``frustum_culling`` False in
        ``overrides`` turns that off); ``cull_viewproj`` culls against another camera's
        ``projection @ view`` instead of this one (the viewport's "freeze culling")."""
        t0 = _clock()
        self._frame += 1
        stats = FrameStats()
        cache = scene.cache
        cache.update()
        overrides = dict(overrides or {})
        debug = overrides.get("texture_debug", "off")
        if debug not in DEBUG_VIEWS:
            raise ValueError(f"texture_debug must be one of {', '.join(DEBUG_VIEWS)}, got {debug!r}")
        hsr = overrides.pop("hidden_surface", "zbuffer")
        if hsr not in HIDDEN_SURFACE:
            raise ValueError(f"hidden_surface must be one of {', '.join(HIDDEN_SURFACE)}, got {hsr!r}")
        culling = bool(overrides.pop("frustum_culling", True))
        depth_view = overrides.pop("depth_view", "off")
        if depth_view not in DEPTH_VIEWS:
            raise ValueError(f"depth_view must be one of {', '.join(DEPTH_VIEWS)}, got {depth_view!r}")
        ov = tuple(sorted(overrides.items()))
        key = (scene.topology_version, scene.state_version, cache.rebuilds, ov)
        entry = self._lists.get(scene.serial)
        if entry is None or entry[1] != key or _textures_stale(entry[2]):
            rl = build_render_list(scene, dict(ov))
            entry = self._lists[scene.serial] = [weakref.ref(scene), key, rl, -1, None, {}, None, None]
            self._collect()
            stats.rebuilt = True
            stats.nodes_visited = rl.nodes_visited
        self.gpu.flush()
        rl = entry[2]
        marking = selected is not None and len(selected) > 0
        sel_key = np.asarray(selected, dtype=np.int64).tobytes() if marking else None
        reorder = stats.rebuilt or entry[4] != sel_key
        if reorder:
            entry[4], entry[5] = sel_key, partition(rl.groups, selected) if marking else {}
        marks = entry[5]
        drawn_key = None
        if culling and hsr == "zbuffer":  # the painter paints everything, far to near
            vp = np.asarray(projection, dtype=np.float64) @ np.asarray(view, dtype=np.float64) \
                if cull_viewproj is None else np.asarray(cull_viewproj, dtype=np.float64)
            res = self._cull(scene, vp, stats)
            if res is not None and stats.culled_geometry:
                # (the transparent pass draws all its instances; their selection marks stay)
                marks = {**marks, **cull_orders(rl.opaque, res.drawn, marks)}
                drawn_key = np.packbits(res.drawn).tobytes()
        painting = hsr != "zbuffer"
        order_key = None
        if self.front_to_back and not painting:  # opaque instances nearest first (frontorder)
            # (which groups may be sorted follows uniform-only state too: depth_write)
            vz = np.asarray(view, dtype=np.float64)[2]
            order_key = (cache.world_version, drawn_key, sel_key, vz.tobytes(),
                         tuple(map(eligible, rl.opaque)))
            if entry[7] is None or entry[7][0] != order_key:
                orders = front_to_back(rl.opaque, cache.world, cache.world_version, view, marks)
                entry[7] = (order_key, orders)
            if entry[7][1]:
                marks = {**marks, **entry[7][1]}
        if reorder or entry[3] != cache.world_version or entry[6] != (drawn_key, painting, order_key):
            entry[3], entry[6] = cache.world_version, (drawn_key, painting, order_key)
            stats.uploaded_instances = self._upload(rl, cache, marks, painting)
        settings = {**dict(scene.settings.overrides())}
        if clear:
            cc = settings.get("clear_color", (0.0, 0.0, 0.0, 1.0))
            GL.glClearColor(*cc)
            GL.glDepthMask(GL.GL_TRUE)
            GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        GL.glDepthFunc(GL.GL_LEQUAL)
        if marking:
            GL.glStencilMask(0xFF)
            GL.glClearStencil(0)
            GL.glClear(GL.GL_STENCIL_BUFFER_BIT)
            GL.glEnable(GL.GL_STENCIL_TEST)
            GL.glStencilOp(GL.GL_KEEP, GL.GL_KEEP, GL.GL_REPLACE)
        frame = self._frame_context(scene, rl, view, projection, stats)
        frame.time = float(time)
        frame.marks, frame.marking = marks, marking
        for p in self._compose(scene, hsr, depth_view):
            try:
                p.run(frame)
            except ValueError as exc:  # a BSP too big to build while drawing: z-buffer instead
                if not isinstance(p, PainterPass):
                    raise
                stats.warnings.append(str(exc))
                for q in self.passes:  # the main and transparent passes
                    q.run(frame)
        if marking:
            GL.glDisable(GL.GL_STENCIL_TEST)
        self._state.reset()
        stats.groups = len(rl.groups)
        stats.programs = len(self.programs)
        stats.warnings += self.gpu.warnings
        self.gpu.warnings = []
        err = GL.glGetError()
        while err != GL.GL_NO_ERROR:
            stats.gl_errors.append(int(err))
            err = GL.glGetError()
        stats.cpu_ms = 1e3 * (_clock() - t0)
        self.stats = stats
        return stats

    def _cull(self, scene, viewproj: np.ndarray, stats: FrameStats):
        """The culling result for ``viewproj`` (kept while neither the camera nor the scene
        changed, so a still frame costs nothing); its counts go into ``stats``."""

        t0 = _clock()
        cache = scene.cache
        key = (scene.serial, cache.world_version, cache.rebuilds, scene.state_version, viewproj.tobytes())
        last = self._culled.get(scene.serial)
        if last is None or last[0] != key:
            bvh = scene_bvh(scene)
            try:
                res = cull(bvh, viewproj, visible=bvh.visible())
            except ValueError as exc:  # a degenerate projection: draw everything, say why
                stats.warnings.append(f"frustum culling skipped: {exc}")
                return None
            last = self._culled[scene.serial] = (key, res)
        res = last[1]
        stats.cull_tested, stats.culled_nodes = res.tested, res.culled_nodes
        stats.culled_geometry, stats.culled_triangles = res.culled_geometry, res.culled_triangles
        stats.cull_ms = 1e3 * (_clock() - t0)
        return res

    def _compose(self, scene, hidden_surface: str, depth_view: str) -> list:
        """This frame's passes: the main and transparent passes (or the painter's algorithm in
        their place), and the depth view when asked."""
        now = _clock()
        for key in [k for k, p in self._painters.items() if now - p.last_used > PAINTER_IDLE]:
            self.gpu.drop_painters(self._painters.pop(key).slot_key)
        if hidden_surface == "zbuffer":
            passes = list(self.passes)
        else:
            key = (scene.serial, hidden_surface)
            painter = self._painters.get(key)
            if painter is None:
                painter = self._painters[key] = PainterPass(hidden_surface)
            painter.last_used = now
            # the painter paints opaque and translucent polygons alike, far to near
            passes = [painter, *(p for p in self.passes if not isinstance(p, (MainPass, TransparentPass)))]
        if depth_view != "off":
            passes.append(self._depth_views[depth_view])
        return passes

    def _upload(self, rl, cache, marks, painting: bool = False) -> int:
        """Upload the instance data of each group whose matrices, instances, colours or
        selection order changed since its buffer was last filled; returns how many instances.
        (The transparent pass fills its groups' buffers back to front; the painter draws
        translucent lines and points from these buffers, so they are filled here then.)"""
        n = 0
        groups = rl.opaque + [g for g in rl.transparent if g.mesh.mode != "triangles"] if painting \
            else rl.opaque
        for g in groups:
            ib = self.gpu.instance_buffer(g)
            order = marks.get(id(g), (None, 0))[0]
            stamp = (cache.world_version, g.content_key(), None if order is None else order.tobytes())
            needs_normals = "normal" in g.program.layout
            if ib.stamp == stamp and ib.count == (len(g.instances) if order is None else len(order)):
                g.rigid = not ib.normals
                continue
            g.rigid = not needs_normals or g.rigid_normals(cache.world)
            data = g.instance_data(cache.world, with_normals=not g.rigid, rows=order)
            ib.upload(data, normals=not g.rigid, layered=bool(g.textures))
            ib.stamp = stamp
            n += len(g.instances)
        return n

    def _frame_context(self, scene, rl, view, projection, stats) -> Frame:
        cache = scene.cache
        vw = self._camera.view_parts(view, projection)
        return Frame(
            number=self._frame, scene=scene, cache=cache, render_list=rl, gpu=self.gpu,
            programs=self.programs, state=self._state, stats=stats, view=vw["view"],
            projection=vw["projection"], world_space=vw["world_space"],
            eye_lights=self._camera.lights(scene, vw, rl.lights),
            view32=vw["view32"], view_n=vw["view_n"], viewproj32=vw["viewproj32"],
            eye_pos=vw["eye_pos"], eye_dir=vw["eye_dir"], view_z=vw["view_z"])

    def outline(self, color, bounds=None, viewproj=None) -> list[int]:
        """Draw the selection outline (``renderer.gl.outline``) of what the last
        ``render(..., selected=...)`` into the bound framebuffer marked, in ``color``;
        ``bounds`` (world box of the selection) and ``viewproj`` limit it to that box on screen.
        Returns what glGetError reported (an empty list when all went well)."""
        if self._outline is None:
            self._outline = OutlinePass(self.gpu, self.programs)
        self._outline.draw(color, bounds, viewproj)
        errors = []
        err = GL.glGetError()
        while err != GL.GL_NO_ERROR:
            errors.append(int(err))
            err = GL.glGetError()
        return errors

    def _collect(self) -> None:
        """Free GL objects that no live scene's render list uses."""
        for serial in [k for k, e in self._lists.items() if e[0]() is None]:
            del self._lists[serial]
            self._culled.pop(serial, None)
        self.gpu.collect([g for e in self._lists.values() for g in e[2].groups])

    # lifetime ----------------------------------------------------------------------------------
    def release(self) -> None:
        """Free every GL object this renderer made (context current)."""
        self.gpu.release_all()
        self.programs.delete_all()
        self._lists.clear()
        self._outline = None
