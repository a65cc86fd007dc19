"""The main window: viewport in the middle, scene tree / inspector / history / view camera as
docks (layout and geometry kept between runs), status bar with frame time, triangles and draw
calls, and the wiring between document, selection and widgets."""

from __future__ import annotations

import warnings

import numpy as np
from PySide6.QtCore import QByteArray, QSettings, Qt
from PySide6.QtWidgets import QDockWidget, QLabel, QMainWindow, QMessageBox, QUndoView

from renderer import __version__
from renderer import math as fm
from renderer.scene import Geometry, Transform
from renderer.view import drawn_bounds
from widgets.bsp_panel import BSPPanel
from widgets.calculator_panel import CalculatorPanel
from widgets.course_panel import CoursePanel
from widgets.ctm_dialog import CtmDialog
from widgets.help_dialog import ExamplesDialog, ShortcutsDialog
from widgets.inspector import Inspector
from widgets.scene_tree import TREE_BINDINGS, SceneTree
from widgets.selection import Selection
from widgets.spatial_panel import SpatialPanel
from widgets.status import StatusBar
from widgets.view_camera import ViewCameraPanel
from widgets.viewport import BINDINGS, Viewport

from .actions import build_menus
from .document import Document, default_scene
from .fileops import FileOpsMixin
from .recovery import Recovery

__all__ = ["MainWindow"]


def fit_size(want, available):
    """``want`` (a QSize) no larger than ``available`` (a QSize, or None: no limit)."""
    if available is None or available.isEmpty():
        return want
    return want.boundedTo(available)


class MainWindow(FileOpsMixin, QMainWindow):
    def __init__(self, document: Document | None = None):
        super().__init__()
        self.setObjectName("FrustumMainWindow")
        self.setAcceptDrops(True)
        self.doc = document or Document(default_scene())
        self.selection = Selection(self)
        self._jobs: list = []
        self.last_error: str | None = None
        self.shortcut_list: list[tuple[str, str]] = []

        self.viewport = Viewport(self.selection)
        self.viewport.message.connect(self.status)
        self.viewport.editor = self.doc  # image files dropped on a shape
        self.setCentralWidget(self.viewport)
        self.tree = SceneTree(self.doc, self.selection)
        self.tree.message.connect(self.status)
        self.inspector = Inspector(self.doc, self.status)
        self.inspector.view_state = {
            "look_through": lambda cam: self.viewport.reset_view(),
            # for CameraPanel's button: is the view through ``cam`` now (not just active)?
            "is_looking_through": lambda cam: self.viewport.look_through is cam,
            "stop_looking": lambda: self.look_through_active(False),  # the free camera
            "view_changed": self.viewport.view_changed,  # the panel's button follows the view
        }
        self.history = QUndoView(self.doc.undo_stack)
        self.history.setEmptyLabel("<opened>")
        self.history.setWordWrap(True)  # entries name nodes and fields: wrap, never scroll sideways
        self.history.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.view_camera = ViewCameraPanel(self.viewport)
        self.docks = [
            self._dock("Scene", self.tree, Qt.LeftDockWidgetArea),
            self._dock("Inspector", self.inspector, Qt.RightDockWidgetArea),
            self._dock("History", self.history, Qt.LeftDockWidgetArea),
            self._dock("View camera", self.view_camera, Qt.RightDockWidgetArea),
        ]
        self.docks[3].hide()
        # --- BSP tree dock (issue 10, part 2): a tab beside the Inspector; its overlay (planes,
        # the hovered node) is drawn by the viewport after the grid
        self.bsp_panel = BSPPanel(self.doc, self.selection, self.viewport, self.status)
        self.docks.append(self._dock("BSP tree", self.bsp_panel, Qt.RightDockWidgetArea))
        self.tabifyDockWidget(self.docks[1], self.docks[-1])
        self.docks[1].raise_()
        self.viewport.extra_overlays += self.bsp_panel.overlays
        # --- end of the BSP tree dock
        # -- the Spatial dock (issue 10, course 2.4): culling, its stats, bounding volumes, the
        # last pick; a tab beside the Inspector, hidden until View > Bounding volumes > Spatial
        # panel (or View > Panels)
        self.spatial = SpatialPanel(self.viewport)
        self.spatial_dock = self._dock("Spatial", self.spatial, Qt.RightDockWidgetArea)
        self.docks.append(self.spatial_dock)
        self.tabifyDockWidget(self.docks[1], self.spatial_dock)
        self.spatial_dock.hide()
        self.docks[1].raise_()
        self.doc.scene_replaced.connect(self.spatial.clear)
        # -- end of the Spatial dock
        # -- the Course programs dock (issue 11, item 5): Examples 2, 3, 3a, 4 and the scene's
        # traversal; a tab beside the Inspector, hidden until Help > Course programs
        self.course_panel = CoursePanel()
        self.course_dock = self._dock("Course programs", self.course_panel, Qt.RightDockWidgetArea)
        self.docks.append(self.course_dock)
        self.tabifyDockWidget(self.docks[1], self.course_dock)
        self.course_dock.hide()
        self.docks[1].raise_()
        self.course_panel.follow(self.doc)
        # -- end of the Course programs dock
        # -- the Calculator dock (issue 11, item 8; course 1.4): vectors, matrices, change of
        # frame, the camera's UVN frame; a tab beside the Inspector, hidden until View > Vector
        # and frame calculator (or View > Panels)
        self.calculator = CalculatorPanel(self.viewport, self.selection)
        self.calculator_dock = self._dock("Calculator", self.calculator, Qt.RightDockWidgetArea)
        self.docks.append(self.calculator_dock)
        self.tabifyDockWidget(self.docks[1], self.calculator_dock)
        self.calculator_dock.hide()
        self.docks[1].raise_()
        # -- end of the Calculator dock
        self.ctm = CtmDialog(self.viewport, self.selection, self)

        self.setStatusBar(StatusBar(self))  # a long message elides, its tooltip has all of it
        self.fps_label, self.tri_label, self.draw_label = QLabel(), QLabel(), QLabel()
        self.cull_label = QLabel()  # view-frustum culling: what it left out
        self.cull_label.setToolTip("View-frustum culling: geometry instances (and their triangles) "
                                   "outside the view, not drawn (View > Frustum culling)")
        fm_ = self.fontMetrics()
        for lab, widest in ((self.cull_label, "99,999 culled"),
                            (self.fps_label, "999.9 ms/frame"), (self.tri_label, "99,999,999 triangles"),
                            (self.draw_label, "9999 draw calls")):
            lab.setMinimumWidth(fm_.horizontalAdvance(widest) + 8)  # room for their text, no more
            self.statusBar().addPermanentWidget(lab)
        self.viewport.frame_done.connect(self._stats)

        self.actions = build_menus(self)
        # -- animation (issue 11): the clock, its toolbar, menu and Space (app.animation_ui)
        from .animation_ui import install as install_animation

        self.animation = install_animation(self)
        # -- end of animation
        self.refresh_look_action()
        self._rebuild_recent_menu()
        self.doc.scene_replaced.connect(self._scene_replaced)
        # bound methods, not lambdas: a connection to a QObject's method ends with the object
        self.doc.undo_stack.cleanChanged.connect(self._clean_changed)
        self.doc.path_changed.connect(self._title)
        self.selection.changed.connect(self._selection_changed)
        settings = QSettings()
        self.recovery = Recovery(self.doc, float(settings.value("autosave/interval", 30)), self)
        self.recovery.title = lambda: None if self.doc.path else getattr(self, "_scene_label", None)
        self._default_state = None
        if document is None:  # the course's Example 6, named as File > Open example names it
            self._next_title = "Example 6"
        self._scene_replaced()
        self._restore_layout()

    # layout -----------------------------------------------------------------------------------
    def _dock(self, title, widget, area) -> QDockWidget:
        d = QDockWidget(title, self)
        d.setObjectName(f"dock-{title.lower().replace(' ', '-')}")
        d.setWidget(widget)
        self.addDockWidget(area, d)
        return d

    def default_size(self):
        """1280 x 800, or the screen's available area when that is smaller (a 1024 x 700 screen
        without a window manager would otherwise show the window cut off)."""
        from PySide6.QtCore import QSize
        from PySide6.QtGui import QGuiApplication

        screen = self.screen() or QGuiApplication.primaryScreen()
        return fit_size(QSize(1280, 800), screen.availableGeometry().size() if screen else None)

    def _restore_layout(self) -> None:
        self.resize(self.default_size())
        self._default_state = self.saveState()
        s = QSettings()
        geo, state = s.value("window/geometry"), s.value("window/state")
        self._fresh_layout = not isinstance(state, QByteArray | bytes)
        if isinstance(geo, QByteArray | bytes):
            self.restoreGeometry(geo)
        if not self._fresh_layout:
            self.restoreState(state)

    def _default_dock_sizes(self) -> None:
        self.resizeDocks(self.docks[:2], [330, 340], Qt.Horizontal)  # room for names and kinds
        self.resizeDocks([self.docks[0], self.docks[2]], [520, 200], Qt.Vertical)

    def showEvent(self, e) -> None:
        super().showEvent(e)
        if getattr(self, "_fresh_layout", False):  # first run: sizes apply once laid out
            self._fresh_layout = False
            from PySide6.QtCore import QTimer

            QTimer.singleShot(0, self, self._default_dock_sizes)  # dies with the window

    def reset_layout(self) -> None:
        if self._default_state is not None:
            self.restoreState(self._default_state)
            for d in self.docks[:3]:
                d.show()
            self.resize(self.default_size())
            self._default_dock_sizes()

    def closeEvent(self, e) -> None:
        if not self.maybe_save():
            e.ignore()
            return
        s = QSettings()
        s.setValue("window/geometry", self.saveGeometry())
        s.setValue("window/state", self.saveState())
        self.recovery.discard()
        self.ctm.close()
        for job in list(self._jobs):  # an import still reading: its result is dropped
            if hasattr(job, "stop"):
                job.stop()
        self._detach_document()
        e.accept()

    def _detach_document(self) -> None:
        """The window is going: the document (which may outlive it, and whose undo stack emits
        ``cleanChanged`` when it is cleared or destroyed) must not call into it any more."""
        stack = self.doc.undo_stack
        for signal, slot in ((stack.cleanChanged, None), (self.doc.path_changed, self._title),
                             (self.doc.scene_replaced, self._scene_replaced)):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                try:  # cleanChanged: Recovery's lambda too (it is a child of this window)
                    signal.disconnect() if slot is None else signal.disconnect(slot)
                except (RuntimeError, TypeError):
                    pass

    # wiring -----------------------------------------------------------------------------------
    def _scene_replaced(self) -> None:
        scene = self.doc.scene
        # a label for a scene with no file (an example's name); any other new scene has none
        self._scene_label, self._next_title = self._next_title, None
        self.selection.clear()
        self.tree.set_scene(scene)
        self.inspector.set_scene(scene)
        self.viewport.set_scene(scene)
        self.refresh_look_action()
        self._unsub_prune = scene.subscribe(
            lambda ev: self.selection.prune(scene) if ev.kind == "removed" else None
        )
        self._title()

    def _selection_changed(self) -> None:
        self.inspector.show_node(self.selection.current_node(self.doc.scene))

    def _clean_changed(self, _clean: bool) -> None:
        self._title()

    def _title(self) -> None:
        self.setWindowTitle(f"{self.document_label()}[*] \u2014 Frustum")
        self.setWindowModified(self.doc.modified)

    def _stats(self, st) -> None:
        self.fps_label.setText(f"{st.cpu_ms:.1f} ms/frame")
        self.tri_label.setText(f"{st.triangles:,} triangles")
        self.draw_label.setText(f"{st.draw_calls} draw call{'' if st.draw_calls == 1 else 's'}")
        culled = getattr(st, "culled_geometry", 0)
        self.cull_label.setText(f"{culled:,} culled" if self.viewport.culling else "no culling")
        self.cull_label.setToolTip(
            f"View-frustum culling: {culled:,} geometry instances ({st.culled_triangles:,} triangles) "
            f"outside the {'frozen ' if self.viewport.frozen_viewproj is not None else ''}view, not drawn; "
            f"{st.cull_tested:,} bounding volumes tested, {st.culled_nodes:,} nodes skipped, "
            f"{st.cull_ms:.2f} ms" if self.viewport.culling else "View-frustum culling is off")

    def status(self, text: str) -> None:
        self.statusBar().showMessage(text, 8000)

    def show_error(self, title: str, message: str) -> None:
        """One line in the status bar and a (non-blocking) dialog; nothing else changes."""
        self.last_error = message
        self.status(message)
        box = QMessageBox(QMessageBox.Critical, title, message, QMessageBox.Ok, self)
        box.setAttribute(Qt.WA_DeleteOnClose)
        box.open()
        self.error_box = box

    # editing actions ---------------------------------------------------------------------------
    _LEAVES = ("geometry", "light", "camera")  # added nodes go beside these, not under them

    def current_group_path(self) -> tuple:
        """The path of the node new nodes go under: the current node, or its parent when it is a
        leaf (a geometry, light or camera: Blender and three.js add beside the selection, and a
        mesh under a shared cube would be drawn once per instance), or the root."""
        path = tuple(self.selection.current or ())
        node = self.selection.current_node(self.doc.scene)
        if node is not None and node.kind in self._LEAVES and len(path) >= 2 \
                and getattr(node, "file_kind", None) != "csg":  # a CSG node takes its operands
            path = path[:-1]
        return path if path else (self.doc.scene.root.id,)

    def current_group(self):
        """Where new nodes go (see ``current_group_path``)."""
        try:
            return self.doc.scene.find(self.current_group_path()[-1])
        except ValueError:
            return self.doc.scene.root

    def _guard(self, fn) -> None:
        try:
            fn()
        except ValueError as exc:
            self.status(str(exc))

    def add_node(self, node) -> None:
        parent_path = self.current_group_path()
        parent = self.current_group()
        self._guard(lambda: self.doc.add_node(parent, node))
        if node in self.doc.scene:
            self.selection.set([parent_path + (node.id,)])

    def add_primitive(self, name: str) -> None:
        self.add_node(Geometry(name, name.replace("_", " ").capitalize()))

    def delete_selected(self) -> None:
        paths = [p for p in self.selection.paths if len(p) > 1]
        if paths:
            self._guard(lambda: self.doc.remove_paths(paths))

    def _current_pair(self):
        p = self.selection.current
        if not p or len(p) < 2:
            raise ValueError("select a node below the root first")
        return self.doc.scene.find(p[-2]), self.doc.scene.find(p[-1])

    def duplicate_selected(self) -> None:
        """Ctrl+D: one undo step that copies the current node next to it, moves the copy aside
        (by its width along x, so both show) and selects the copy."""
        self._guard(self._duplicate)

    def _duplicate(self) -> None:
        parent, node = self._current_pair()
        path = self.selection.current
        box = drawn_bounds(self.doc.scene, [path])
        if box is None:  # nothing to see (a light, a material, an empty group): no offset,
            with self.doc.macro(f"Duplicate {node.name}"):  # which would change its scope
                self.doc.duplicate(parent, node)
            self.selection.set([path[:-1] + (parent.children[parent.children.index(node) + 1].id,)])
            return
        world_step = np.array([max(1.1 * float(box[1][0] - box[0][0]), 1e-3), 0.0, 0.0])
        parent_world = np.eye(4)
        for nid in path[:-1]:
            n = self.doc.scene.find(nid)
            parent_world = parent_world @ (n.local_matrix if hasattr(n, "_slot") else np.eye(4))
        try:
            step = np.linalg.solve(parent_world[:3, :3], world_step)  # in the parent's frame
        except np.linalg.LinAlgError:
            step = world_step
        row = parent.children.index(node) + 1
        with self.doc.macro(f"Duplicate {node.name}"):
            self.doc.duplicate(parent, node)
            copy = parent.children[row]
            copy_path = path[:-1] + (copy.id,)
            if isinstance(copy, Transform) and copy.mode == "components":
                t = np.add(copy.translation, step)
                self.doc.set_fields(copy, {"translation": tuple(t)}, f"Move {copy.name} aside")
            elif isinstance(copy, Transform):
                self.doc.set_matrix(copy, fm.translate(*step) @ copy.matrix)
            else:  # a node with no transform of its own: put one above it
                holder = Transform(fm.translate(*step), name=f"{copy.name} offset")
                self.doc.add_node(parent, holder, row)
                self.doc.move_node(copy, parent, holder, keep_world=False)
                copy_path = path[:-1] + (holder.id, copy.id)
        self.selection.set([copy_path])

    def make_unique_selected(self) -> None:
        self._guard(lambda: self.doc.make_unique(*self._current_pair()))

    def instance_selected(self) -> None:
        paths = self.selection.paths
        if len(paths) < 2:
            self.status("select the node to share, then Ctrl+click the parent to put it under")
            return
        node, target = self.doc.scene.find(paths[0][-1]), self.doc.scene.find(paths[-1][-1])
        self._guard(lambda: self.doc.instance_node(node, target))

    # view ---------------------------------------------------------------------------------------
    def set_grid(self, on: bool) -> None:
        self.viewport.show_grid = on
        self.viewport.update()

    def set_axes(self, on: bool) -> None:
        self.viewport.show_axes = on
        self.viewport.update()

    def set_override(self, key: str, value) -> None:
        if value is None:
            self.viewport.overrides.pop(key, None)
        else:
            self.viewport.overrides[key] = value
        self.viewport.sync_legend()  # (the texture debug legend)
        self.viewport.update()

    def set_culling(self, on: bool) -> None:
        self.viewport.set_culling(on)
        if not on and "freeze_culling" in self.actions:
            self.actions["freeze_culling"].setChecked(False)
        self.status("Frustum culling " + ("on" if on else "off"))

    def set_freeze_culling(self, on: bool) -> None:
        self.viewport.set_freeze_culling(on)
        if on and "culling" in self.actions:
            self.actions["culling"].setChecked(True)
        self.status("Culling frozen: orbit away to see what this view leaves out" if on
                    else "Culling follows the camera again")

    def toggle_ctm(self) -> None:
        if self.ctm.isVisible():
            self.ctm.hide()
        else:
            self.ctm.show()
            self.ctm.raise_()

    def look_through_active(self, on: bool) -> None:
        """View > Look through: the scene's active camera, or (unchecked) the free camera."""
        vp = self.viewport
        if on:
            vp.reset_view()
        else:
            vp._take_camera()
            vp._changed()
        self.refresh_look_action()

    def refresh_look_action(self) -> None:
        """The action says which camera and whether the view is through it now."""
        act = self.actions.get("look") if isinstance(getattr(self, "actions", None), dict) else None
        if act is None:
            return
        cam = self.doc.scene.active_camera
        through = cam is not None and self.viewport.look_through is cam
        act.setEnabled(cam is not None)
        act.setChecked(through)
        if cam is None:
            act.setText("Look through a camera (the scene has no active camera)")
        elif through:
            act.setText(f"Looking through {cam.name} (uncheck for the free camera)")
        else:
            act.setText(f"Look through {cam.name}")

    def show_view_camera(self) -> None:
        self.docks[3].show()
        self.docks[3].raise_()

    def show_spatial(self) -> None:
        """View > Bounding volumes > Spatial panel: the Spatial dock, shown and raised."""
        self.spatial_dock.show()
        self.spatial_dock.raise_()

    def show_calculator(self, tab: str | None = None) -> None:
        """View > Vector and frame calculator: the Calculator dock, shown and raised (on ``tab``)."""
        self.calculator_dock.show()
        self.calculator_dock.raise_()
        if tab is not None:
            names = [self.calculator.tabText(i) for i in range(self.calculator.count())]
            self.calculator.setCurrentIndex(names.index(tab))

    def show_shortcuts(self) -> None:
        self.shortcuts_dialog = ShortcutsDialog(
            BINDINGS, self.shortcut_list, self, tree_bindings=TREE_BINDINGS
        )
        self.shortcuts_dialog.exec()

    def show_course_programs(self, key: str | None = None) -> None:
        """Help > Course programs: the dock, raised (on program ``key`` if given)."""
        self.course_panel.set_scene(self.doc.scene)
        if key is not None:
            self.course_panel.show_program(key)
        self.course_dock.show()
        self.course_dock.raise_()

    def show_examples_help(self) -> None:
        """Help > About the examples: non-modal, so the course text can be read beside it."""
        from renderer.examples import EXAMPLES

        self.examples_dialog = ExamplesDialog(EXAMPLES, self.open_example, self)
        self.examples_dialog.setAttribute(Qt.WA_DeleteOnClose)
        self.examples_dialog.show()

    def show_about(self) -> None:
        QMessageBox.about(
            self,
            "About Frustum",
            f"<h3>Frustum {__version__}</h3><p>Explore and edit 3-D scenes and see how "
            "OpenGL draws them: the matrix stack, the CTM at every node, lighting, "
            "projections.</p><p>OpenGL 3.3 core renderer; PySide6, PyOpenGL, numpy, "
            "trimesh, pyqtgraph.</p>",
        )
