"""The BSP tree dock (the course's 2.5.1 and 2.6.1): build a tree from the scene's polygons,
read its statistics, browse it, see its planes in the viewport and the orders it gives.

- Build: from the whole scene or the selected subtree (the selection's current path), with a
  partition strategy (``renderer.spatial.bsp.STRATEGIES``) and, for "mixed", its weight.  A
  build reads the scene; it changes nothing in the document, so it is not an undo step.
- Statistics: nodes, depth, polygons before and after splitting, splits, build time.
- The tree: a ``QTreeWidget`` whose items are filled in when they are expanded (a tree of ten
  thousand nodes costs one item until the user opens it).  Each item names its side ("front"
  or "back" of its parent), its plane (normal, d) and its coincident polygons and their owners.
  Hovering an item (or selecting it) highlights the node in the viewport: its polygons, its
  plane clipped to its cell and an arrow to its front side (``renderer.bsp_overlay``).
- Partition planes: every node's plane, clipped to the box and its cell, to a chosen depth.
- From the eye: the visibility order of the objects near to far (the course's figure 2.13 walk:
  a polygon split by a plane is listed once per piece, marked ``*`` as the course's E*), the
  nearest object, and the object hit by the ray through the middle of the view; refreshed
  80 ms after the camera moves (so at most about twelve times a second while it moves).  "Find
  the eye's cell" opens the tree down the eye's side of every plane (figure 2.13(d)).
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QEvent, Qt, QTimer, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QFormLayout,
    QGroupBox,
    QHeaderView,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QScrollArea,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from renderer import math as fm
from renderer.bsp_overlay import BSPOverlay, node_text, scene_soup, visibility_runs
from renderer.spatial.bsp import STRATEGIES, build_bsp

from .busy import busy
from .inputs import Combo, IntSpin, Spin

__all__ = ["BSPPanel", "STRATEGY_LABELS", "LIST_LIMIT"]

STRATEGY_LABELS = {
    "first": "first polygon (course)",
    "least_splits": "least splits",
    "balanced": "most balanced",
    "mixed": "mixed (weight)",
    "axis": "axis aligned",
}
SOURCES = ("whole scene", "selected subtree")
DIRECTIONS = ("near to far", "far to near (painter)")
LIST_LIMIT = 500  # rows of the visibility list (the rest are counted, not listed)
NODE_ROLE = Qt.UserRole
FILLED_ROLE = Qt.UserRole + 1


def _row(form: QFormLayout, label: str, widget) -> None:
    form.addRow(label, widget)


def _form(box) -> QFormLayout:
    f = QFormLayout(box)
    f.setContentsMargins(6, 4, 6, 4)
    f.setVerticalSpacing(3)
    f.setRowWrapPolicy(QFormLayout.WrapLongRows)
    f.setFieldGrowthPolicy(QFormLayout.AllNonFixedFieldsGrow)
    f.setLabelAlignment(Qt.AlignRight | Qt.AlignVCenter)
    return f


class BSPPanel(QScrollArea):
    """The BSP tree dock's widget; its ``overlays`` go in ``Viewport.extra_overlays``."""

    built = Signal()  # a tree was built (or cleared)
    orders_changed = Signal()  # the traversal lists were refreshed for a new eye

    def __init__(self, doc, selection, viewport, report, parent=None):
        super().__init__(parent)
        self.doc, self.selection, self.vp, self.report = doc, selection, viewport, report
        self.setWidgetResizable(True)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.setMinimumWidth(220)
        self.tree = None  # the BSPTree shown
        self.names: dict[int, str] = {}  # owner (WorldCache instance) -> label, at build time
        self.paths: dict[int, tuple] = {}  # owner -> its path of node ids, at build time
        self.overlay = BSPOverlay()
        self.eye = None  # where the orders were computed from
        self.runs = (np.zeros(0, np.int64), np.zeros(0, bool))
        self.nearest = None  # owner
        self.ray_hit = None  # (distance, fragment, owner) or None
        self.stale = False
        self._unsub = [None]  # the scene subscription's undo, in a box a closure can hold
        box = self._unsub
        self.destroyed.connect(lambda *_a: BSPPanel._unsubscribe(box))

        body = QWidget()
        lay = QVBoxLayout(body)
        lay.setContentsMargins(4, 4, 4, 4)
        lay.setSpacing(6)
        self.setWidget(body)

        build = QGroupBox("Build")
        f = _form(build)
        self.source = Combo(10)
        self.source.addItems(list(SOURCES))
        self.source.setToolTip("the polygons of every drawn geometry, or only those under the "
                               "selected node (the tree's or the viewport's selection)")
        _row(f, "polygons of", self.source)
        self.strategy = Combo(10)
        for key in STRATEGIES:
            self.strategy.addItem(STRATEGY_LABELS.get(key, key), key)
        self.strategy.setToolTip(
            "how each node's partition plane is chosen: the first polygon of the list (as the "
            "course's Build_BSP_Tree), the candidate that splits fewest polygons, the one that "
            "balances front and back best, a weighted mix of both, or axis-aligned planes at "
            "the median")
        _row(f, "strategy", self.strategy)
        self.weight = Spin(0.0, 1.0, decimals=2, step=0.05, chars=4)
        self.weight.setValue(0.5)
        self.weight.setToolTip("mixed: score = weight x splits + (1 - weight) x |front - back|")
        _row(f, "weight", self.weight)
        self.build_button = QPushButton("Build")
        self.build_button.setToolTip("build the BSP tree (reads the scene, changes nothing)")
        self.build_button.clicked.connect(self.build)
        f.addRow(self.build_button)
        self.strategy.currentIndexChanged.connect(self._strategy_changed)
        self._strategy_changed()
        lay.addWidget(build)

        stats = QGroupBox("Statistics")
        f = _form(stats)
        self.stat_labels = {}
        for key, label in (("nodes", "nodes"), ("depth", "depth"), ("polygons_in", "polygons"),
                           ("polygons_out", "after splitting"), ("splits", "splits"),
                           ("seconds", "build time")):
            lab = QLabel("-")
            lab.setTextInteractionFlags(Qt.TextSelectableByMouse)
            self.stat_labels[key] = lab
            _row(f, label, lab)
        self.stale_label = QLabel()
        self.stale_label.setWordWrap(True)
        self.stale_label.setStyleSheet("color: #b60")
        self.stale_label.hide()
        f.addRow(self.stale_label)
        lay.addWidget(stats)

        tree_box = QGroupBox("Tree (hover a node to see it)")
        tl = QVBoxLayout(tree_box)
        tl.setContentsMargins(4, 4, 4, 4)
        self.tree_widget = QTreeWidget()
        self.tree_widget.setHeaderHidden(True)
        self.tree_widget.setColumnCount(1)
        self.tree_widget.header().setSectionResizeMode(0, QHeaderView.Stretch)
        self.tree_widget.header().setStretchLastSection(True)
        self.tree_widget.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.tree_widget.setTextElideMode(Qt.ElideRight)
        self.tree_widget.setIndentation(12)
        self.tree_widget.setUniformRowHeights(True)
        self.tree_widget.setMouseTracking(True)
        self.tree_widget.setMinimumHeight(160)
        self.tree_widget.itemExpanded.connect(self._fill)
        self.tree_widget.itemEntered.connect(lambda it, _c: self.hover_item(it))
        self.tree_widget.currentItemChanged.connect(lambda it, _p: self.hover_item(it))
        self.tree_widget.viewport().installEventFilter(self)
        tl.addWidget(self.tree_widget)
        lay.addWidget(tree_box)

        planes = QGroupBox("Partition planes")
        f = _form(planes)
        self.show_planes = QCheckBox("show partition planes")
        self.show_planes.setToolTip("every node's plane clipped to the polygons' box and to the "
                                    "node's cell, coloured by depth (root red ... deepest blue)")
        self.show_planes.toggled.connect(self._planes_changed)
        f.addRow(self.show_planes)
        self.max_depth = IntSpin(0, 64, chars=3)
        self.max_depth.setValue(6)
        self.max_depth.setToolTip("the deepest level of planes drawn (the root is depth 0)")
        self.max_depth.valueChanged.connect(self._planes_changed)
        _row(f, "max depth", self.max_depth)
        lay.addWidget(planes)

        eye = QGroupBox("From the eye")
        el = QVBoxLayout(eye)
        el.setContentsMargins(4, 4, 4, 4)
        ef = QFormLayout()
        ef.setContentsMargins(0, 0, 0, 0)
        ef.setRowWrapPolicy(QFormLayout.WrapLongRows)
        ef.setFieldGrowthPolicy(QFormLayout.AllNonFixedFieldsGrow)
        self.direction = Combo(10)
        self.direction.addItems(list(DIRECTIONS))
        self.direction.setToolTip("near to far: the visibility order (the course's figure 2.13 "
                                  "walk); far to near: the order Draw_BSP_Tree paints in")
        self.direction.currentIndexChanged.connect(self._direction_changed)
        ef.addRow("order", self.direction)
        el.addLayout(ef)
        self.order_note = QLabel("visibility order, near to far")
        self.order_note.setWordWrap(True)
        el.addWidget(self.order_note)
        self.order_list = QListWidget()
        self.order_list.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.order_list.setTextElideMode(Qt.ElideRight)
        self.order_list.setUniformItemSizes(True)
        self.order_list.setMinimumHeight(110)
        self.order_list.setToolTip("objects near to far from the eye (Draw_BSP_Tree walked front "
                                   "to back); * marks a piece of a polygon the build split; "
                                   "click a row to select its object")
        self.order_list.itemClicked.connect(self._select_row)
        el.addWidget(self.order_list)
        self.nearest_label = QLabel("nearest object: -")
        self.nearest_label.setWordWrap(True)
        self.ray_label = QLabel("centre ray: -")
        self.ray_label.setWordWrap(True)
        el.addWidget(self.nearest_label)
        el.addWidget(self.ray_label)
        self.eye_button = QPushButton("Find the eye's cell in the tree")
        self.eye_button.setToolTip("the course's walk of figure 2.13(d): down the eye's side of "
                                   "every plane, to the leaf whose cell holds the eye")
        self.eye_button.clicked.connect(self.reveal_eye)
        el.addWidget(self.eye_button)
        lay.addWidget(eye)
        lay.addStretch(1)

        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(80)  # at most about 12 refreshes a second while it moves
        self._timer.timeout.connect(self.update_orders)
        viewport.view_changed.connect(self._view_changed)
        doc.scene_replaced.connect(self._scene_replaced)
        self._subscribe()

    # the viewport --------------------------------------------------------------------------
    @property
    def overlays(self) -> list:
        """For ``Viewport.extra_overlays``, in this order: the partition planes, the hovered
        node's fill, its outline, plane and arrow (each a callable giving a Scene or None)."""
        ov = self.overlay
        return [ov.planes_or_none, ov.fill_or_none, ov.highlight_or_none]

    def _redraw(self) -> None:
        self.vp.update()

    # scene ---------------------------------------------------------------------------------
    def _subscribe(self) -> None:
        if self._unsub[0] is not None:
            self._unsub[0]()
        self._unsub[0] = self.doc.scene.subscribe(self._scene_event)

    @staticmethod
    def _unsubscribe(box) -> None:
        """On destruction (the document may outlive the panel): leave the scene's listeners."""
        if box[0] is not None:
            box[0]()
            box[0] = None

    # edits that cannot move, add, remove, show or hide a polygon
    _HARMLESS_KINDS = ("camera", "light", "material", "texture")

    def _scene_event(self, ev) -> None:
        if ev.kind.startswith("about_to") or ev.field in ("name", "active_camera"):
            return
        node_kind = getattr(ev.node, "kind", None)
        if ev.kind == "changed" and node_kind in self._HARMLESS_KINDS and ev.field != "visible":
            return
        if self.tree is not None and not self.stale:
            self.stale = True
            self.stale_label.setText("the scene changed since this build: Build again")
            self.stale_label.show()

    def _scene_replaced(self) -> None:
        self._subscribe()
        self.set_tree(None)

    # build ---------------------------------------------------------------------------------
    def _strategy_changed(self) -> None:
        self.weight.setEnabled(self.strategy.currentData() == "mixed")

    def build(self) -> bool:
        """Build from the chosen source with the chosen strategy; False (and one line in the
        status bar) when there is nothing to build from or the input is refused."""
        scene = self.doc.scene
        key = self.strategy.currentData()
        subtree = self.source.currentText() == "selected subtree"
        with busy():
            try:
                soup = scene_soup(scene, (self.selection.current or ()) if subtree else None)
                if soup.polygon_count == 0:
                    raise ValueError("BSP: no polygons to build from (every triangle of the "
                                     "visible geometry has zero area)")
                tree = build_bsp(soup, strategy=key, weight=float(self.weight.value()))
            except ValueError as exc:
                self.report(str(exc))
                return False
            cache = scene.cache
            paths = {int(o): tuple(n.id for n in cache.path(int(o)))
                     for o in np.unique(tree.polygons.owner) if 0 <= o < len(cache.nodes)}
            self.set_tree(tree, self._names(scene, tree), paths)
        s = tree.stats
        self.report(f"BSP tree ({STRATEGY_LABELS.get(key, key)}): {s['nodes']} nodes, depth "
                    f"{s['depth']}, {s['polygons_in']} -> {s['polygons_out']} polygons")
        return True

    @staticmethod
    def _names(scene, tree) -> dict:
        """A label per owner: the node's name; where names repeat (a shared mesh), the parent's
        name before it ("T3 / Cube"), and where that repeats too, the instance index."""
        cache = scene.cache
        owners = sorted({int(o) for o in tree.polygons.owner})

        def label(o, with_parent):
            if not 0 <= o < len(cache.nodes):
                return f"#{o}"
            path = cache.path(o)
            name = path[-1].name
            return f"{path[-2].name} / {name}" if with_parent and len(path) > 1 else name

        out = {o: label(o, False) for o in owners}
        for step in (1, 2):
            counts: dict[str, int] = {}
            for name in out.values():
                counts[name] = counts.get(name, 0) + 1
            out = {o: n if counts[n] == 1 else (label(o, True) if step == 1 else f"{n} [{o}]")
                   for o, n in out.items()}
        return out

    def set_tree(self, tree, names=None, paths=None) -> None:
        """Show ``tree`` (or nothing for None): statistics, the tree's root, the overlay and
        the orders from the current eye.  ``names`` and ``paths`` map owners to labels and
        to paths of node ids."""
        self.tree = tree
        self.names = dict(names or {})
        self.paths = dict(paths or {})
        self.stale = False
        self.stale_label.hide()
        s = tree.stats if tree is not None else {}
        for key, lab in self.stat_labels.items():
            v = s.get(key)
            if v is None:
                lab.setText("-")
            elif key == "seconds":
                lab.setText(f"{1e3 * v:.1f} ms")
            else:
                lab.setText(f"{int(v):,}")
        self.tree_widget.clear()
        with busy():
            self.overlay.set_tree(tree if tree is not None and tree.node_count else None)
            self.overlay.set_planes(self.show_planes.isChecked(), self.max_depth.value())
        if tree is not None and tree.node_count:
            self.tree_widget.addTopLevelItem(self._item(0, "root"))
        self.eye = None
        self.update_orders()
        self._redraw()
        self.built.emit()

    # the tree widget -----------------------------------------------------------------------
    def _item(self, node: int, side: str) -> QTreeWidgetItem:
        text, tip = node_text(self.tree, node, side, self.names)
        it = QTreeWidgetItem([text])
        it.setToolTip(0, tip)
        it.setData(0, NODE_ROLE, int(node))
        it.setData(0, FILLED_ROLE, False)
        has = self.tree.front[node] >= 0 or self.tree.back[node] >= 0
        it.setChildIndicatorPolicy(QTreeWidgetItem.ShowIndicator if has
                                   else QTreeWidgetItem.DontShowIndicator)
        return it

    def _fill(self, item: QTreeWidgetItem) -> None:
        """Make an item's children the first time it is expanded."""
        if item.data(0, FILLED_ROLE) or self.tree is None:
            return
        item.setData(0, FILLED_ROLE, True)
        node = int(item.data(0, NODE_ROLE))
        for side, child in (("front", self.tree.front[node]), ("back", self.tree.back[node])):
            if child >= 0:
                item.addChild(self._item(int(child), side))

    def reveal_eye(self) -> None:
        """Open the tree along ``BSPTree.eye_path`` from the viewport's eye and select the last
        node on it (so the viewport shows that node and its cell)."""
        if self.tree is None or self.tree.node_count == 0:
            self.report("build a BSP tree first")
            return
        eye, _fwd = self.eye_and_forward()
        path = self.tree.eye_path(eye)
        item = self.tree_widget.topLevelItem(0)
        for node, _side in path[1:]:
            item.setExpanded(True)  # (fills its children)
            item = next(item.child(k) for k in range(item.childCount())
                        if self.item_node(item.child(k)) == node)
        self.tree_widget.setCurrentItem(item)
        self.tree_widget.scrollToItem(item)
        sides = "".join({1: "F", -1: "B", 0: "0"}[sd] for _n, sd in path)
        self.report(f"the eye is in the cell of node {path[-1][0]} (depth {len(path) - 1}; "
                    f"its side of each plane from the root: {sides})")

    def item_node(self, item) -> int | None:
        return None if item is None else int(item.data(0, NODE_ROLE))

    def hover_item(self, item) -> None:
        """Highlight ``item``'s node in the viewport (None: the selected item's, if any)."""
        if item is None:
            item = self.tree_widget.currentItem()
        if self.tree is None:
            return
        self.overlay.set_highlight(self.item_node(item))
        self._redraw()

    def eventFilter(self, obj, ev) -> bool:
        tw = getattr(self, "tree_widget", None)  # (QScrollArea filters events of its own too)
        if tw is not None and obj is tw.viewport() and ev.type() == QEvent.Leave:
            self.hover_item(None)  # back to the selected node
        return super().eventFilter(obj, ev)

    # planes --------------------------------------------------------------------------------
    def _planes_changed(self, *_a) -> None:
        with busy():
            self.overlay.set_planes(self.show_planes.isChecked(), self.max_depth.value())
        self._redraw()

    # orders from the eye -------------------------------------------------------------------
    def _view_changed(self) -> None:
        if self.tree is not None and not self._timer.isActive():
            self._timer.start()

    def eye_and_forward(self):
        """The viewport's eye and the direction through the middle of the view (world)."""
        view, _proj = self.vp.view_projection()
        inv = fm.invert(np.asarray(view, dtype=np.float64))
        return inv[:3, 3].copy(), -inv[:3, 2].copy()

    def _direction_changed(self) -> None:
        self.eye = None  # list again
        self.update_orders()

    def _select_row(self, item) -> None:
        """A row of the visibility list selects its object (unless the scene changed since
        the build: the owner's path may be gone)."""
        path = self.paths.get(int(item.data(NODE_ROLE)))
        if path is None or self.stale:
            self.report("the scene changed since this BSP was built: Build again to select "
                        "from its list")
            return
        try:
            self.doc.scene.find(path[-1])
        except ValueError:
            return
        self.selection.set([path])

    def update_orders(self) -> None:
        """Visibility order, nearest object and centre-ray hit from the viewport's eye."""
        if self.tree is None or self.tree.node_count == 0:
            self.runs = (np.zeros(0, np.int64), np.zeros(0, bool))
            self.nearest = self.ray_hit = None
            self.order_list.clear()
            self.order_note.setText("visibility order, near to far (build a tree first)")
            self.nearest_label.setText("nearest object: -")
            self.ray_label.setText("centre ray: -")
            return
        eye, fwd = self.eye_and_forward()
        if self.eye is not None and np.array_equal(eye, self.eye[0]) and np.array_equal(
                fwd, self.eye[1]):
            return
        self.eye = (eye, fwd)
        owners, split = visibility_runs(self.tree, eye)
        self.runs = (owners, split)  # near to far, whichever way the list shows them
        far_first = self.direction.currentIndex() == 1
        if far_first:  # the runs of back_to_front are those of front_to_back, reversed
            owners, split = owners[::-1], split[::-1]
        self.order_list.setUpdatesEnabled(False)
        self.order_list.clear()
        for k, (o, s) in enumerate(zip(owners[:LIST_LIMIT], split[:LIST_LIMIT], strict=True)):
            it = QListWidgetItem(f"{k + 1}. {self.names.get(int(o), f'#{o}')}{'*' if s else ''}")
            it.setData(NODE_ROLE, int(o))
            self.order_list.addItem(it)
        self.order_list.setUpdatesEnabled(True)
        more = f"; the first {LIST_LIMIT} listed" if len(owners) > LIST_LIMIT else ""
        self.order_note.setText(
            f"{'painter order, far to near' if far_first else 'visibility order, near to far'}"
            f", from the eye at ({eye[0]:.2f}, {eye[1]:.2f}, "
            f"{eye[2]:.2f}): {len(owners)} run{'' if len(owners) == 1 else 's'}{more}")
        self.nearest = self.tree.nearest_object(eye)
        self.nearest_label.setText("nearest object: " + (
            "-" if self.nearest is None else self.names.get(self.nearest, f"#{self.nearest}")))
        hit = self.tree.ray(eye, fwd)
        if hit is None:
            self.ray_hit = None
            self.ray_label.setText("centre ray: hits nothing")
        else:
            t, frag, owner = hit
            self.ray_hit = (t * float(np.linalg.norm(fwd)), frag, owner)
            self.ray_label.setText(f"centre ray: {self.names.get(owner, f'#{owner}')} at "
                                   f"{self.ray_hit[0]:.3f}")
        self.orders_changed.emit()
