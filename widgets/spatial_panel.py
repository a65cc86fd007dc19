"""The Spatial dock (the course's 2.4): view-frustum culling, its statistics, the bounding
volumes overlay and the last pick.

- Culling: on/off and "freeze culling" (the viewport keeps the culled set of the camera at that
  moment while the user orbits away, as OSG and Unreal do; the frozen frustum is drawn).
- Last frame: nodes tested, culled nodes, culled geometry and triangles, what was drawn and
  the time culling took, from the viewport's ``frame_done`` stats, shown at most ten times a
  second (a timer picks up the newest stats; frames never wait for the labels).
- Bounding volumes: off / boxes / spheres at a depth of the hierarchy (the scene graph's levels,
  then the mesh BVH's levels inside big meshes), drawn by ``renderer.volume_overlay`` as one of
  the viewport's ``extra_overlays``; rebuilt only when the depth, the kind or the scene's
  matrices change.  View > Bounding volumes drives the same state (``set_kind``).
- Last pick: the node, triangle, hit point, normal and distance of the last click in the
  viewport (an event filter sees the click; the viewport's own ``pick_at`` finds the hit).

The culling check boxes and View > Frustum culling / Freeze culling drive each other
(``bind_culling_actions``); the actions' slots set the viewport.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QEvent, QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QGroupBox,
    QLabel,
    QScrollArea,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from renderer.spatial.scenebvh import scene_bvh
from renderer.volume_overlay import VolumeOverlay

from .inputs import Combo, IntSpin
from .inspector import compact_form

__all__ = ["SpatialPanel", "KIND_LABELS", "STAT_FIELDS"]

KIND_LABELS = {"off": "off", "box": "boxes", "sphere": "spheres"}
# (FrameStats attribute, row label, format, tooltip)
STAT_FIELDS = (
    ("cull_tested", "nodes tested", "{:,}", "bounding volumes tested against the frustum's planes"),
    ("culled_nodes", "culled nodes", "{:,}",
     "nodes left out: each volume found outside, with every node below it (never tested)"),
    ("culled_geometry", "culled geometry", "{:,}", "geometry instances outside the frustum, not drawn"),
    ("culled_triangles", "culled triangles", "{:,}", "the triangles of the culled geometry"),
)
REFRESH_MS = 100  # the stats labels at most ten times a second
NO_VALUE = "\u2014"


def _vec(v) -> str:
    return "(" + ", ".join(f"{float(x):.3f}" for x in np.asarray(v).reshape(-1)[:3]) + ")"


def breakable(text: str, longest: int = 16) -> str:
    """``text`` with zero-width spaces inside words longer than ``longest`` characters, so a
    word-wrapped label can wrap a long node name instead of cutting it off."""
    return " ".join(w if len(w) <= longest else "\u200b".join(w) for w in text.split(" "))


def _label() -> QLabel:
    """A value label that wraps and never widens the dock (``breakable`` lets a long name with
    no spaces wrap too)."""
    lab = QLabel(NO_VALUE)
    lab.setWordWrap(True)
    lab.setTextInteractionFlags(Qt.TextSelectableByMouse)
    lab.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Preferred)
    return lab


class _ClickWatch(QObject):
    """Sees left clicks on the viewport (press and release with less than 3 px of movement, as
    the viewport's own click-select) and reports their position once the viewport has handled
    them."""

    def __init__(self, viewport, on_click):
        super().__init__(viewport)
        self._at = None  # where the left button went down, until it moves away
        self._on_click = on_click
        viewport.installEventFilter(self)

    @staticmethod
    def _far(a, b) -> bool:
        return abs(a.x() - b.x()) + abs(a.y() - b.y()) >= 3

    def eventFilter(self, obj, ev) -> bool:
        t = ev.type()
        if t == QEvent.MouseButtonPress and ev.button() == Qt.LeftButton:
            self._at = ev.position()
        elif t == QEvent.MouseMove and self._at is not None and self._far(ev.position(), self._at):
            self._at = None  # a drag (orbit, pan): not a click
        elif t == QEvent.MouseButtonRelease and ev.button() == Qt.LeftButton and self._at is not None:
            p, at, self._at = ev.position(), self._at, None
            if not self._far(p, at):
                QTimer.singleShot(0, self, lambda x=p.x(), y=p.y(): self._on_click(x, y))
        return False


class SpatialPanel(QScrollArea):
    """The Spatial dock's contents for ``viewport`` (see the module docstring)."""

    volumes_changed = Signal(str, int)  # kind, depth

    def __init__(self, viewport, parent=None):
        super().__init__(parent)
        self.vp = viewport
        self._sources: dict = {}  # scene serial -> the versions the BVH was refitted for
        self._depths = (None, 0, 0)  # (scene versions, combined depth, scene-graph depth)
        self.overlay = VolumeOverlay()
        self.last_hit = None
        self.kind_actions: dict = {}  # kind -> a checkable QAction (View > Bounding volumes)
        self._actions: dict = {}  # "culling" / "freeze" -> the View menu's actions, if bound
        self._stats = None
        self._shown_stats = None
        self.stats_updates = 0  # how often the labels were refreshed
        self.setWidgetResizable(True)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.setMinimumWidth(220)
        body = QWidget()
        lay = QVBoxLayout(body)
        lay.setContentsMargins(4, 4, 4, 4)
        lay.addWidget(self._culling_box())
        lay.addWidget(self._stats_box())
        lay.addWidget(self._volumes_box())
        lay.addWidget(self._pick_box())
        lay.addStretch(1)
        self.setWidget(body)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(REFRESH_MS)
        self._timer.timeout.connect(self._show_stats)
        viewport.frame_done.connect(self._frame)
        viewport.extra_overlays.append(self.overlay_scene)
        self._clicks = _ClickWatch(viewport, self._clicked)
        self.sync_culling()

    def sizeHint(self):
        from PySide6.QtCore import QSize

        return QSize(300, 520)

    # building -----------------------------------------------------------------------------
    def _culling_box(self) -> QGroupBox:
        box = QGroupBox("View-frustum culling")
        lay = QVBoxLayout(box)
        lay.setContentsMargins(6, 4, 6, 4)
        self.culling = QCheckBox("cull by the bounding volumes")
        self.culling.setToolTip("skip every subtree whose bounding volume is outside the view frustum")
        self.culling.toggled.connect(self._set_culling)
        self.freeze = QCheckBox("freeze culling")
        self.freeze.setToolTip("keep what this camera culls while you orbit away to see it "
                               "(the frozen camera's frustum is drawn)")
        self.freeze.toggled.connect(self._set_freeze)
        lay.addWidget(self.culling)
        lay.addWidget(self.freeze)
        return box

    def _stats_box(self) -> QGroupBox:
        box = QGroupBox("Last frame")
        form = compact_form(box)
        self.stat_labels = {}
        for attr, text, _fmt, tip in STAT_FIELDS:
            self.stat_labels[attr] = _label()
            self.stat_labels[attr].setToolTip(tip)
            form.addRow(text, self.stat_labels[attr])
        self.drawn_label = _label()
        form.addRow("drawn", self.drawn_label)
        self.cull_ms_label = _label()
        form.addRow("cull time", self.cull_ms_label)
        return box

    def _volumes_box(self) -> QGroupBox:
        box = QGroupBox("Bounding volumes")
        form = compact_form(box)
        self.kind = Combo(7)
        for k, text in KIND_LABELS.items():
            self.kind.addItem(text, k)
        self.kind.currentIndexChanged.connect(lambda _i: self._volumes_edited())
        form.addRow("show", self.kind)
        self.depth = IntSpin(0, 0, chars=3)
        self.depth.valueChanged.connect(lambda _v: self._volumes_edited())
        form.addRow("depth", self.depth)
        self.level_label = _label()
        form.addRow("level", self.level_label)
        self.count_label = _label()
        form.addRow("volumes", self.count_label)
        return box

    def _pick_box(self) -> QGroupBox:
        box = QGroupBox("Last pick (click in the view)")
        form = compact_form(box)
        self.pick_labels = {}
        for key in ("node", "triangle", "point", "normal", "distance"):
            self.pick_labels[key] = _label()
            form.addRow(key, self.pick_labels[key])
        return box

    # culling ------------------------------------------------------------------------------
    def sync_culling(self) -> None:
        """The check boxes follow the viewport (freeze needs culling on)."""
        vp = self.vp
        for w, on in ((self.culling, bool(getattr(vp, "culling", False))),
                      (self.freeze, getattr(vp, "frozen_viewproj", None) is not None)):
            w.blockSignals(True)
            w.setChecked(on)
            w.blockSignals(False)
        self.culling.setEnabled(hasattr(vp, "set_culling"))
        self.freeze.setEnabled(hasattr(vp, "set_freeze_culling") and self.culling.isChecked())

    def bind_culling_actions(self, culling, freeze=None) -> None:
        """Drive the View menu's checkable "Frustum culling" / "Freeze culling" actions (whose
        slots drive the viewport) instead of the viewport itself, and follow them."""
        self._actions = {"culling": culling, "freeze": freeze}
        for act in (culling, freeze):
            if act is not None:
                act.toggled.connect(self._action_toggled)

    def _action_toggled(self, _on: bool) -> None:
        self.sync_culling()

    def _drive(self, which: str, on: bool, direct) -> None:
        act = self._actions.get(which)
        if act is not None:
            act.setChecked(on)  # its slot sets the viewport (and the other action)
        elif direct is not None:
            direct(on)
        self.sync_culling()
        self.vp.update()

    def _set_culling(self, on: bool) -> None:
        self._drive("culling", on, getattr(self.vp, "set_culling", None))

    def _set_freeze(self, on: bool) -> None:
        self._drive("freeze", on, getattr(self.vp, "set_freeze_culling", None))

    # stats --------------------------------------------------------------------------------
    def _frame(self, stats) -> None:
        self._stats = stats
        if not self._timer.isActive():
            self._timer.start()

    def _show_stats(self) -> None:
        st = self._stats
        if st is None or st is self._shown_stats or not self.isVisible():
            return
        self._shown_stats = st
        self.stats_updates += 1
        self.sync_culling()
        for attr, _text, fmt, _tip in STAT_FIELDS:
            v = getattr(st, attr, None)
            self.stat_labels[attr].setText(NO_VALUE if v is None else fmt.format(v))
        inst, tris = getattr(st, "instances", None), getattr(st, "triangles", None)
        self.drawn_label.setText(f"{inst:,} instances, {tris:,} triangles")
        ms = getattr(st, "cull_ms", None)
        self.cull_ms_label.setText(NO_VALUE if ms is None else f"{ms:.2f} ms")
        self._refresh_depths()

    def _refresh_depths(self) -> None:
        """The depth spin's range, again when the scene's shape changed (while the dock shows:
        the deepest level builds the meshes' BVHs)."""
        scene = self.vp.scene
        if scene is not None and self.isVisible() and self._depths[0] != _scene_key(scene)[:3]:
            self._describe_depth()

    def showEvent(self, e) -> None:
        super().showEvent(e)
        self._shown_stats = None
        self._show_stats()
        self._refresh_depths()

    # bounding volumes ------------------------------------------------------------------------
    @property
    def volume_kind(self) -> str:
        return self.kind.currentData()

    def set_kind(self, kind: str) -> None:
        """Show ``kind`` ("off", "box" or "sphere") volumes (the View menu's choice)."""
        if kind not in KIND_LABELS:
            raise ValueError(f"bounding volumes: kind {kind!r} must be off, box or sphere")
        self.kind.setCurrentIndex(list(KIND_LABELS).index(kind))

    def set_depth(self, depth: int) -> None:
        self.depth.setValue(int(depth))

    def _volumes_edited(self) -> None:
        self.overlay.set_view(self.volume_kind, self.depth.value())
        self._describe_depth()
        act = self.kind_actions.get(self.volume_kind)
        if act is not None and not act.isChecked():
            act.setChecked(True)
        self.volumes_changed.emit(self.volume_kind, self.depth.value())
        self.vp.update()

    def _source(self, scene):
        """The scene's one ``SceneBVH`` (the one culling and picking use), refitted when the
        scene's matrices, state or topology changed since it was last read here."""
        if scene is None:
            return None
        bvh = scene_bvh(scene)
        key = _scene_key(scene)
        if self._sources.get(scene.serial) != key:
            bvh.refit()
            self._sources = {scene.serial: key}
        return bvh

    def overlay_scene(self):
        """The overlay Scene for this frame (the viewport's ``extra_overlays`` calls it), or
        None when nothing is shown.  Rebuilt only when what it shows changed."""
        scene = self.vp.scene
        frozen = getattr(self.vp, "frozen_viewproj", None)
        if scene is None or (self.volume_kind == "off" and frozen is None):
            if not self.overlay.empty:
                self.overlay.update(None, None, None)
            return None
        source = self._source(scene) if self.volume_kind != "off" else None
        try:
            if self.overlay.update(source, _scene_key(scene), frozen, scene.settings.clear_color):
                QTimer.singleShot(0, self, self._describe_depth)  # (not while painting)
        except ValueError as exc:  # a degenerate scene: say so, draw nothing
            self.count_label.setText(str(exc))
            return None
        return None if self.overlay.empty else self.overlay.scene

    def max_depth(self) -> int:
        """The deepest level there is: the scene graph's, then the mesh BVHs' inside it (kept
        until the scene's topology or state changes: it builds the meshes' BVHs)."""
        scene = self.vp.scene
        if scene is None:
            return 0
        key = _scene_key(scene)[:3]
        if self._depths[0] != key:
            src = self._source(scene)
            self._depths = (key, int(src.max_depth()), len(scene.cache.levels) - 1)
        return self._depths[1]

    def _describe_depth(self) -> None:
        top = self.max_depth()
        if self.depth.maximum() != top:
            self.depth.blockSignals(True)
            self.depth.setMaximum(top)
            self.depth.blockSignals(False)
            if self.overlay.depth != self.depth.value():  # (clamped to the new maximum)
                self._volumes_edited()
                return
        graph, d = self._depths[2], self.depth.value()
        if d <= graph:
            text = f"scene graph level {d} of {graph}" + (" (meshes higher up: their BVH nodes)" if d else "")
        else:
            text = f"mesh BVH levels (the scene graph ends at {graph})"
        self.level_label.setText(text)
        vols = self.overlay.volumes
        if self.volume_kind == "off" or vols is None:
            self.count_label.setText(NO_VALUE)
        else:
            mesh = int(np.count_nonzero(vols.node >= 0))
            text = f"{len(vols) - mesh:,} scene nodes, {mesh:,} mesh BVH nodes"
            if self.overlay.count < len(vols):
                text += f" ({self.overlay.count:,} of them drawn, spread evenly)"
            self.count_label.setText(text)

    # picking --------------------------------------------------------------------------------
    def _clicked(self, x: float, y: float) -> None:
        hit = getattr(self.vp, "last_hit", None) if hasattr(self.vp, "last_hit") else self.vp.pick_at(x, y)
        self.show_hit(hit)

    def show_hit(self, hit) -> None:
        """Show ``hit`` (a ``renderer.spatial.Hit``, or None for a miss)."""
        self.last_hit = hit
        lab = self.pick_labels
        if hit is None:
            for w in lab.values():
                w.setText(NO_VALUE)
            lab["node"].setText("nothing under the cursor")
            lab["node"].setToolTip("")
            return
        path = " / ".join(n.name for n in hit.path[1:]) or hit.node.name
        lab["node"].setText(breakable(path))
        lab["node"].setToolTip(path)
        lab["triangle"].setText(f"{hit.triangle:,}")
        lab["point"].setText(_vec(hit.point))
        normal = getattr(hit, "normal", None)
        lab["normal"].setText(NO_VALUE if normal is None else _vec(normal))
        lab["distance"].setText(f"{hit.distance:.4f}")

    def clear(self) -> None:
        """A new document: no pick, no volumes of the old scene."""
        self._sources = {}
        self._depths = (None, 0, 0)
        self.show_hit(None)
        self.pick_labels["node"].setText(NO_VALUE)
        self._refresh_depths()


def _scene_key(scene) -> tuple:
    """What the volumes depend on: the scene, its topology and state, then its matrices."""
    cache = scene.cache
    cache.update()
    return (scene.serial, scene.topology_version, scene.state_version, cache.world_version)
