"""The scene tree: a QTreeView over ``SceneModel`` with a search filter, multi-selection kept in
step with the shared ``Selection`` (both ways), in-place rename, visibility check boxes, drag
and drop to reparent (Ctrl+drag instances), an image file dropped on a texture or geometry
row to texture it (``widgets.image_drop``), and a context menu of the application's actions."""

from __future__ import annotations

from PySide6.QtCore import QItemSelection, QItemSelectionModel, QSortFilterProxyModel, Qt, QTimer, Signal
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHeaderView,
    QLineEdit,
    QMenu,
    QTreeView,
    QVBoxLayout,
    QWidget,
)

from .image_drop import accept_copy, dropped_file, extra_files_note, set_image_of
from .scene_model import MIME, SceneModel

__all__ = ["SceneTree", "TREE_BINDINGS"]

TREE_BINDINGS = [
    ("Drag a node onto another", "Move it there, keeping its world transform"),
    ("Ctrl + drag (or Ctrl + Shift + drag)", "Instance: share the node under the drop target too"),
    ("Drag onto the top or bottom edge of a row", "Put it before or after that row"),
    ("Drop an image file on a texture or geometry", "Use it as the texture's image (a geometry's own)"),
    ("F2, or double click", "Rename"),
    ("Check box", "Show or hide the node and what is below it"),
    ("Right click", "The node's menu: add, duplicate, instance, make unique, delete"),
    ("Type in the filter box", "Show only nodes whose name or kind matches"),
]


class _Filter(QSortFilterProxyModel):
    def __init__(self, parent=None):
        super().__init__(parent)
        self.setRecursiveFilteringEnabled(True)
        self.setFilterCaseSensitivity(Qt.CaseInsensitive)
        self.setFilterKeyColumn(-1)

    def data(self, index, role=Qt.DisplayRole):
        """A CSG node (drawn as a geometry) says so in the Kind column, with its operation and
        an icon of two overlapping solids."""
        if role in (Qt.DisplayRole, Qt.DecorationRole) and index.isValid():
            node = self.sourceModel().node_at(self.mapToSource(index))
            if node is not None and getattr(node, "file_kind", None) == "csg":
                if role == Qt.DecorationRole and index.column() == 0:
                    return _csg_icon()
                if role == Qt.DisplayRole and index.column() == 1:
                    return f"CSG {_CSG_SIGNS.get(node.operation, node.operation)}"
        return super().data(index, role)


_CSG_SIGNS = {"union": "\u222a", "intersection": "\u2229", "difference": "\u2212"}
_ICON = []


def _csg_icon():
    """Two overlapping discs, their common part darker: the course's CSG Venn picture."""
    if not _ICON:
        from PySide6.QtGui import QColor, QIcon, QPainter, QPainterPath, QPixmap

        pm = QPixmap(16, 16)
        pm.fill(Qt.transparent)
        p = QPainter(pm)
        p.setRenderHint(QPainter.Antialiasing)
        a, b = QPainterPath(), QPainterPath()
        a.addEllipse(1, 3, 10, 10)
        b.addEllipse(5, 3, 10, 10)
        p.fillPath(a.united(b), QColor(222, 150, 70))
        p.fillPath(a.intersected(b), QColor(140, 80, 30))
        p.end()
        _ICON.append(QIcon(pm))
    return _ICON[0]


class _TreeView(QTreeView):
    """Drops go to the model even onto the dragged node or below it: Qt's own view drops those
    silently, and the model refuses them with the reason (a cycle) for the status bar."""

    resized = Signal()  # the columns refit to the new width
    file_dropped = Signal(object, str, str)  # the (proxy) index a file was dropped on, the
    # file, a note on files not used; the slot sets ``file_taken`` when it took the file
    file_taken = False

    def resizeEvent(self, e):
        super().resizeEvent(e)
        self.resized.emit()

    def dragEnterEvent(self, e):
        if dropped_file(e.mimeData()) is not None:  # an image for a node (meshes: the window)
            accept_copy(e)  # a copy, never a move (the source would delete its file)
            return
        super().dragEnterEvent(e)

    def dragMoveEvent(self, e):
        if dropped_file(e.mimeData()) is not None:
            if self.indexAt(e.position().toPoint()).isValid():
                accept_copy(e)
            else:
                e.ignore()
            return
        super().dragMoveEvent(e)
        over = self.indexAt(e.position().toPoint())
        if not e.isAccepted() and e.mimeData().hasFormat(MIME) and over.isValid():
            e.acceptProposedAction()

    def dropEvent(self, e):
        path = dropped_file(e.mimeData())
        if path is not None:
            index = self.indexAt(e.position().toPoint())
            self.file_taken = False
            if index.isValid():
                self.file_dropped.emit(index, path, extra_files_note(e.mimeData()))
            if self.file_taken:
                accept_copy(e)
            else:
                e.ignore()  # refused: the drag source is told nothing was done
            return
        if not e.mimeData().hasFormat(MIME):
            return super().dropEvent(e)
        pos = e.position().toPoint()
        index = self.indexAt(pos)
        parent, row = self.rootIndex(), -1
        if index.isValid():
            rect = self.visualRect(index)
            margin = max(2, min(int(rect.height() / 5.5), 12))
            if pos.y() - rect.top() < margin and index.parent().isValid():
                parent, row = index.parent(), index.row()
            elif rect.bottom() - pos.y() < margin and index.parent().isValid() \
                    and not self.isExpanded(index):
                parent, row = index.parent(), index.row() + 1
            else:
                parent = index.siblingAtColumn(0)
        self.stopAutoScroll()
        self.setState(QAbstractItemView.NoState)
        self.viewport().update()
        if not parent.isValid():
            e.ignore()
            return
        proxy = self.model()
        src = proxy.mapToSource(parent)
        if 0 <= row < proxy.rowCount(parent):
            row = proxy.mapToSource(proxy.index(row, 0, parent)).row()
        elif row >= 0:
            row = proxy.sourceModel().rowCount(src)
        proxy.sourceModel().dropMimeData(e.mimeData(), e.dropAction(), row, 0, src)
        e.accept()


# context-menu actions that make no sense for the root (by their text without "&"): "first" if
# only the first selected node matters (Instance shares the first under the last selected)
ROOT_REFUSALS = {
    "Delete": ("any", "the root cannot be deleted"),
    "Duplicate": ("any", "the root cannot be duplicated (a scene has one root)"),
    "Instance": ("first", "the root cannot be shared under another node"),
    "Make unique": ("any", "the root is never shared, so it is already unique"),
}


class SceneTree(QWidget):
    message = Signal(str)

    def __init__(self, editor, selection, parent=None):
        super().__init__(parent)
        self.selection = selection
        self.model = SceneModel(editor, self)
        self.model.refused.connect(self.message)
        # a dropped node stays selected where it landed (as in Blender's outliner); after the
        # drag's own events, when the rows exist
        self.model.dropped.connect(lambda paths: QTimer.singleShot(0, lambda: self.selection.set(paths)))
        self.proxy = _Filter(self)
        self.proxy.setSourceModel(self.model)
        lay = QVBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        self.search = QLineEdit()
        self.search.setPlaceholderText("Filter by name or kind")
        self.search.setClearButtonEnabled(True)
        self.search.textChanged.connect(self._filter)
        lay.addWidget(self.search)
        self.view = _TreeView()
        self.view.setModel(self.proxy)
        self.view.setHeaderHidden(False)
        self.view.setIndentation(14)  # compact, as Blender's outliner: names and kinds fit 330 px
        self.view.setSelectionMode(QAbstractItemView.ExtendedSelection)
        self.view.setDragDropMode(QAbstractItemView.DragDrop)
        self.view.setDefaultDropAction(Qt.MoveAction)
        self.view.setDragEnabled(True)
        self.view.setAcceptDrops(True)
        self.view.setDropIndicatorShown(True)
        self.view.setTextElideMode(Qt.ElideMiddle)
        self.view.setEditTriggers(QAbstractItemView.DoubleClicked | QAbstractItemView.EditKeyPressed)
        self.view.setContextMenuPolicy(Qt.CustomContextMenu)
        self.view.customContextMenuRequested.connect(self._menu)
        self.view.selectionModel().selectionChanged.connect(self._tree_selection)
        self.view.file_dropped.connect(self._file_dropped)
        lay.addWidget(self.view)
        self.context_actions: list = []
        self._syncing = False
        # Kind is as wide as its longest label; Name takes the rest of the width, or its
        # contents where they need more (new rows, renames, expanding, File > New, a resize)
        header = self.view.header()
        header.setStretchLastSection(False)
        header.setSectionResizeMode(1, QHeaderView.ResizeToContents)
        self._refit = QTimer(self)
        self._refit.setSingleShot(True)
        self._refit.setInterval(0)
        self._refit.timeout.connect(self.fit_columns)
        for sig in (self.proxy.rowsInserted, self.proxy.modelReset, self.proxy.dataChanged,
                    self.proxy.layoutChanged, self.view.expanded, self.view.collapsed,
                    self.view.resized):
            sig.connect(lambda *_: self._refit.start())
        selection.changed.connect(self._selection_changed)

    def set_scene(self, scene) -> None:
        self.model.set_scene(scene)
        self.view.expandToDepth(1)
        self.fit_columns()
        if getattr(self, "_csg_unsub", None):
            self._csg_unsub()
        self._csg_unsub = scene.subscribe(self._csg_event) if scene is not None else None

    def _csg_event(self, ev) -> None:
        """A CSG node's operation is shown in the Kind column (``_Filter.data``): repaint it."""
        if ev.kind == "changed" and ev.field == "operation" and getattr(ev.node, "file_kind", None) == "csg":
            for idx in self.model.indexes_of(ev.node):
                kind = idx.siblingAtColumn(1)
                self.model.dataChanged.emit(kind, kind)

    MIN_NAME_WIDTH = 120  # below this the Name column scrolls rather than shrinking further

    def fit_columns(self) -> None:
        """Name fills what the Kind column leaves of the view; a name longer than that is elided
        in the middle (its tooltip has it whole), so the dock never scrolls sideways."""
        view = self.view
        spare = view.viewport().width() - view.header().sectionSize(1)
        view.setColumnWidth(0, max(self.MIN_NAME_WIDTH, spare))

    def _file_dropped(self, index, path: str, note: str = "") -> None:
        """An image file dropped on a row: the texture's image, or the geometry's own texture's
        (one undo step); the row is selected so the inspector shows it.  A refusal (not an
        image, not a texture or geometry) is one line in the status bar."""
        tree_path = self.model.path_at(self.proxy.mapToSource(index.siblingAtColumn(0)))
        if not tree_path or self.model.editor is None:
            return
        node = self.model.scene.find(tree_path[-1])
        try:
            scope = [self.model.scene.find(i) for i in tree_path]
            done = set_image_of(self.model.editor, node, path, scope=scope)
        except ValueError as exc:
            self.message.emit(str(exc))
            return
        self.view.file_taken = True
        self.selection.set([tuple(tree_path)])
        self.message.emit(done + note)

    def _filter(self, text):
        self.proxy.setFilterFixedString(text)
        if text:
            self.view.expandAll()

    # selection, both ways ------------------------------------------------------------------
    def _tree_selection(self, *_):
        if self._syncing:
            return
        paths = []
        for idx in self.view.selectionModel().selectedRows(0):
            p = self.model.path_at(self.proxy.mapToSource(idx))
            if p:
                paths.append(p)
        self._syncing = True
        try:
            self.selection.set(paths)
        finally:
            self._syncing = False

    def _selection_changed(self):
        if self._syncing:
            return
        self._syncing = True
        try:
            sel = QItemSelection()
            first = None
            for p in self.selection.paths:
                idx = self.proxy.mapFromSource(self.model.index_for_path(p))
                if idx.isValid():
                    sel.select(idx, idx.siblingAtColumn(1))
                    first = first or idx
                    parent = idx.parent()
                    while parent.isValid():
                        self.view.expand(parent)
                        parent = parent.parent()
            self.view.selectionModel().select(
                sel, QItemSelectionModel.ClearAndSelect | QItemSelectionModel.Rows
            )
            if first is not None:
                self.view.scrollTo(first)
                self.view.selectionModel().setCurrentIndex(first, QItemSelectionModel.NoUpdate)
        finally:
            self._syncing = False

    def index_of_path(self, path):
        return self.proxy.mapFromSource(self.model.index_for_path(path))

    def edit_current(self):
        idx = self.view.currentIndex()
        if idx.isValid():
            self.view.edit(idx.siblingAtColumn(0))

    def _refusal(self, action) -> str | None:
        """Why ``action`` does nothing for the selection (the root selected), or ``None``."""
        paths = self.selection.paths
        if not paths:
            return None
        text = action.text().replace("&", "")
        for prefix, (which, why) in ROOT_REFUSALS.items():
            if text.startswith(prefix):
                roots = [p for p in (paths[:1] if which == "first" else paths) if len(p) == 1]
                return why if roots else None
        return None

    def _menu(self, pos):
        if not self.context_actions:
            return
        menu = QMenu(self)
        menu.setToolTipsVisible(True)
        for a in self.context_actions:
            if a is None:
                menu.addSeparator()
            elif isinstance(a, QMenu):
                menu.addMenu(a)
            elif (why := self._refusal(a)) is not None:
                # a disabled stand-in: the window's action (and its shortcut) stays as it is
                stand_in = menu.addAction(a.icon(), a.text())
                stand_in.setShortcut(a.shortcut())
                stand_in.setEnabled(False)
                stand_in.setToolTip(why)
                stand_in.setStatusTip(why)
            else:
                menu.addAction(a)
        self._exec_menu(menu, self.view.viewport().mapToGlobal(pos))
        menu.deleteLater()

    def _exec_menu(self, menu, global_pos) -> None:
        menu.exec(global_pos)
