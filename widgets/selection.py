"""The selection shared by the tree and the viewport: a list of paths (tuples of node ids).

A path, not a node, because a shared node appears in several places and the user selects one
of them; ``nodes`` gives the distinct nodes.  ``changed`` fires once per change, whoever made it.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, Signal

__all__ = ["Selection"]


class Selection(QObject):
    changed = Signal()

    def __init__(self, parent=None):
        super().__init__(parent)
        self._paths: list[tuple[str, ...]] = []

    @property
    def paths(self) -> list[tuple[str, ...]]:
        return list(self._paths)

    @property
    def current(self) -> tuple[str, ...] | None:
        return self._paths[-1] if self._paths else None

    def set(self, paths) -> None:
        new = []
        for p in paths:
            p = tuple(p)
            if p and p not in new:
                new.append(p)
        if new != self._paths:
            self._paths = new
            self.changed.emit()

    def clear(self) -> None:
        self.set([])

    def nodes(self, scene) -> list:
        out = []
        for p in self._paths:
            try:
                n = scene.find(p[-1])
            except ValueError:
                continue
            if n not in out:
                out.append(n)
        return out

    def current_node(self, scene):
        p = self.current
        if p is None:
            return None
        try:
            return scene.find(p[-1])
        except ValueError:
            return None

    def prune(self, scene) -> None:
        """Drop paths that no longer exist in ``scene``."""
        keep = [p for p in self._paths if _path_exists(scene, p)]
        if keep != self._paths:
            self._paths = keep
            self.changed.emit()


def _path_exists(scene, path) -> bool:
    if not path or path[0] != scene.root.id:
        return False
    node = scene.root
    for nid in path[1:]:
        node = next((c for c in node.children if c.id == nid), None)
        if node is None:
            return False
    return True
