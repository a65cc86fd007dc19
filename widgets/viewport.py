"""``Viewport``: a QOpenGLWidget that draws the document with Frustum's renderer.

Qt binds the widget's framebuffer before ``paintGL``; the renderer draws into whatever is bound,
exactly as in the offscreen tests.  When the scene has an active camera the viewport looks
through it (the course's own ``gluPerspective``/``gluLookAt``); the first orbit, pan or zoom
switches to the free orbit camera, starting from the same pose.  ``BINDINGS`` lists every
mouse and key binding (the Help dialog shows it).
"""

from __future__ import annotations

import time

import numpy as np
from PySide6.QtCore import QPoint, QSettings, Qt, QTimer, Signal
from PySide6.QtGui import QPainter, QSurfaceFormat
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QLabel

from renderer import math as fm
from renderer.camera import OrbitCamera
from renderer.errors import ContextError
from renderer.gl.compare import COMPARE_MODES, combine_stats, pane_projection, pane_rects, render_panes
from renderer.overlay import AXES_BOUNDS, GRID_BOUNDS, HIGHLIGHT, Overlay
from renderer.scene.texwatch import ImageWatch
from renderer.spatial import pick, ray_from_pixel
from renderer.view import drawn_bounds, mip_level_count

from .course_events import CourseEventsOverlay
from .debug_legend import TextureDebugLegend
from .image_drop import accept_copy, dropped_file, extra_files_note, set_image_of
from .pane_titles import PaneTitles

__all__ = ["Viewport", "BINDINGS", "surface_format"]

BINDINGS = [
    ("Left drag", "Orbit round the target"),
    ("Middle drag, or Shift + left drag", "Pan"),
    ("Wheel", "Zoom towards the point under the cursor"),
    ("Left click", "Select what is under the cursor (Ctrl: add or remove)"),
    ("Right click", "Reset the view (the scene's camera, or frame everything)"),
    ("F", "Frame the selection"),
    ("Home", "Frame everything"),
    ("Numpad 1 / 3 / 7 (or 1 / 3 / 7)", "Front / right / top view; with Ctrl: back / left / bottom"),
    ("Numpad 5 (or 5)", "Toggle perspective / orthographic"),
    ("Arrow keys", "Move the view (the course's xOffset / yOffset)"),
    ("A / S", "Narrow / widen the field of view by one degree (the course's keys)"),
    ("Shift + F", "Fly mode: W/S forward/back, A/D left/right, Q/E down/up, drag to look"),
    ("Esc", "Leave fly mode"),
    ("Drop an image file on a shape", "Give it its own texture with that image (undoable)"),
]


HINT_SETTING = "hints/viewport_seen"
HINT_TEXT = (
    "<b>Getting about</b><br>Left drag: orbit &nbsp;·&nbsp; Shift+drag or middle drag: pan"
    "<br>Wheel: zoom to the cursor &nbsp;·&nbsp; F / Home: frame the selection / everything"
    "<br>Click: select &nbsp;·&nbsp; F1: the CTM inspector (the matrix stack at each node)"
    "<br>Ctrl+F1: every key and mouse binding"
)


def surface_format() -> QSurfaceFormat:
    fmt = QSurfaceFormat()
    fmt.setVersion(3, 3)
    fmt.setProfile(QSurfaceFormat.CoreProfile)
    fmt.setDepthBufferSize(24)
    fmt.setStencilBufferSize(8)
    fmt.setOption(QSurfaceFormat.DeprecatedFunctions)  # not forward-compatible: wide lines work
    return fmt


class Viewport(QOpenGLWidget):
    frame_done = Signal(object)  # FrameStats
    view_changed = Signal()
    message = Signal(str)

    def __init__(self, selection, parent=None):
        super().__init__(parent)
        self.setFormat(surface_format())
        self.setFocusPolicy(Qt.StrongFocus)
        self.setMinimumSize(200, 150)
        self.selection = selection
        selection.changed.connect(self.update)
        self.camera = OrbitCamera()
        self.scene = None
        self.renderer = None
        self.error: str | None = None
        self.look_through = None  # the scene Camera we look through, or None for the free camera
        self.show_grid = True
        self.show_axes = True
        self.overrides: dict = {}
        self.culling = True  # view-frustum culling (renderer.spatial.culling)
        self.frozen_viewproj = None  # "freeze culling": the camera whose culled set is kept
        self.overlay = Overlay()
        # more overlay scenes (a BSP's planes, bounding volumes ...): callables returning a Scene
        # (or None), drawn unlit after the grid, without clearing, in the order registered
        self.extra_overlays: list = []
        self.fly = False
        self._press = None
        self._last = QPoint()
        self._moved = False
        self._unsub = None
        self._keys: set[int] = set()
        self._fly_timer = QTimer(self)
        self._fly_timer.setInterval(16)
        self._fly_timer.timeout.connect(self._fly_step)
        # animated uniforms (a texture's scroll and spin): redrawn about 60 times a second
        # while the last frame drew something animated, on a clock that runs from the start
        self._clock0 = time.perf_counter()
        self._anim_timer = QTimer(self)
        self._anim_timer.setInterval(16)
        self._anim_timer.timeout.connect(self.update)
        # texture image files that appear or change on disk are loaded again (scene events then
        # redraw): one look a second, one stat per image path
        self.image_watch = ImageWatch()
        self._watch_timer = QTimer(self)
        self._watch_timer.setInterval(1000)
        self._watch_timer.timeout.connect(self._watch_files)
        self._watch_timer.start()
        self.last_stats = None
        self.last_hit = None  # the Hit of the last click-select (None: a miss)
        self.hint = self._first_run_hint()
        self.legend = TextureDebugLegend(self)  # View > Texture debug's colours explained
        self.pane_titles = PaneTitles(self)  # the compare view's method names
        self.course_events = CourseEventsOverlay(self)  # Example 1g's event table (and keys)
        self._levels_at = (None, 0)  # (scene versions, mip_level_count then)
        self.editor = None  # the SceneEditor image drops go to (the app sets it)
        self.setAcceptDrops(True)

    # first-run hint ---------------------------------------------------------------------
    def _first_run_hint(self) -> QLabel | None:
        """How to move about, over the picture until the first click, drag, wheel or key;
        remembered in QSettings so it shows on the first run only."""
        if QSettings().value(HINT_SETTING, False, type=bool):
            return None
        hint = QLabel(HINT_TEXT, self)
        hint.setObjectName("first-run-hint")
        hint.setWordWrap(True)
        hint.setFixedWidth(self._hint_width())
        hint.setAttribute(Qt.WA_TransparentForMouseEvents)
        hint.setStyleSheet(
            "QLabel { background: rgba(20, 20, 20, 200); color: #eee; padding: 8px; border-radius: 6px; }"
        )
        hint.move(12, 12)
        hint.adjustSize()
        return hint

    def _hint_width(self) -> int:
        """380 px, or less in a narrow viewport (the hint wraps instead of being cut off)."""
        return max(120, min(380, self.width() - 24))

    def sync_legend(self) -> None:
        """Show the texture debug legend while ``overrides`` has a texture debug view."""
        mode = self.overrides.get("texture_debug")
        if mode == "levels" and self.renderer is not None and self.scene is not None:
            # (GL_MAX_TEXTURE_SIZE as the first frame read it: no GL call outside paintGL)
            self.legend.set_levels(mip_level_count(self.scene, self.renderer.gpu._max_texture_size or None))
        self.legend.set_mode(mode)
        if self.legend.isVisible():
            self.legend.place()
        self.pane_titles.set_visible(self.comparing)

    def resizeEvent(self, e) -> None:
        super().resizeEvent(e)
        if self.legend.isVisible():
            self.legend.place()
        if self.comparing:
            self.pane_titles.place()
        self.course_events.place()
        if self.hint is not None:
            self.hint.setFixedWidth(self._hint_width())
            self.hint.adjustSize()

    def dismiss_hint(self) -> None:
        if self.hint is not None:
            self.hint.hide()
            self.hint.deleteLater()
            self.hint = None
            QSettings().setValue(HINT_SETTING, True)

    # scene ------------------------------------------------------------------------------
    def set_scene(self, scene) -> None:
        if self._unsub:
            self._unsub()
        self.scene = scene
        self._unsub = scene.subscribe(lambda ev: self._scene_event(ev)) if scene else None
        self.course_events.set_events(getattr(scene, "course_events", None))
        self.reset_view()

    def _drawn_levels(self) -> int:
        """``mip_level_count`` of the scene, counted again only when the scene changed (not
        every frame: it walks the whole graph)."""
        sc = self.scene
        key = (sc.serial, sc.topology_version, sc.state_version, sc.uniform_version)
        if self._levels_at[0] != key:
            self._levels_at = (key, mip_level_count(sc, self.renderer.gpu.max_texture_size))
        return self._levels_at[1]

    def _watch_files(self) -> None:
        self.image_watch.refresh(self.scene)

    def _scene_event(self, ev) -> None:
        cam = self.scene.active_camera
        if ev.field == "active_camera":
            self.look_through = cam
            self.view_changed.emit()
        elif ev.kind == "changed" and cam is not None and ev.node is cam and self.look_through is not cam:
            # an edit of the active camera (its fovy, say) shows at once: look through it again
            self.look_through = cam
            self.message.emit(f"Looking through {cam.name} (orbit, pan or zoom to leave it)")
            self.view_changed.emit()
        self.update()

    def reset_view(self) -> None:
        """The scene's active camera if it has one, else a view that frames everything."""
        if self.scene is None:
            return
        self.look_through = self.scene.active_camera
        if self.look_through is None:
            self.camera = OrbitCamera(yaw=30.0, pitch=20.0)
            self.camera.frame(drawn_bounds(self.scene), self._aspect())
        else:
            self._free_from(self.look_through)
            self.look_through = self.scene.active_camera
        self.view_changed.emit()
        self.update()

    def _free_from(self, cam) -> None:
        """Put the orbit camera where scene camera ``cam`` is, then stop looking through it."""
        pose = self.scene.world_matrix(cam)
        eye = pose[:3, 3]
        fwd = -pose[:3, 2] / max(np.linalg.norm(pose[:3, 2]), 1e-12)
        dist = float(np.linalg.norm(np.subtract(cam.center, cam.eye))) if cam.placement == "look_at" else 5.0
        c = OrbitCamera(
            fovy=cam.fovy if cam.projection == "perspective" else 45.0,
            projection="orthographic" if cam.projection == "orthographic" else "perspective",
        )
        c.look_from(eye, eye + fwd * max(dist, 1e-3))
        self.camera = c
        self.look_through = None

    def view_projection(self, aspect: float | None = None):
        """The view and projection the viewport draws with (``aspect``: of a pane, in the
        side-by-side compare view; the widget's own by default)."""
        w, h = max(self.width(), 1), max(self.height(), 1)
        aspect = aspect or w / h
        cam = self.look_through
        if cam is not None and self.scene is not None and cam in self.scene:
            return fm.invert(self.scene.world_matrix(cam)), cam.projection_matrix(cam.aspect or aspect)
        return self.camera.view_matrix(), self.camera.projection_matrix(aspect, self.clip_bounds())

    def clip_bounds(self):
        """What near and far are fitted to: the scene, and the grid and axes while they show (so
        the floor grid reaches past the objects instead of being cut at their depth)."""
        b = self.scene.bounds() if self.scene else None
        if self.show_grid or self.show_axes:
            g = GRID_BOUNDS if self.show_grid else AXES_BOUNDS
            b = g if b is None else np.array([np.minimum(b[0], g[0]), np.maximum(b[1], g[1])])
        return b

    # GL -----------------------------------------------------------------------------------
    def initializeGL(self) -> None:
        from renderer.gl import Renderer

        try:
            self.renderer = Renderer()
        except ContextError as exc:
            self.error = str(exc)
            self.message.emit(self.error)

    def clock(self) -> float:
        """Seconds since the viewport was made: the time of animated uniforms."""
        return time.perf_counter() - self._clock0

    def paintGL(self) -> None:
        if self.renderer is None or self.scene is None:
            if self.error:
                p = QPainter(self)
                p.fillRect(self.rect(), Qt.black)
                p.setPen(Qt.white)
                p.drawText(self.rect().adjusted(20, 20, -20, -20), Qt.TextWordWrap, self.error)
                p.end()
            return
        t0 = time.perf_counter()
        view, proj = self.view_projection()
        self.overlay.update_selection(self.scene, self.selection.paths)
        selected = self.overlay.selected  # marked in the stencil by the main pass
        if (self.legend.mode or "off") != self.overrides.get("texture_debug", "off"):
            QTimer.singleShot(0, self.sync_legend)  # (overrides set elsewhere: not while painting)
        if self.overrides.get("texture_debug") == "levels":  # the legend's levels: what is drawn
            n = self._drawn_levels()
            if n != self.legend.levels:
                QTimer.singleShot(0, self.legend, lambda n=n: self.legend.set_levels(n))
        from OpenGL import GL

        dpr = self.devicePixelRatioF()
        stats = self.draw_scene(view, proj, int(self.width() * dpr), int(self.height() * dpr), selected)
        if not self.comparing and self.overrides.get("depth_view", "off") == "off":
            self.overlay.set_visible(self.show_grid, self.show_axes)
            self.renderer.render(self.overlay.scene, view, proj, clear=False)
            for make in self.extra_overlays:
                extra = make()
                if extra is not None:
                    self.renderer.render(extra, view, proj, clear=False)
            if len(selected):
                stats.gl_errors += self.renderer.outline(HIGHLIGHT, self.overlay.bounds, proj @ view)

        GL.glFinish()
        stats.cpu_ms = 1e3 * (time.perf_counter() - t0)
        self.last_stats = stats
        if stats.animated != self._anim_timer.isActive():
            (self._anim_timer.start if stats.animated else self._anim_timer.stop)()
        if stats.gl_errors:
            self.message.emit(f"OpenGL reported errors {stats.gl_errors}")
        for w in stats.warnings:
            self.message.emit(w)
        self.frame_done.emit(stats)

    def screenshot(self, width: int, height: int):
        """Render the current view offscreen at ``width`` x ``height``; returns a QImage
        (``widgets.capture``)."""
        from .capture import screenshot

        return screenshot(self, width, height)

    def draw_scene(self, view, proj, width: int, height: int, selected=()):
        """The scene as the window shows it into the bound framebuffer (``width`` x ``height``
        device pixels): the three compare panes, or one view with ``selected`` marked for the
        outline.  Returns the frame's stats."""
        if self.comparing:  # z-buffer | depth sort | BSP order, side by side (figure 2.12)
            return combine_stats(render_panes(
                self.renderer, self.scene, view, proj, width, height,
                self.pane_overrides(), time=self.clock(), cull_viewproj=self.frozen_viewproj))
        return self.renderer.render(self.scene, view, proj, overrides=self.render_overrides(),
                                    selected=selected, time=self.clock(),
                                    cull_viewproj=self.frozen_viewproj)

    # picking --------------------------------------------------------------------------------
    def pane_overrides(self) -> list[dict]:
        """The compare view's panes: the display overrides with each hidden-surface method."""
        return [{**self.render_overrides(), "hidden_surface": m} for m in COMPARE_MODES]

    def render_overrides(self) -> dict:
        """The display overrides for the renderer, with culling on or off."""
        return self.overrides if self.culling else {**self.overrides, "frustum_culling": False}

    def set_culling(self, on: bool) -> None:
        """View-frustum culling on or off (off also thaws a frozen culling camera)."""
        self.culling = bool(on)
        if not on:
            self.frozen_viewproj = None
        self.update()

    def set_freeze_culling(self, on: bool) -> None:
        """Keep culling against the camera as it is now while the view moves on (as OSG's and
        Unreal's "freeze culling" do), to see from outside what it leaves out."""
        if on:
            view, proj = self.view_projection()
            self.frozen_viewproj = np.asarray(proj, dtype=np.float64) @ np.asarray(view, dtype=np.float64)
            self.culling = True
        else:
            self.frozen_viewproj = None
        self.update()

    @property
    def comparing(self) -> bool:
        """True in the side-by-side view of the three hidden-surface methods."""
        return self.overrides.get("hidden_surface") == "compare"

    def pick_at(self, x: float, y: float):
        if self.scene is None:
            return None
        w, h = max(self.width(), 1), max(self.height(), 1)
        if self.comparing:  # the pane under the cursor, with its own projection
            for px, _, pw, _ in pane_rects(w, h, len(COMPARE_MODES)):
                if px <= x < px + pw:
                    view, proj = self.view_projection()
                    proj = pane_projection(proj, w / h, pw / h)
                    o, d = ray_from_pixel(view, proj, x - px, y, pw, h)
                    return pick(self.scene, o, d)
            return None
        view, proj = self.view_projection()
        o, d = ray_from_pixel(view, proj, x, y, w, h)
        return pick(self.scene, o, d)

    def _select_at(self, pos, toggle: bool) -> None:
        hit = self.last_hit = self.pick_at(pos.x(), pos.y())
        path = tuple(n.id for n in hit.path) if hit else None
        if toggle and path is not None:
            paths = self.selection.paths
            paths = [p for p in paths if p != path] if path in paths else paths + [path]
            self.selection.set(paths)
        else:
            self.selection.set([path] if path else [])

    # an image file dropped on a shape ---------------------------------------------------------
    # Meshes and scene files are not taken here (``dropped_file`` is None): the drag goes on to
    # the main window, which imports or opens them.
    def dragEnterEvent(self, e) -> None:
        if dropped_file(e.mimeData()) is not None and self.editor is not None:
            accept_copy(e)  # a copy, never a move (the source would delete its file)
        else:
            e.ignore()

    def dragMoveEvent(self, e) -> None:
        self.dragEnterEvent(e)

    def dropEvent(self, e) -> None:
        path = dropped_file(e.mimeData())
        if path is None or self.editor is None:
            e.ignore()
            return
        if self.drop_image(e.position().x(), e.position().y(), path,
                           extra_files_note(e.mimeData())):
            accept_copy(e)
        else:
            e.ignore()  # refused: the drag source is told nothing was done

    def drop_image(self, x: float, y: float, path: str, note: str = "") -> bool:
        """Give the shape under (``x``, ``y``) its own texture with the image file ``path``
        (one undo step) and select it; a miss or a refusal is one line (``message``)."""
        hit = self.pick_at(x, y)
        if hit is None:
            self.message.emit("drop the image on a shape (there is none under the cursor), or on "
                              "a texture or geometry in the scene tree")
            return False
        try:
            done = set_image_of(self.editor, hit.path[-1], path, scope=hit.path)
        except ValueError as exc:
            self.message.emit(str(exc))
            return False
        self.selection.set([tuple(n.id for n in hit.path)])
        self.message.emit(done + note)
        return True

    # navigation -----------------------------------------------------------------------------
    def _take_camera(self) -> None:
        """Before the user moves the view: leave the scene camera for the free camera."""
        if self.look_through is not None and self.scene is not None and self.look_through in self.scene:
            self._free_from(self.look_through)

    def _changed(self) -> None:
        self.view_changed.emit()
        self.update()

    def _aspect(self) -> float:
        return max(self.width(), 1) / max(self.height(), 1)

    def frame_selection(self) -> None:
        """F: frame what is drawn of the selection (everything drawn if nothing is selected)."""
        if self.scene is None:
            return
        self._take_camera()
        paths = [p for p in self.selection.paths if p]
        box = drawn_bounds(self.scene, paths) if paths else None
        self.camera.frame(box if box is not None else drawn_bounds(self.scene), self._aspect())
        self._changed()

    def frame_all(self) -> None:
        """Home: frame every drawn (visible) node."""
        if self.scene is None:
            return
        self._take_camera()
        self.camera.frame(drawn_bounds(self.scene), self._aspect())
        self._changed()

    def set_preset(self, name: str) -> None:
        self._take_camera()
        self.camera.preset(name)
        self._changed()

    def set_projection(self, kind: str) -> None:
        self._take_camera()
        self.camera.set_projection(kind, self.width() / max(self.height(), 1), self.clip_bounds())
        self._changed()

    def set_fly(self, on: bool) -> None:
        self._take_camera()
        self.fly = on
        if on:
            self._fly_timer.start()
            self.setFocus(Qt.ShortcutFocusReason)  # W A S D must reach the viewport, not the tree
            self.message.emit(
                "Fly mode: W/S forward/back, A/D left/right, Q/E down/up, drag to look; Esc leaves"
            )
        else:
            self._fly_timer.stop()
            self._keys.clear()
            self.message.emit("")  # the fly-mode hint goes with it
        self._changed()

    def _fly_step(self) -> None:
        k = self._keys
        fwd = (Qt.Key_W in k) - (Qt.Key_S in k)
        side = (Qt.Key_D in k) - (Qt.Key_A in k)
        rise = (Qt.Key_E in k) - (Qt.Key_Q in k)
        if fwd or side or rise:
            self.camera.fly_move(fwd * 0.3, side * 0.3, rise * 0.3)
            self._changed()

    # events ---------------------------------------------------------------------------------
    def mousePressEvent(self, e) -> None:
        self.dismiss_hint()
        self._press = e.button()
        self._last = e.position().toPoint()
        self._moved = False
        self.setFocus()

    def mouseMoveEvent(self, e) -> None:
        if self._press is None:
            return
        pos = e.position().toPoint()
        d = pos - self._last
        if not self._moved and (abs(d.x()) + abs(d.y())) < 3:
            return
        self._moved = True
        self._last = pos
        shift = bool(e.modifiers() & Qt.ShiftModifier)
        if self.fly and self._press == Qt.LeftButton:
            self.camera.fly_look(d.x(), d.y())
        elif self._press == Qt.MiddleButton or (self._press == Qt.LeftButton and (
                shift or self.course_events.pan_on_left)):
            self._take_camera()
            self.camera.pan(d.x(), d.y(), self.height())
        elif self._press == Qt.LeftButton:
            self._take_camera()
            self.camera.orbit(d.x(), d.y())
        else:
            return
        self._changed()

    def mouseReleaseEvent(self, e) -> None:
        button, self._press = self._press, None
        if self._moved:
            return
        if button == Qt.LeftButton:
            self._select_at(e.position().toPoint(), bool(e.modifiers() & Qt.ControlModifier))
        elif button == Qt.RightButton:
            self.reset_view()

    def wheelEvent(self, e) -> None:
        self.dismiss_hint()
        steps = e.angleDelta().y() / 120.0
        if not steps:
            return
        self._take_camera()
        p = e.position()
        ndc = (2 * p.x() / max(self.width(), 1) - 1, 1 - 2 * p.y() / max(self.height(), 1))
        self.camera.zoom(steps, ndc, self.width() / max(self.height(), 1))
        self._changed()

    def keyPressEvent(self, e) -> None:
        self.dismiss_hint()
        key, mods = self.course_events.key_for(e.key()), e.modifiers()
        if self.fly:
            if key == Qt.Key_Escape:
                self.set_fly(False)
            elif key in (Qt.Key_W, Qt.Key_A, Qt.Key_S, Qt.Key_D, Qt.Key_Q, Qt.Key_E):
                self._keys.add(key)
                self._fly_step()
            return
        ctrl = bool(mods & Qt.ControlModifier)
        presets = {Qt.Key_1: ("front", "back"), Qt.Key_3: ("right", "left"), Qt.Key_7: ("top", "bottom")}
        if key in presets:
            self.set_preset(presets[key][1 if ctrl else 0])
        elif key == Qt.Key_5:
            self.set_projection("orthographic" if self.camera.projection == "perspective" else "perspective")
        elif key == Qt.Key_F and mods & Qt.ShiftModifier:
            self.set_fly(True)
        elif key == Qt.Key_F:
            self.frame_selection()
        elif key == Qt.Key_Home:
            self.frame_all()
        elif key in (Qt.Key_Left, Qt.Key_Right, Qt.Key_Up, Qt.Key_Down):
            self._take_camera()
            dx = {Qt.Key_Left: -1, Qt.Key_Right: 1}.get(key, 0)
            dy = {Qt.Key_Down: -1, Qt.Key_Up: 1}.get(key, 0)
            self.camera.nudge(dx, dy)
            self._changed()
        elif key in (Qt.Key_A, Qt.Key_S):
            if self.look_through is not None and self.look_through.projection == "perspective":
                self._take_camera()
            self.camera.widen(-1.0 if key == Qt.Key_A else 1.0)
            self._changed()
        else:
            super().keyPressEvent(e)

    def keyReleaseEvent(self, e) -> None:
        self._keys.discard(e.key())
        super().keyReleaseEvent(e)
