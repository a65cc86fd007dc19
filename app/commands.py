"""Undo commands: every edit the user makes is one of these on the document's undo stack.

They address nodes by stable id (never by Python object held from a widget), so that a command
still applies after other commands replaced objects.  ``EditNode`` snapshots the node before
its first redo and restores the snapshot on undo; consecutive ``EditNode``s with the same
merge key (one slider drag) merge into one step.  Structural commands keep the node objects
they detach, so redo/undo re-attach the very same nodes (ids and sharing intact).
"""

from __future__ import annotations

import itertools

from PySide6.QtGui import QUndoCommand

from .snapshot import capture, restore

__all__ = ["EditNode", "EditSettings", "AddChild", "RemoveChild", "MoveChild", "SetActiveCamera"]

_MERGE_ID = 4242
_seq = itertools.count(1)


class EditNode(QUndoCommand):
    """An edit of one node, already applied when pushed (``apply`` validates and applies it, and
    restores the node if the change is refused); undo/redo restore the before/after snapshots."""

    def __init__(self, doc, node_id: str, text: str, merge=None):
        super().__init__(text)
        self.doc, self.node_id, self.merge = doc, node_id, merge
        self.before = capture(doc.scene.find(node_id))
        self.after = None
        self._applied = False

    def apply(self, change) -> None:
        node = self.doc.scene.find(self.node_id)
        try:
            change(node)
        except ValueError:
            restore(node, self.before)
            raise
        self.after = capture(node)
        self._applied = True

    def redo(self):
        if self._applied:  # the first redo, from push(): already done by apply()
            self._applied = False
            return
        restore(self.doc.scene.find(self.node_id), self.after)

    def undo(self):
        restore(self.doc.scene.find(self.node_id), self.before)

    def id(self):
        return _MERGE_ID if self.merge is not None else -1

    def mergeWith(self, other) -> bool:
        if not isinstance(other, EditNode) or other.merge is None or other.merge != self.merge \
                or other.node_id != self.node_id:
            return False
        self.after = other.after
        self.setText(other.text())
        return True


class EditSettings(QUndoCommand):
    """An edit of ``scene.settings`` (clear colour, global ambient, fog, ...), applied on creation
    (``set_fields`` validates everything first, so a refused edit changes nothing)."""

    def __init__(self, doc, values: dict, text: str, merge=None):
        super().__init__(text)
        self.doc, self.merge = doc, merge
        st = doc.scene.settings
        self.before = {k: getattr(st, k) for k in values}
        st.set_fields(**values)
        self.after = {k: getattr(st, k) for k in values}
        self._applied = True

    def redo(self):
        if self._applied:
            self._applied = False
            return
        self.doc.scene.settings.set_fields(**self.after)

    def id(self):
        return _MERGE_ID + 1 if self.merge is not None else -1

    def undo(self):
        self.doc.scene.settings.set_fields(**self.before)

    def mergeWith(self, other) -> bool:
        if not isinstance(other, EditSettings) or other.merge is None or other.merge != self.merge:
            return False
        for k, v in other.before.items():
            self.before.setdefault(k, v)
        self.after = {**(self.after or {}), **(other.after or {})}
        return True


class AddChild(QUndoCommand):
    def __init__(self, doc, parent_id: str, node, index: int | None, text: str):
        super().__init__(text)
        self.doc, self.parent_id, self.node, self.index = doc, parent_id, node, index

    def redo(self):
        parent = self.doc.scene.find(self.parent_id)
        parent.add_child(self.node, self.index)
        self.index = parent.children.index(self.node)

    def undo(self):
        self.doc.scene.find(self.parent_id).remove_child(self.node)


class RemoveChild(QUndoCommand):
    def __init__(self, doc, parent_id: str, node_id: str, text: str):
        super().__init__(text)
        self.doc, self.parent_id = doc, parent_id
        self.node = doc.scene.find(node_id)
        self.index = None
        self.lost_camera = None

    def redo(self):
        scene = self.doc.scene
        cam = scene.active_camera
        self.index = scene.find(self.parent_id).remove_child(self.node)
        # the camera went with the removed subtree (it may be the node itself or below it)
        self.lost_camera = cam if cam is not None and scene.active_camera is None else None

    def undo(self):
        scene = self.doc.scene
        scene.find(self.parent_id).add_child(self.node, self.index)
        if self.lost_camera is not None and self.lost_camera in scene:
            scene.active_camera = self.lost_camera


class MoveChild(QUndoCommand):
    """Reparent one occurrence of a node; the caller adds any compensating transform."""

    def __init__(self, doc, node_id, old_parent_id, new_parent_id, index, text):
        super().__init__(text)
        self.doc, self.node_id = doc, node_id
        self.old_parent_id, self.new_parent_id, self.index = old_parent_id, new_parent_id, index
        self.old_index = None

    def redo(self):
        s = self.doc.scene
        node, old, new = s.find(self.node_id), s.find(self.old_parent_id), s.find(self.new_parent_id)
        new.check_can_add(node) if new is not old else None
        self.old_index = old.remove_child(node)
        idx = self.index
        if idx is not None and new is old and idx > self.old_index:
            idx -= 1
        try:
            new.add_child(node, None if idx is None else min(idx, len(new.children)))
        except ValueError:
            old.add_child(node, self.old_index)
            raise

    def undo(self):
        s = self.doc.scene
        node = s.find(self.node_id)
        s.find(self.new_parent_id).remove_child(node)
        s.find(self.old_parent_id).add_child(node, self.old_index)


class SetActiveCamera(QUndoCommand):
    def __init__(self, doc, camera_id, text):
        super().__init__(text)
        self.doc = doc
        self.new = camera_id
        self.old = doc.scene.active_camera.id if doc.scene.active_camera else None

    def _set(self, cid):
        self.doc.scene.active_camera = self.doc.scene.find(cid) if cid else None

    def redo(self):
        self._set(self.new)

    def undo(self):
        self._set(self.old)


def new_merge_key(prefix: str = "drag") -> str:
    """A fresh key for one continuous gesture (a slider drag)."""
    return f"{prefix}-{next(_seq)}"
