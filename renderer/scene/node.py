"""The scene-graph node base class, ``Group`` and ``Switch``.

A node has a name, a stable ``id`` (kept in saved files), a ``visible`` flag, ordered children
and any number of parents: the graph is a DAG, so one wheel node can be drawn under four
transforms.  Adding a child that would close a cycle, or adding the same child twice to one
parent, is refused with a ``ValueError``.  Every change bumps the node's ``version`` and is
reported to the ``Scene`` the node belongs to (a node belongs to at most one scene), which
turns it into before/after events for views such as the tree model.
"""

from __future__ import annotations

import uuid

from .fields import Field, Label, boolean, field_table, fields_of, integer, quote, text

__all__ = ["Node", "Group", "Switch", "new_id"]


def new_id() -> str:
    return uuid.uuid4().hex[:16]


class Node:
    """Base of every scene node; any node may have children (the course's SceneObject)."""

    kind = "node"
    name = Field("Node", text, "shown in the tree; need not be unique")
    visible = Field(True, boolean, "hidden nodes and their subtrees are not drawn")

    def __init__(self, name: str | None = None, *, id: str | None = None, children=(), **fields):
        if id is not None and (not isinstance(id, str) or not id):
            raise ValueError(f"node id must be a non-empty string, got {id!r}")
        self._id = id or new_id()
        self._children: list[Node] = []
        self._parents: list[Node] = []
        self._scene = None
        self._version = 0
        self.name = name or type(self).__name__
        if fields:
            self.set_fields(**fields)
        for c in children:
            self.add_child(c)

    @classmethod
    def from_values(cls, node_id: str, values: dict, skip=()):
        """A new node with ``values`` for its fields (keys in ``skip`` ignored), validated
        together as one set: the loader's fast path, with no per-field events since the node
        is in no scene yet.  A missing name is the kind's."""
        node = cls.__new__(cls)
        node._init_bare(node_id)
        node._assign(values, skip)
        return node

    def _init_bare(self, node_id: str) -> None:
        if not isinstance(node_id, str) or not node_id:
            raise ValueError(f"node id must be a non-empty string, got {node_id!r}")
        self._id = node_id
        self._children = []
        self._parents = []
        self._scene = None
        self._version = 0

    def _assign(self, values: dict, skip=()) -> None:
        known = field_table(type(self))
        own = self.__dict__
        own["_f_name"] = self.kind.capitalize()
        for k, v in values.items():
            if k == "name" and type(v) is str and v.strip():  # (the check, inline: every node has one)
                own["_f_name"] = v
                continue
            f = known.get(k)
            if f is None:
                if k in skip:
                    continue
                raise ValueError(f"{type(self).__name__}: unknown field {quote(k)}")
            try:  # the field name alone as the label; the node is named only if it fails
                own[f.attr] = f.check(v, k)
            except ValueError as exc:
                raise ValueError(f"{type(self).__name__} {quote(own['_f_name'], 40)} {exc}") from None
        hook = getattr(self, "_check_consistency", None)
        if hook is not None:
            hook()

    # identity -------------------------------------------------------------------------------
    @property
    def id(self) -> str:
        return self._id

    @property
    def version(self) -> int:
        return self._version

    @property
    def scene(self):
        return self._scene

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} {self._id}>"

    def set_fields(self, **values) -> None:
        """Set several fields as one edit: all are validated and checked together, and on any
        error every field keeps its old value."""
        known = fields_of(type(self))
        staged = {}
        for k, v in values.items():
            if k not in known:
                raise ValueError(f"{type(self).__name__}: unknown field {k!r}")
            staged[k] = known[k].check(v, Label(self, k))
        old = {k: getattr(self, k) for k in staged}
        for k, v in staged.items():
            setattr(self, known[k].attr, v)
        hook = getattr(self, "_check_consistency", None)
        if hook is not None:
            try:
                hook()
            except ValueError:
                for k, v in old.items():
                    setattr(self, known[k].attr, v)
                raise
        for k in staged:
            if old[k] != staged[k]:
                self._changed(k)

    @classmethod
    def uniform_field(cls, field: str) -> bool:
        """True when a change of ``field`` only changes a uniform value of what is drawn (a
        colour, a density), so a renderer updates it without rebuilding its render list; the
        name never affects drawing."""
        return field == "name"

    def _changed(self, what: str) -> None:
        self._version += 1
        if self._scene is not None:
            self._scene._node_changed(self, what)

    # hierarchy ------------------------------------------------------------------------------
    @property
    def children(self) -> tuple[Node, ...]:
        return tuple(self._children)

    @property
    def parents(self) -> tuple[Node, ...]:
        """The nodes this one is a child of.  In a scene, only parents that are in the same
        scene count: a deleted group that still holds this node (so that undo can put it back)
        is not a parent any more."""
        if self._scene is None:
            return tuple(self._parents)
        return tuple(p for p in self._parents if p._scene is self._scene)

    def is_ancestor_of(self, other: Node) -> bool:
        """True when ``other`` is below this node (or is this node)."""
        stack, seen = [self], set()
        while stack:
            n = stack.pop()
            if n is other:
                return True
            if id(n) in seen:
                continue
            seen.add(id(n))
            stack.extend(n._children)
        return False

    def check_can_add(self, child: Node) -> None:
        """Raise ``ValueError`` (with the reason) if ``child`` cannot go under this node."""
        if not isinstance(child, Node):
            raise ValueError(f"cannot add {child!r} to {self.name!r}: not a scene node")
        if child.is_ancestor_of(self):
            raise ValueError(
                f"adding {child.name!r} under {self.name!r} would make a cycle "
                f"({self.name!r} is {'the node itself' if child is self else 'below it'})"
            )
        if child in self._children:
            raise ValueError(f"{child.name!r} is already a child of {self.name!r}")
        if child._scene is not None and self._scene is not None and child._scene is not self._scene:
            raise ValueError(f"{child.name!r} belongs to another scene")

    def add_child(self, child: Node, index: int | None = None) -> Node:
        """Insert ``child`` at ``index`` (default: last) and return it."""
        self.check_can_add(child)
        n = len(self._children)
        index = n if index is None else int(index)
        if not 0 <= index <= n:
            raise ValueError(f"child index {index} out of range 0..{n} for {self.name!r}")
        scene = self._scene
        if scene is not None:
            scene._about_to_insert(self, index, child)
        self._children.insert(index, child)
        child._parents.append(self)
        self._version += 1
        if scene is not None:
            scene._inserted(self, index, child)
        return child

    def remove_child(self, child: Node) -> int:
        """Detach ``child`` from this node and return the index it had."""
        try:
            index = self._children.index(child)
        except ValueError:
            raise ValueError(f"{child.name!r} is not a child of {self.name!r}") from None
        scene = self._scene
        if scene is not None:
            scene._about_to_remove(self, index, child)
        del self._children[index]
        child._parents.remove(self)
        self._version += 1
        if scene is not None:
            scene._removed(self, index, child)
        return index

    def walk(self):
        """Depth-first pre-order over the subtree, once per *node* (shared nodes once)."""
        seen = set()
        stack = [self]
        while stack:
            n = stack.pop()
            if id(n) in seen:
                continue
            seen.add(id(n))
            yield n
            stack.extend(reversed(n._children))

    # scene-graph passes (the course's render/postRender/update) -----------------------------
    def update(self, dt: float) -> None:
        """Per-frame animation hook; called once per node by ``Scene.update``."""

    def children_to_draw(self) -> tuple[Node, ...]:
        """The children a draw traversal descends into (``Switch`` narrows this)."""
        return tuple(self._children)


class Group(Node):
    """A node that only groups its children (the course's DummyObject)."""

    kind = "group"


class Switch(Node):
    """Draws only one child: ``active`` is its index, -1 draws none (VRML's whichChoice)."""

    kind = "switch"
    active = Field(0, integer(-1), "index of the child to draw; -1 for none")

    def children_to_draw(self) -> tuple[Node, ...]:
        if 0 <= self.active < len(self._children):
            return (self._children[self.active],)
        return ()
