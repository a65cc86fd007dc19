"""The animation controls of the main window: a toolbar, an Animation menu and Space.

``install(win)`` makes the window's ``AnimationClock`` (``app.clock``) and puts its controls in
an "Animation" toolbar (rewind, step back, play/pause, step, speed, the time) and an Animation
menu with the same actions and their shortcuts: Space plays and pauses, "." and "," step
one frame forwards and backwards, Ctrl+Home rewinds to 0; Add > Animation > Spin / Keyframes
add the animation nodes; Animation > Spin / Keyframe the selected node puts one above the
selection.  The clock follows the document's scene (paused, at the scene's time);
the toolbar's time label follows the clock, and says how many animation nodes the scene has.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QComboBox, QLabel, QStyle, QToolBar

from renderer.scene import Keyframes, Spin
from renderer.scene.animation import animated_nodes
from renderer.scene.keys import Key

from .clock import SPEEDS, AnimationClock

__all__ = ["install", "AnimationControls"]


class AnimationControls:
    """The clock and its toolbar/menu actions (``win.animation``)."""

    def __init__(self, win):
        self.win = win
        self.clock = AnimationClock(win)
        self.toolbar = QToolBar("Animation", win)
        self.toolbar.setObjectName("toolbar-animation")
        win.addToolBar(Qt.TopToolBarArea, self.toolbar)
        menu = self._menu(win)
        self.actions = {}
        self.toolbar.setToolButtonStyle(Qt.ToolButtonTextBesideIcon)
        st = win.style()
        self._icons = {True: st.standardIcon(QStyle.SP_MediaPause),
                       False: st.standardIcon(QStyle.SP_MediaPlay)}
        for key, text, slot, keys, tip, icon in (
            ("rewind", "Rewind", self.clock.rewind, "Ctrl+Home", "back to time 0",
             QStyle.SP_MediaSkipBackward),
            ("back", "Step back", lambda: self.clock.step(-1), ",",
             "pause and go back one frame (1/30 s times the speed)", QStyle.SP_MediaSeekBackward),
            ("play", "Play", self.clock.toggle, "Space", "play or pause the animation",
             QStyle.SP_MediaPlay),
            ("step", "Step", lambda: self.clock.step(1), ".",
             "pause and go forwards one frame (1/30 s times the speed)", QStyle.SP_MediaSeekForward),
        ):
            a = QAction(st.standardIcon(icon), text, win)
            a.setShortcut(QKeySequence(keys))
            a.setShortcutContext(Qt.WindowShortcut)
            a.setToolTip(f"{text} ({QKeySequence(keys).toString()}): {tip}")
            a.setStatusTip(tip)
            a.triggered.connect(lambda _=False, f=slot: f())
            self.toolbar.addAction(a)
            menu.addAction(a)
            win.shortcut_list.append((f"Animation: {text.lower()}", QKeySequence(keys).toString()))
            self.actions[key] = a
        self.speed = QComboBox()
        self.speed.setToolTip("animation speed (1x: the scene's own rates, degrees per second)")
        for s in SPEEDS:
            self.speed.addItem(f"{s:g}x", s)
        self.speed.setCurrentIndex(SPEEDS.index(1.0))
        self.speed.currentIndexChanged.connect(lambda i: self.clock.set_speed(self.speed.itemData(i)))
        self.toolbar.addWidget(self.speed)
        play = self.toolbar.widgetForAction(self.actions["play"])
        if play is not None:  # (Play and Pause the same width: the toolbar does not shift)
            widths = []
            for text in ("Pause", "Play"):
                self.actions["play"].setText(text)
                widths.append(play.sizeHint().width())
            play.setMinimumWidth(max(widths))
        self.time_label = QLabel()
        self.time_label.setContentsMargins(8, 0, 0, 0)  # (clear of the speed box)
        widest = "t = 99999.99 s  (99 animated)"
        self.time_label.setMinimumWidth(self.time_label.fontMetrics().horizontalAdvance(widest) + 8)
        self.time_label.setToolTip("the animation clock (Scene.time); frustum render --time renders it")
        self.toolbar.addWidget(self.time_label)
        self.actions["goto"] = menu.addAction("&Go to time...", self.go_to_time)
        self.actions["goto"].setStatusTip("set the animation clock to a time (seconds)")
        menu.addSeparator()
        speeds = QActionGroup(win)  # (the menu shows the speed chosen, as the box does)
        self.speed_actions = {}
        for s in SPEEDS:
            a = menu.addAction(f"Speed {s:g}x", lambda s=s: self.speed.setCurrentIndex(SPEEDS.index(s)))
            a.setCheckable(True)
            a.setChecked(s == 1.0)
            speeds.addAction(a)
            self.speed_actions[s] = a
        self.speed.currentIndexChanged.connect(
            lambda i: self.speed_actions[self.speed.itemData(i)].setChecked(True))
        self.clock.time_changed.connect(self._show_time)
        win.viewport.frame_done.connect(self._label)  # (a seek from elsewhere: a panel's "go to key")
        self.clock.playing_changed.connect(self._show_playing)
        menu.addSeparator()
        self.actions["wrap_spin"] = menu.addAction(
            "Spin the selected node", lambda: self.animate_selected("spin"))
        self.actions["wrap_keys"] = menu.addAction(
            "Keyframe the selected node", lambda: self.animate_selected("keyframes"))
        for a in (self.actions["wrap_spin"], self.actions["wrap_keys"]):
            a.setStatusTip("put a new animation node between the selected node and its parent "
                           "(one undo step)")
        add = getattr(win, "add_menu", None)
        if add is not None:
            sub = add.addMenu("A&nimation")
            sub.addAction("Spin", lambda: win.add_node(Spin("Spin", axis=(0, 1, 0), rate=60.0)))
            sub.addAction("Keyframes", lambda: win.add_node(Keyframes("Keyframes", keys=[Key(0.0)])))
        win.doc.scene_replaced.connect(self._scene_replaced)
        self._scene_replaced()

    @staticmethod
    def _menu(win):
        mb = win.menuBar()
        help_menu = next((a for a in mb.actions() if a.text().replace("&", "") == "Help"), None)
        from PySide6.QtWidgets import QMenu

        menu = QMenu("&Animation", win)
        if help_menu is not None:
            mb.insertMenu(help_menu, menu)
        else:
            mb.addMenu(menu)
        return menu

    def _scene_replaced(self) -> None:
        scene = self.win.doc.scene
        self.clock.set_scene(scene)
        self._label()

    def go_to_time(self, t: float | None = None) -> None:
        """Animation > Go to time: seek the clock (asks for the time when ``t`` is None)."""
        if t is None:
            from PySide6.QtWidgets import QInputDialog

            t, ok = QInputDialog.getDouble(self.win, "Go to time", "time (seconds):",
                                           self.clock.time, -1e6, 1e6, 3)
            if not ok:
                return
        self.clock.pause()
        try:
            self.clock.seek(t)
        except ValueError as exc:
            self.win.status(str(exc))

    def animate_selected(self, kind: str) -> None:
        """Insert a Spin (60 degrees a second about the axis the node's own matrix rotates about,
        else y: ``spin_axis``) or a Keyframes node (one key at the
        clock's time: the pose stays until keys are added) above the selected node, as one
        undo step, and select the new node."""
        win = self.win
        path = tuple(win.selection.current or ())
        if len(path) < 2:
            win.status("select a node below the root to animate it")
            return
        scene = win.doc.scene
        parent, node = scene.find(path[-2]), scene.find(path[-1])
        if kind == "spin":
            anim = Spin(f"Spin {node.name}", axis=spin_axis(node), rate=60.0)
        else:
            anim = Keyframes(f"Keyframes {node.name}", keys=[Key(scene.time)])
        index = parent.children.index(node)
        try:
            parent.check_can_add(anim)
        except ValueError as exc:
            win.status(str(exc))
            return
        done = False
        try:
            with win.doc.macro(f"Animate {node.name} ({anim.kind})"):
                win.doc.add_node(parent, anim, index)
                win.doc.move_node(node, parent, anim, keep_world=False)
                done = True
        except ValueError as exc:
            win.status(str(exc))
        if not done:  # (nothing half-applied: the macro's first steps are undone)
            if anim in scene:
                win.doc.undo_stack.undo()
            return
        scene.seek(scene.time)  # (posed at the clock's time)
        win.selection.set([path[:-1] + (anim.id,)])

    def _show_time(self, _t: float) -> None:
        self._label()
        self.win.viewport.update()

    def _label(self, *_a) -> None:
        scene = self.clock.scene
        n = len(animated_nodes(scene)) if scene is not None else 0
        text = f"t = {self.clock.time:.2f} s" + (f"  ({n} animated)" if n else "  (nothing animated)")
        if self.time_label.text() != text:
            self.time_label.setText(text)

    def _show_playing(self, playing: bool) -> None:
        a = self.actions["play"]
        a.setText("Pause" if playing else "Play")
        a.setIcon(self._icons[playing])


def install(win) -> AnimationControls:
    return AnimationControls(win)


def spin_axis(node) -> tuple[float, float, float]:
    """The axis a Spin put above ``node`` turns about: the axis of the rotation ``node``'s own
    matrix makes, when it is a rotation (the course's ``glRotatef(theta, 1, 1, 0)`` node spins
    about (1, 1, 0), theta carrying on from its frozen angle), else y."""
    import numpy as np

    from renderer import math as fm

    m = getattr(node, "local_matrix", None)
    if m is None:
        return (0.0, 1.0, 0.0)
    r = np.asarray(m, dtype=np.float64)[:3, :3]
    if not (np.allclose(r.T @ r, np.eye(3), atol=1e-6) and np.linalg.det(r) > 0):
        return (0.0, 1.0, 0.0)
    angle, axis = fm.Quat.from_matrix(m).to_axis_angle()
    if abs(angle) < 1e-6:
        return (0.0, 1.0, 0.0)
    a = np.asarray(axis, dtype=np.float64) / np.max(np.abs(axis))  # (1, 1, 0), not (0.707, 0.707, 0)
    return tuple(float(round(x, 6)) + 0.0 for x in a)

