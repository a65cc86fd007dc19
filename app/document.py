"""``Document``: one scene, the file it came from, its undo stack; the app's ``SceneEditor``.

Every editing method validates first and then pushes exactly one undo command (or a macro of
several for compound edits such as "move, keeping the world transform"); a refused edit
raises ``ValueError`` with a one-line reason and leaves the scene and the stack unchanged.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

import numpy as np
from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoStack

from renderer import math as fm
from renderer.scene import STATE_FIELDS, Scene, Transform, load_scene, save_scene
from renderer.scene.copy import clone
from renderer.scene.fields import quote

from .commands import AddChild, EditNode, EditSettings, MoveChild, RemoveChild, SetActiveCamera

__all__ = ["Document", "names", "fields", "named"]


def fields(values) -> str:
    """The changed fields, for a History entry: "translation, rotation order"."""
    return ", ".join(str(k).replace("_", " ") for k in values)


def names(nodes, most: int = 3) -> str:
    """Node names for a History entry, truncated: "Cube, Sphere, Cone and 2 more"."""
    shown = [n.name or n.id for n in nodes[:most]]
    rest = len(nodes) - len(shown)
    return ", ".join(shown) + (f" and {rest} more" if rest > 0 else "")


def named(node, text: str) -> str:
    """Every History entry names its node: ``text`` as it is if it does, else "name: text"."""
    name = node.name or node.id
    return text if name in text else f"{name}: {text}"


class Document(QObject):
    scene_replaced = Signal()  # a new scene object (New, Open, restore)
    path_changed = Signal()
    changed = Signal()  # anything in the scene changed (for redraws)

    def __init__(self, scene: Scene | None = None, parent=None):
        super().__init__(parent)
        self.undo_stack = QUndoStack(self)
        self.path: Path | None = None
        self.scene: Scene = None
        self._unsub = None
        self.set_scene(scene or Scene())

    # scene and file -------------------------------------------------------------------------
    def set_scene(self, scene: Scene, path: Path | None = None) -> None:
        if self._unsub:
            self._unsub()
        self.scene = scene
        self._unsub = scene.subscribe(lambda ev: self.changed.emit())
        self.undo_stack.clear()
        self.undo_stack.setClean()
        self.path = Path(path) if path else None
        self.scene_replaced.emit()
        self.path_changed.emit()
        self.changed.emit()

    @property
    def modified(self) -> bool:
        return not self.undo_stack.isClean()

    def open(self, path) -> list[str]:
        """Load ``path``; on any error raise ValueError and keep the current scene untouched.
        Returns the warnings, one line each, about texture images that cannot be used (the
        scene opens all the same, and those textures show the placeholder)."""
        warnings: list[str] = []
        scene = load_scene(path, warnings=warnings)
        self.set_scene(scene, Path(path))
        return warnings

    def save(self, path=None) -> list[str]:
        """Save to ``path`` (or the document's file); on any error raise ValueError and write
        nothing.  Returns the warnings, one line each, as ``open`` does: textures whose image
        is kept in the file although 'embed' is off, because their image file is gone."""
        path = Path(path) if path else self.path
        if path is None:
            raise ValueError("no file name to save to")
        warnings: list[str] = []
        try:
            save_scene(self.scene, path, warnings=warnings)
        except OSError as exc:
            raise ValueError(f"cannot save {path}: {exc.strerror or exc}") from None
        self.path = path
        self.undo_stack.setClean()
        self.path_changed.emit()
        return warnings

    @property
    def title(self) -> str:
        return self.path.name if self.path else "Untitled"

    # the editor -----------------------------------------------------------------------------
    def _edit(self, node, change, text, merge=None) -> None:
        """Apply ``change(node)`` as one undo step; a ValueError leaves node and stack unchanged."""
        cmd = EditNode(self, node.id, named(node, text), merge)
        cmd.apply(change)
        self.undo_stack.push(cmd)

    def edit(self, node, change, text: str, merge=None) -> None:
        """Any change made by ``change(node)`` (e.g. ``Light.set_kind``) as one undo step."""
        self._edit(node, change, text, merge)

    def set_fields(self, node, values: dict, text: str = "", merge=None) -> None:
        self._edit(node, lambda n: n.set_fields(**values), text or f"Edit {node.name} {fields(values)}",
                   merge)

    def set_matrix(self, node, matrix, merge=None) -> None:
        m = fm.as_matrix(matrix, f"{node.name} matrix")

        def change(n):
            n.matrix = m
        self._edit(node, change, f"Edit {node.name} matrix", merge)

    def set_components(self, node, values: dict, merge=None) -> None:
        self._edit(node, lambda n: n.set_components(**values), f"Edit {node.name} {fields(values)}",
                   merge)

    def set_params(self, node, params: dict, merge=None) -> None:
        self._edit(node, lambda n: n.set_params(**params), f"Edit {node.name} {fields(params)}", merge)

    def set_own_material(self, geometry, enabled: bool) -> None:
        def change(n):
            if enabled:
                n.get_material()
            else:
                n.material = None
        self._edit(geometry, change, f"{'Give' if enabled else 'Remove'} {geometry.name} its own material")

    def set_settings(self, values: dict, merge=None) -> None:
        unknown = [k for k in values if k not in STATE_FIELDS]
        if unknown:
            raise ValueError(f"unknown scene setting {quote(unknown[0])}")
        nulls = [k for k, v in values.items() if v is None]
        if nulls:  # None inherits in a render state node; at the top there is nothing to inherit
            raise ValueError(f"scene setting {nulls[0]!r} needs a value, not None")
        self.undo_stack.push(EditSettings(self, values, f"Edit scene {fields(values)}", merge))

    def set_active_camera(self, camera) -> None:
        old = self.scene.active_camera
        text = (f"Look through {camera.name}" if camera is not None
                else f"No active camera (was {old.name})" if old is not None else "No active camera")
        self.undo_stack.push(SetActiveCamera(self, camera.id if camera else None, text))

    def add_node(self, parent, node, index=None) -> None:
        parent.check_can_add(node)
        self.undo_stack.push(AddChild(self, parent.id, node, index, f"Add {node.name}"))

    def remove_node(self, parent, node) -> None:
        if node not in parent.children:
            raise ValueError(f"{node.name!r} is not a child of {parent.name!r}")
        self.undo_stack.push(RemoveChild(self, parent.id, node.id, f"Delete {node.name}"))

    def remove_paths(self, paths) -> None:
        pairs = []
        for p in paths:
            if len(p) < 2:
                raise ValueError("the root cannot be deleted")
            pairs.append((self.scene.find(p[-2]), self.scene.find(p[-1])))
        with self.macro(f"Delete {names([n for _p, n in pairs])}"):
            for parent, node in pairs:  # skip what went with a node deleted before it
                if parent in self.scene and node in parent.children:
                    self.undo_stack.push(RemoveChild(self, parent.id, node.id, f"Delete {node.name}"))

    def move_node(self, node, old_parent, new_parent, index=None, keep_world=True, path=None) -> None:
        if new_parent is not old_parent:
            new_parent.check_can_add(node)
        if node not in old_parent.children:
            raise ValueError(f"{node.name!r} is not a child of {old_parent.name!r}")
        compensate = None
        if keep_world and new_parent is not old_parent:
            old_world = self._world_at(path, old_parent) @ self._local(node)
            new_parent_world = self.scene.world_matrix(new_parent)
            local = fm.invert(new_parent_world) @ old_world
            if not np.allclose(local, self._local(node), atol=1e-9):
                compensate = local
                try:  # validated before anything is pushed: a refusal inside the macro half-applies
                    Transform(local)
                except ValueError as exc:
                    raise ValueError(f"{node.name!r} cannot keep its place under {new_parent.name!r}: "
                                     f"{exc}") from None
        with self.macro(f"Move {node.name} to {new_parent.name}"):
            self.undo_stack.push(MoveChild(self, node.id, old_parent.id, new_parent.id, index,
                                           f"Move {node.name}"))
            if compensate is not None:
                if isinstance(node, Transform):
                    self.set_matrix(node, compensate)
                else:  # wrap the node in a transform that keeps it where it was
                    self._wrap(node, new_parent, compensate)

    def _local(self, node) -> np.ndarray:
        return node.local_matrix if hasattr(node, "_slot") else np.eye(4)

    def _world_at(self, path, parent) -> np.ndarray:
        """World matrix of ``parent`` along ``path`` (the occurrence being dragged)."""
        if path is not None and len(path) >= 2:
            m = np.eye(4)
            for nid in path[:-1]:
                m = m @ self._local(self.scene.find(nid))
            return m
        return self.scene.world_matrix(parent)

    def _wrap(self, node, parent, matrix) -> None:
        t = Transform(matrix, name=f"{node.name} (kept in place)")
        idx = parent.children.index(node)
        self.undo_stack.push(RemoveChild(self, parent.id, node.id, "unwrap"))
        self.undo_stack.push(AddChild(self, parent.id, t, idx, "wrap"))
        self.undo_stack.push(AddChild(self, t.id, node, None, "wrap"))

    def instance_node(self, node, new_parent) -> None:
        new_parent.check_can_add(node)
        self.undo_stack.push(AddChild(self, new_parent.id, node, None,
                                      f"Instance {node.name} under {new_parent.name}"))

    def make_unique(self, parent, node) -> None:
        if parent not in self.scene or node not in parent.children:
            raise ValueError(f"{node.name!r} is not a child of {parent.name!r} in this scene")
        if len(node.parents) < 2:
            raise ValueError(f"{node.name!r} is not shared; it is unique already")
        copy = clone(node)
        idx = parent.children.index(node)
        with self.macro(f"Make {node.name} unique"):
            self.undo_stack.push(RemoveChild(self, parent.id, node.id, "unshare"))
            self.undo_stack.push(AddChild(self, parent.id, copy, idx, "unshare"))

    def duplicate(self, parent, node) -> None:
        copy = clone(node)
        copy.name = f"{node.name} copy"
        self.undo_stack.push(AddChild(self, parent.id, copy, parent.children.index(node) + 1,
                                      f"Duplicate {node.name}"))

    @contextmanager
    def macro(self, text: str):
        """Group the pushes inside into one undo step.  Callers validate before entering, so
        the steps inside cannot be refused half-way."""
        self.undo_stack.beginMacro(text)
        try:
            yield
        finally:
            self.undo_stack.endMacro()


def default_scene() -> Scene:
    """What a new document starts with: the course's Example 6."""
    from renderer.examples import build_example

    return build_example("6")
