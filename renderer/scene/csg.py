"""``CSG``: the course's Constructive Solid Geometry node (section 2.3), evaluated with manifold3d.

A ``CSG`` node combines the solids below it: ``union`` and ``intersection`` of all its children,
``difference`` of the first child minus the rest.  Each *child* is one operand: the solids in its
subtree (primitives, meshes, nested ``CSG`` nodes, under any ``Transform``\\ s) are put in the CSG
node's own space by their matrices relative to it, and several solids under one child are united
first.  A hidden node (``visible`` off) inside a child, or a hidden child, is left out, as a
disabled cutter is in Blender; cameras and lights are not solids.

Why a ``Geometry`` subclass: the result *is* a mesh drawn with the node's own colour, material
and texture, and everything that draws, picks and bounds geometry (the render list, picking, the
world cache's bounds) asks for ``node.kind == "geometry"`` and ``node.mesh``.  So ``CSG`` keeps
the kind ``"geometry"`` and its ``mesh`` is the evaluated result: nothing downstream needs a case
for it.  It says what it is in ``file_kind`` (``"csg"`` in scene files).  The operands stay in the
tree, selectable and editable, but are not drawn (``children_to_draw`` is empty, which the
visibility pass honours as it does a ``Switch``'s choice).

Evaluation is lazy and cached: ``mesh`` computes a key of the operation and every solid's mesh id
and matrix relative to the node (cheap; no geometry is touched) and evaluates only when the key
is not the one of the result shown.  Renderers rebuild their lists on ``state_version``; moving a
child ``Transform`` does not bump it, so a per-scene ``_Watch`` turns every change below a CSG
node into a ``changed`` event of the CSG node (field ``"operands"``), which does.  A scene may
carry a ``csg_host`` (the app's background pool, ``app.csg_jobs``): ``host.schedule(node, job)``
returning True runs the job later and the node keeps showing its last good result meanwhile;
``host.report(node, error)`` hears every outcome of an evaluation done in place.

Inputs that are not closed manifold solids are refused with a ``CSGError`` (a ``ValueError``)
naming the CSG node and the operand; the node then shows its last good result (or nothing) and
keeps the message in ``error``; nothing else changes.
"""

from __future__ import annotations

import weakref

import numpy as np

from ..geometry import MeshData
from .csg_ops import (
    EMPTY,
    EXPORT_SUFFIXES,
    OPERATIONS,
    CSGError,
    evaluate,
    export_mesh,
    mesh_volume,
    to_manifold,
)
from .fields import Field, choice, quote
from .geometry import Geometry
from .node import Node
from .transform import Camera, Transform

__all__ = ["CSG", "CSGError", "CSGJob", "OPERATIONS", "EXPORT_SUFFIXES", "evaluate", "export_mesh",
           "mesh_volume", "to_manifold"]


class CSGJob:
    """Everything one evaluation needs, gathered on the main thread: immutable meshes and copied
    matrices, so ``run`` touches no node and may run on any thread."""

    __slots__ = ("key", "name", "operation", "operands", "triangles")

    def __init__(self, key, name: str, operation: str, operands: list):
        self.key, self.name, self.operation, self.operands = key, name, operation, operands
        self.triangles = sum(m.triangle_count for _, leaves in operands for _, m, _ in leaves)

    def run(self, progress=None) -> MeshData:
        return evaluate(self.operation, self.operands, self.name, progress)


class CSG(Geometry):
    """Union, intersection or difference of the solids below it (the course's CSG tree node)."""

    file_kind = "csg"
    takes_normals = False  # (its result is evaluated with normals of its own)
    operation = Field("union", choice(*OPERATIONS),
                      "union and intersection of all children; difference: the first minus the rest")

    def __init__(self, operation: str = "union", name: str | None = None, *, children=(),
                 material=None, texture=None, **kw):
        self._primitive, self._params, self._mesh, self._source = None, {}, None, None
        self._material = self._texture = None
        self._init_result()
        Node.__init__(self, name or operation.capitalize(), operation=operation, **kw)
        for c in children:
            self.add_child(c)
        if material is not None:
            self.material = material
        if texture is not None:
            self.texture = texture

    @classmethod
    def from_values(cls, node_id: str, values: dict, skip=()) -> CSG:
        """The loader's fast path (see ``Node.from_values``)."""
        node = cls.__new__(cls)
        node._primitive, node._params, node._mesh, node._source = None, {}, None, None
        node._material = node._texture = None
        node._init_result()
        node._init_bare(node_id)
        node._assign(values, skip)
        return node

    def _init_result(self) -> None:
        self._result: MeshData | None = None  # the last good result
        self._result_key = None  # the key it was evaluated for
        self._error_key = None  # the key the last refusal was for
        self.error: str | None = None  # why the current inputs cannot be evaluated
        self.pending = False  # a background evaluation for the current inputs is running
        self.evaluations = 0  # evaluations done (for tests and the panel)

    # the scene (a property so that joining a scene starts the scene's watch) ------------------
    @property
    def _scene(self):
        return self.__dict__.get("_csg_scene")

    @_scene.setter
    def _scene(self, scene) -> None:
        self.__dict__["_csg_scene"] = scene
        if scene is not None:
            _Watch.of(scene).nodes.add(self)

    # Geometry's source API does not apply --------------------------------------------------------
    def set_params(self, **params) -> None:
        raise ValueError(f"CSG {quote(self.name)} has no primitive parameters")

    def set_primitive(self, primitive: str, params: dict | None = None) -> None:
        raise ValueError(f"CSG {quote(self.name)} is evaluated from its children; it has no primitive")

    def set_mesh(self, mesh, source=None) -> None:
        raise ValueError(f"CSG {quote(self.name)} is evaluated from its children; it has no mesh of its own")

    def copy_node(self) -> CSG:
        """A copy of this node alone with a new id: its fields and its own material and texture
        (copies), no children and no result (``copy.clone`` adds the copied children)."""
        from .copy import _values, copy_texture
        from .node import new_id
        from .state import Material

        c = CSG.from_values(new_id(), _values(self))
        if self.material is not None:
            c.material = Material.from_values(new_id(), _values(self.material))
        if self.texture is not None:
            c.texture = copy_texture(self.texture)
        return c

    def children_to_draw(self) -> tuple[Node, ...]:
        """None: the operands are not drawn, only the result (Blender hides boolean cutters)."""
        return ()

    @property
    def result(self) -> MeshData | None:
        """The last good result, as it is (no evaluation): what a panel shows."""
        return self._result

    # evaluation -----------------------------------------------------------------------------------
    def job(self) -> CSGJob:
        """The evaluation of the current inputs (nested CSG nodes are evaluated first)."""
        operands, parts = [], [self.operation]
        for child in self._children:
            leaves = []
            for leaf, m in _solids(child):
                if isinstance(leaf, CSG):
                    mesh = leaf.mesh
                    if leaf.error is not None or (leaf.pending and leaf._result is None):
                        why = leaf.error or "still being evaluated"
                        raise CSGError(f"CSG {quote(self.name)}: operand {quote(leaf.name)} has no "
                                       f"result ({why})")
                else:
                    mesh = leaf.mesh
                leaves.append((leaf.name, mesh, m))
                parts.append((child._id, leaf._id, mesh.id, m.tobytes()))
            if leaves:
                operands.append((child.name, leaves))
            elif self.operation == "difference" and child is self._children[0]:
                # the solid cut from is left out (hidden): nothing is left to cut, the result
                # is empty (not the cutters on their own)
                return CSGJob(tuple(parts) + (("no base",),), self.name, self.operation, [])
        return CSGJob(tuple(parts), self.name, self.operation, operands)

    @property
    def mesh(self) -> MeshData:
        """The result in this node's own space: evaluated now if the inputs changed (or handed to
        the scene's ``csg_host``); the last good result while inputs are refused or pending."""
        host = getattr(self._scene, "csg_host", None)
        try:
            job = self.job()
        except CSGError as exc:
            if self._error_key != ("refused", str(exc)):
                self._refuse(("refused", str(exc)), str(exc))
                if host is not None:
                    host.report(self, self.error)
            return self._result if self._result is not None else EMPTY
        if job.key == self._result_key:  # (back to the inputs of the result shown)
            self.error, self.pending = None, False
        elif job.key != self._error_key:
            self.pending = True  # (already while the host announces the job)
            if host is None or not host.schedule(self, job):
                self.pending = False
                self._evaluate_now(job, host)
        return self._result if self._result is not None else EMPTY

    def _evaluate_now(self, job: CSGJob, host=None) -> None:
        try:
            result = job.run()
        except CSGError as exc:
            self._refuse(job.key, str(exc))
        else:
            self._accept(job.key, result)
        if host is not None:
            host.report(self, self.error)

    def _refuse(self, key, message: str) -> None:
        self._error_key, self.error, self.pending = key, message, False
        self.evaluations += 1

    def _accept(self, key, result: MeshData) -> None:
        self._result, self._result_key = result, key
        self._error_key, self.error, self.pending = None, None, False
        self.evaluations += 1

    def finish(self, job: CSGJob, result: MeshData | None = None, error: str | None = None) -> bool:
        """A background ``job`` ended (on the main thread): install its result (or refusal) if it
        is still for the current inputs, and tell the scene; a stale one changes nothing.
        Returns whether it was installed."""
        try:
            current = self.job().key
        except CSGError:
            current = None
        if job.key != current:
            return False
        if error is not None:
            self._refuse(job.key, error)
        else:
            self._accept(job.key, result)
        self._changed("result")
        return True

    def refresh(self) -> None:
        """Tell the scene the result may have changed (a renderer then asks for ``mesh``)."""
        self._changed("operands")


def _solids(child: Node, matrix=None):
    """``(geometry, matrix relative to the CSG node)`` for each solid under ``child`` (itself
    included), skipping hidden subtrees, cameras and lights; iterative, in tree order."""
    base = np.eye(4) if matrix is None else matrix
    out, stack = [], [(child, base)]
    while stack:
        node, m = stack.pop()
        if not node.visible or isinstance(node, Camera) or node.kind == "light":
            continue
        if isinstance(node, Transform):
            m = m @ node.local_matrix
        if isinstance(node, Geometry):
            out.append((node, m))
            continue  # (a geometry's own children are not part of it)
        stack.extend((c, m) for c in reversed(node.children_to_draw()))
    return out


class _Watch:
    """One per scene: a change below a CSG node is a change of the CSG node (and so of every CSG
    node above it, as the event propagates)."""

    def __init__(self, scene):
        self.scene_ref = weakref.ref(scene)
        self.nodes: weakref.WeakSet = weakref.WeakSet()
        scene.subscribe(self._on_event)

    @classmethod
    def of(cls, scene) -> _Watch:
        w = scene.__dict__.get("_csg_watch")
        if w is None:
            w = scene.__dict__["_csg_watch"] = cls(scene)
        return w

    def _on_event(self, ev) -> None:
        scene = self.scene_ref()
        if scene is None or not self.nodes:
            return
        if ev.kind == "matrices":  # a TransformBatch: any operand may have moved
            for n in list(self.nodes):
                if n in scene:
                    n.refresh()
            return
        if ev.kind in ("inserted", "removed"):
            targets = _csg_above(ev.parent, scene, include_self=True)
        elif ev.kind == "changed" and ev.node is not None and ev.field != "name":
            targets = _csg_above(ev.node, scene, include_self=False)
        else:
            return
        for n in targets:
            n.refresh()


def _csg_above(node: Node, scene, include_self: bool) -> list[CSG]:
    """The nearest CSG nodes above ``node`` (and ``node`` itself if ``include_self``) on every
    path: the event of their own change carries it further up."""
    out, seen = [], set()
    stack = [node] if include_self else list(node.parents)
    while stack:
        n = stack.pop()
        if id(n) in seen or n._scene is not scene:
            continue
        seen.add(id(n))
        if isinstance(n, CSG):
            out.append(n)
            continue
        stack.extend(n.parents)
    return out
