"""``SceneModel``: a QAbstractItemModel adapter over the scene graph (a DAG).

Each item is a *path* from the root (a shared node appears once per parent, marked as shared
everywhere it appears).  The model owns no data: it answers from the scene and follows the
scene's paired events, turning ``about_to_insert``/``inserted`` into
``beginInsertRows``/``endInsertRows`` (and the same for removal).  When the parent that gains
or loses a child is itself shared, its rows change in several places at once, which Qt's
row signals cannot express in one pair, so the model resets instead.

Edits (rename, visibility, drag and drop) go to the ``SceneEditor``; a refused drop (a cycle,
say) is reported through ``refused`` with the reason.
"""

from __future__ import annotations

import json

from PySide6.QtCore import QAbstractItemModel, QMimeData, QModelIndex, Qt, Signal

__all__ = ["SceneModel", "MIME", "SHARED_MARK"]

MIME = "application/x-frustum-paths"
# "shared by n parents": U+00D7 is in every shipped font (DejaVu has no U+29C9, which drew a box)
SHARED_MARK = "\u00d7"
KIND_LABELS = {
    "group": "Group", "transform": "Transform", "geometry": "Geometry", "material": "Material",
    "light": "Light", "camera": "Camera", "switch": "Switch", "render_state": "Render state",
    "texture": "Texture", "csg": "CSG", "redisplay": "Redisplay", "shape": "Shape",
}


class _Item:
    __slots__ = ("path", "parent")

    def __init__(self, path: tuple[str, ...], parent):
        self.path = path
        self.parent = parent


class SceneModel(QAbstractItemModel):
    refused = Signal(str)
    dropped = Signal(list)  # the paths of the nodes a drop moved or instanced, where they are now

    def __init__(self, editor=None, parent=None):
        super().__init__(parent)
        self.editor = editor
        self.scene = None
        self._items: dict[tuple[str, ...], _Item] = {}
        self._unsubscribe = None
        self._pending_reset = False

    # scene binding -----------------------------------------------------------------------
    def set_scene(self, scene) -> None:
        self.beginResetModel()
        if self._unsubscribe:
            self._unsubscribe()
        self.scene = scene
        self._items.clear()
        self._unsubscribe = scene.subscribe(self._on_event) if scene is not None else None
        self.endResetModel()

    def _item(self, path, parent) -> _Item:
        it = self._items.get(path)
        if it is None:
            it = self._items[path] = _Item(path, parent)
        return it

    def _node(self, item: _Item):
        return self.scene.find(item.path[-1])

    def node_at(self, index: QModelIndex):
        if not index.isValid():
            return None
        return self._node(index.internalPointer())

    def path_at(self, index: QModelIndex):
        return index.internalPointer().path if index.isValid() else None

    def indexes_of(self, node) -> list[QModelIndex]:
        """Every index (one per path) at which ``node`` appears."""
        if self.scene is None or node not in self.scene:
            return []
        return [self.index_for_path(tuple(n.id for n in p)) for p in self.scene.paths(node)]

    def index_for_path(self, path) -> QModelIndex:
        if self.scene is None or not path or path[0] != self.scene.root.id:
            return QModelIndex()
        index = self.index(0, 0)
        node = self.scene.root
        for nid in path[1:]:
            kids = node.children
            row = next((i for i, c in enumerate(kids) if c.id == nid), None)
            if row is None:
                return QModelIndex()
            index = self.index(row, 0, index)
            node = kids[row]
        return index

    # events ---------------------------------------------------------------------------------
    def _on_event(self, ev) -> None:
        kind = ev.kind
        if kind in ("about_to_insert", "about_to_remove"):
            parents = self.indexes_of(ev.parent)
            if len(parents) == 1:
                if kind == "about_to_insert":
                    self.beginInsertRows(parents[0], ev.index, ev.index)
                else:
                    self.beginRemoveRows(parents[0], ev.index, ev.index)
                self._pending_reset = False
            else:
                self.beginResetModel()
                self._pending_reset = True
        elif kind in ("inserted", "removed"):
            if self._pending_reset:
                self._items.clear()
                self.endResetModel()
                self._pending_reset = False
            elif kind == "inserted":
                self.endInsertRows()
                self._refresh_shared(ev.node)
            else:
                self._forget_below(ev.parent, ev.node)
                self.endRemoveRows()
                self._refresh_shared(ev.node)
        elif kind == "changed" and ev.node is not None and ev.field in ("name", "visible"):
            for idx in self.indexes_of(ev.node):
                self.dataChanged.emit(idx, idx.siblingAtColumn(1))

    def _forget_below(self, parent, node) -> None:
        """Drop the cached items of the removed occurrence(s) of ``node`` under ``parent``."""
        gone = [p for p in self._items if len(p) >= 2 and p[-2] == parent.id and p[-1] == node.id]
        for path in gone:
            for q in [q for q in self._items if q[: len(path)] == path]:
                del self._items[q]

    def _refresh_shared(self, node) -> None:
        # the "shared" mark of a node changes everywhere it appears
        if self.scene is not None and node in self.scene:
            for idx in self.indexes_of(node):
                self.dataChanged.emit(idx, idx.siblingAtColumn(1))

    # structure ------------------------------------------------------------------------------
    def index(self, row, column, parent=QModelIndex()) -> QModelIndex:
        if self.scene is None or column not in (0, 1) or row < 0:
            return QModelIndex()
        if not parent.isValid():
            if row != 0:
                return QModelIndex()
            return self.createIndex(0, column, self._item((self.scene.root.id,), None))
        pitem = parent.internalPointer()
        kids = self._node(pitem).children
        if row >= len(kids):
            return QModelIndex()
        return self.createIndex(row, column, self._item(pitem.path + (kids[row].id,), pitem))

    def parent(self, index=QModelIndex()) -> QModelIndex:
        if not index.isValid():
            return QModelIndex()
        pitem = index.internalPointer().parent
        if pitem is None:
            return QModelIndex()
        if pitem.parent is None:
            return self.createIndex(0, 0, pitem)
        gp = self._node(pitem.parent)
        row = next(i for i, c in enumerate(gp.children) if c.id == pitem.path[-1])
        return self.createIndex(row, 0, pitem)

    def rowCount(self, parent=QModelIndex()) -> int:
        if self.scene is None:
            return 0
        if not parent.isValid():
            return 1
        if parent.column() != 0:
            return 0
        return len(self._node(parent.internalPointer()).children)

    def columnCount(self, parent=QModelIndex()) -> int:
        return 2

    def headerData(self, section, orientation, role=Qt.DisplayRole):
        if orientation == Qt.Horizontal and role == Qt.DisplayRole:
            return ("Name", "Kind")[section] if section in (0, 1) else None
        return None

    # data -----------------------------------------------------------------------------------
    def data(self, index, role=Qt.DisplayRole):
        if not index.isValid():
            return None
        node = self._node(index.internalPointer())
        shared = len(node.parents) > 1
        if role == Qt.DisplayRole:
            if index.column() == 1:
                kind = getattr(node, "file_kind", node.kind)  # a CSG node draws as a geometry
                return KIND_LABELS.get(kind, kind)
            return f"{node.name}  {SHARED_MARK}{len(node.parents)}" if shared else node.name
        if role == Qt.EditRole and index.column() == 0:
            return node.name
        if role == Qt.CheckStateRole and index.column() == 0:
            return Qt.Checked if node.visible else Qt.Unchecked
        if role == Qt.ToolTipRole:
            extra = f"; shared by {len(node.parents)} parents" if shared else ""
            kind = getattr(node, "file_kind", node.kind)
            return f"{KIND_LABELS.get(kind, kind)} '{node.name}' (id {node.id}){extra}"
        if role == Qt.FontRole and shared:
            from PySide6.QtGui import QFont

            f = QFont()
            f.setItalic(True)
            return f
        return None

    def flags(self, index):
        if not index.isValid():
            return Qt.ItemIsDropEnabled
        f = Qt.ItemIsEnabled | Qt.ItemIsSelectable | Qt.ItemIsDropEnabled
        if index.column() == 0:
            f |= Qt.ItemIsEditable | Qt.ItemIsUserCheckable
            if index.parent().isValid():
                f |= Qt.ItemIsDragEnabled
        return f

    def setData(self, index, value, role=Qt.EditRole) -> bool:
        if not index.isValid() or self.editor is None or index.column() != 0:
            return False
        node = self._node(index.internalPointer())
        try:
            if role == Qt.EditRole:
                name = str(value).strip()
                if not name or name == node.name:
                    return False
                self.editor.set_fields(node, {"name": name}, f"Rename {node.name} to {name}")
                return True
            if role == Qt.CheckStateRole:
                state = value.value if hasattr(value, "value") else value
                visible = Qt.CheckState(state) == Qt.Checked
                self.editor.set_fields(node, {"visible": visible},
                                       f"{'Show' if visible else 'Hide'} {node.name}")
                return True
        except ValueError as exc:
            self.refused.emit(str(exc))
        return False

    # drag and drop ----------------------------------------------------------------------------
    # Qt picks the action from the modifiers (QPlatformDrag::defaultAction): none moves, Ctrl
    # copies, Ctrl+Shift (or Alt) links.  Copy and link both instance (share) the node: the
    # README's Ctrl+drag.  Without Copy here, Qt would turn a Ctrl+drag into a move.
    DRAG_ACTIONS = Qt.MoveAction | Qt.CopyAction | Qt.LinkAction

    def supportedDropActions(self):
        return self.DRAG_ACTIONS

    def supportedDragActions(self):
        return self.DRAG_ACTIONS

    def mimeTypes(self):
        return [MIME]

    def mimeData(self, indexes):
        paths = []
        for i in indexes:
            if i.isValid() and i.column() == 0:
                paths.append(list(i.internalPointer().path))
        md = QMimeData()
        md.setData(MIME, json.dumps(paths).encode())
        return md

    def canDropMimeData(self, data, action, row, column, parent) -> bool:
        return data.hasFormat(MIME) and parent.isValid()

    def dropMimeData(self, data, action, row, column, parent) -> bool:
        if not data.hasFormat(MIME) or not parent.isValid() or self.editor is None:
            return False
        target = self._node(parent.internalPointer())
        try:
            paths = json.loads(bytes(data.data(MIME)).decode())
        except ValueError:
            return False
        base = tuple(parent.internalPointer().path)
        landed = []
        for p in paths:
            if len(p) < 2:
                continue
            try:
                node, old_parent = self.scene.find(p[-1]), self.scene.find(p[-2])
                index = None if row < 0 else row
                if action in (Qt.LinkAction, Qt.CopyAction):
                    self.editor.instance_node(node, target)
                else:
                    self.editor.move_node(node, old_parent, target, index, keep_world=True, path=tuple(p))
            except ValueError as exc:
                self.refused.emit(str(exc))
                return False
            landed.append(_landed(base, target, node))
        if landed:
            self.dropped.emit([q for q in landed if q])
        # the move is done by the editor; tell the view not to remove the source rows itself
        return False


def _landed(base: tuple, target, node) -> tuple | None:
    """The path of ``node`` just dropped on ``target`` (at ``base``): directly below it, or
    inside the transform a keep-world move wrapped it in."""
    if node in target.children:
        return base + (node.id,)
    wrap = next((c for c in target.children if node in c.children), None)
    return base + (wrap.id, node.id) if wrap is not None else None
