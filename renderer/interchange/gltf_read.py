"""``read_gltf``: a glTF 2.0 or GLB file as an editable Frustum subtree.

The file is parsed by pygltflib and checked whole (``gltf_source``: the file, its buffers and
required extensions; ``gltf_checks``: every node reference and cycles) before any node is
made; then the meshes are decoded (``gltf_accessors``, ``gltf_primitives``; the long part, with
``progress`` and ``cancelled`` between meshes) and the hierarchy is built.  Any error is a
one-line ``ValueError`` ``"<file>: <glTF object>: <what>"`` and nothing is returned: the caller
adds the finished subtree in one undo command or not at all.

The mapping (the package docstring has the rules import and export share):

* the import root is a ``Group`` named after the file; the scene's root nodes are its children;
* a glTF node is a ``Transform`` named after it (``name``, else ``node N``;
  ``gltf_transforms``) whose children are its child nodes' Transforms, then its mesh, then its
  camera;
* a mesh is a ``Geometry`` (one primitive) or a ``Group`` named after the mesh with one
  Geometry per primitive, built once: a mesh used by several nodes is one node with several
  parents.  A primitive whose material is blended, masked or single-sided sits inside a
  ``RenderState`` for that combination (``gltf_materials``), one per combination per mesh;
* ``KHR_lights_punctual`` lights are ``Light`` nodes directly under the import root with their
  world placement baked in (glTF lights light the whole scene), except a light on a camera's
  node or below it, which goes under that ``Camera`` as a head-light;
* a camera is a ``Camera`` child of its node's Transform; the first in scene order is
  ``ImportedScene.cameras[0]``;
* in a file whose ``asset.generator`` starts with "Frustum", ``extras.frustum`` rebuilds
  Frustum's own nodes (``gltf_frustum``).

``ImportedScene.summary.approximated`` lists what could not be carried over exactly.

``read_gltf`` is ``build_gltf(decode_gltf(...))``.  ``decode_gltf`` does the slow part (reading,
checking, decoding meshes, reading images) and makes no scene node; ``build_gltf`` makes the
nodes.  Both may run on any thread: the app runs the whole ``read_gltf`` on its import worker
(``app.importer``).  The new ``Transform`` and ``Camera`` nodes take slots of the one matrix pool
that the scenes being drawn share, and ``renderer.scene.pool`` locks every change to it, so a
worker making nodes while the GUI thread edits its own loses nothing.  The new subtree belongs to
no scene until the caller adds it (in one undo command, on the GUI thread).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..geometry.limits import MAX_MESH_TRIANGLES
from ..scene.node import Group
from ..scene.state import Material
from ..scene.texture import Texture
from .gltf_accessors import Accessors
from .gltf_checks import lights_of, node_light, scene_roots
from .gltf_frustum import FrustumNodes, is_frustum_file
from .gltf_lead import (
    ImportCancelled,
    ImportedScene,
    ImportSummary,
    camera_from_gltf,
    light_from_gltf,
)
from .gltf_materials import Materials
from .gltf_mesh_nodes import bounding_sphere, mesh_node
from .gltf_primitives import check_budget, primitive_mesh
from .gltf_source import open_gltf
from .gltf_transforms import local_matrix, make_transform

__all__ = ["read_gltf", "decode_gltf", "build_gltf", "DecodedGltf"]


def read_gltf(path, *, within=None, progress=None, cancelled=None) -> ImportedScene:
    """The glTF (``.gltf``) or GLB (``.glb``) file ``path`` as a subtree.

    Parameters
    ----------
    path : str or os.PathLike
        The file.  Relative buffer and image URIs resolve from its folder.
    within : str or os.PathLike, optional
        A folder the file must lie inside (``renderer.geometry.files.check_readable``).
    progress : callable, optional
        Called with the fraction done (0 to 1) as the meshes are decoded.
    cancelled : callable, optional
        Polled between meshes; when it returns True the import stops with ``ImportCancelled``.

    Returns
    -------
    ImportedScene
        ``root`` (a Group named after the file), ``cameras`` (the first is the one to make
        active), ``lights``, ``summary`` and one-line ``warnings``.

    Raises
    ------
    ValueError
        One line naming the file and the glTF object, for a file that cannot be imported.
    ImportCancelled
        When ``cancelled()`` said so.
    """
    return build_gltf(decode_gltf(path, within=within, progress=progress, cancelled=cancelled))


def decode_gltf(path, *, within=None, progress=None, cancelled=None) -> DecodedGltf:
    """The first half of ``read_gltf``: the file checked and parsed, its buffers, meshes and
    images read and decoded (the slow half), and no scene node made yet; ``build_gltf`` makes
    the nodes.  Arguments and errors as ``read_gltf``."""
    src = open_gltf(path, within=within)
    roots, notes = scene_roots(src)
    reader = _Reader(src, progress, cancelled, notes, Path(os.fspath(path)).stem)
    reader.decode(roots)
    return DecodedGltf(reader)


def build_gltf(decoded: DecodedGltf) -> ImportedScene:
    """The second half of ``read_gltf``: the subtree of a ``decode_gltf`` result.  Its
    Transforms and Cameras take slots of the matrix pool every scene shares, which is locked
    (``renderer.scene.pool``), so this may run on a worker thread as the app's importer does;
    only adding the subtree to a scene is for the GUI thread.  Raises ``ValueError`` as
    ``read_gltf`` does for a material, camera or light it cannot map; each result is built
    once."""
    reader = decoded._reader
    if reader is None:
        raise ValueError("this decoded glTF was already built")
    decoded._reader = None
    return reader.run()


class DecodedGltf:
    """What ``decode_gltf`` read, for ``build_gltf``: ``name`` (the file's) and ``triangles``."""

    def __init__(self, reader):
        self._reader = reader
        self.name = reader.src.name
        self.triangles = reader.triangles


class _Reader:
    def __init__(self, src, progress, cancelled, notes, stem: str):
        self.src = src
        self.stem = stem
        self.progress = progress
        self.cancelled = cancelled
        self.warnings = list(notes)
        self.frustum = is_frustum_file(src)
        self.acc = Accessors(src)
        self.mats = Materials(src, self.frustum)
        self.prims: dict[tuple[int, int], object] = {}
        self.mesh_nodes: dict[tuple[int, bool], object] = {}
        self.geometries: dict[tuple[int, int], object] = {}
        self.cameras: list = []
        self.lights: list = []
        self.approx: list[str] = []

    # meshes ----------------------------------------------------------------------------------
    def _used_meshes(self, roots) -> list[int]:
        nodes = self.src.gltf.nodes
        seen, order, meshes, stack = set(), [], set(), list(reversed(roots))
        while stack:
            i = stack.pop()
            if i in seen:
                continue
            seen.add(i)
            m = nodes[i].mesh
            if m is not None and m not in meshes:
                meshes.add(m)
                order.append(m)
            stack.extend(reversed(nodes[i].children or []))
        return order

    def _decode_meshes(self, used: list[int]) -> None:
        gltf = self.src.gltf
        check_budget(self.acc, used)  # (before anything is decoded)
        total = sum(len(gltf.meshes[m].primitives or []) for m in used) or 1
        done, triangles = 0, 0
        if self.progress is not None:
            self.progress(0.0)
        for m in used:
            if self.cancelled is not None and self.cancelled():
                raise ImportCancelled(f"{self.src.name}: import cancelled")
            prims = gltf.meshes[m].primitives or []
            if not prims:
                self.src.fail(f"meshes[{m}].primitives", "is empty")
            name = gltf.meshes[m].name or f"mesh {m}"
            for p, prim in enumerate(prims):
                pm = primitive_mesh(self.acc, m, p, name if len(prims) == 1 else f"{name} {p}",
                                    self.mats.uv_set(prim.material))
                triangles += pm.mesh.triangle_count
                if triangles > MAX_MESH_TRIANGLES:
                    self.src.fail(f"meshes[{m}]", f"the meshes make more than the limit of "
                                                  f"{MAX_MESH_TRIANGLES:,} triangles")
                for what in pm.left_out:
                    self.note(f"{what} not imported")
                self.prims[(m, p)] = pm
                done += 1
            if self.progress is not None:
                self.progress(done / total)
        self.triangles = triangles

    def mesh_node(self, m: int, mirrored: bool = False):
        """The node for ``meshes[m]`` (one, however many glTF nodes use the mesh; one more for
        those under a mirroring transform)."""
        if mirrored and not self._culls(m):
            mirrored = False  # (nothing in it is culled: the one node serves both)
        got = self.mesh_nodes.get((m, mirrored))
        if got is None:
            got = self.mesh_nodes[(m, mirrored)] = mesh_node(self, m, mirrored)
        return got

    def _culls(self, m: int) -> bool:
        """True when a primitive of ``meshes[m]`` is a single-sided face primitive."""
        for p, prim in enumerate(self.src.gltf.meshes[m].primitives):
            d = self.mats.material_dict(prim.material) or {}
            if self.prims[(m, p)].mesh.mode == "triangles" and d.get("doubleSided") is not True:
                return True
        return False

    # hierarchy -------------------------------------------------------------------------------
    def note(self, text: str) -> None:
        if text not in self.approx:
            self.approx.append(text)

    def _worlds(self, roots) -> tuple[list[int], dict]:
        """Pre-order of the nodes and their world matrices (on their first path)."""
        gltf = self.src.gltf
        order, worlds = [], {}
        stack = [(r, None) for r in reversed(roots)]
        while stack:
            i, parent = stack.pop()
            if i in worlds:
                continue
            local = local_matrix(self.src, i)
            worlds[i] = local if parent is None else parent @ local
            order.append(i)
            stack.extend((c, worlds[i]) for c in reversed(gltf.nodes[i].children or []))
        return order, worlds

    def _bounds(self) -> tuple[float | None, np.ndarray]:
        """The bounding sphere (radius, centre) of everything drawn, in world coordinates."""
        got = self.__dict__.get("_sphere")
        if got is None:
            got = self.__dict__["_sphere"] = bounding_sphere(self.src, self.worlds, self.prims)
        return got

    def decode(self, roots) -> None:
        """Everything that makes no node: meshes, world matrices, the bounds, image bytes."""
        self.triangles = 0
        self.roots = roots
        used = self._used_meshes(roots)
        meshes = len(self.src.gltf.meshes or [])
        if meshes and not used:  # (a file with meshes that imports as nothing is said)
            self.warnings.append(f"{self.src.name}: no scene node uses its {meshes} "
                                 f"mesh{'' if meshes == 1 else 'es'}"
                                 f"{'' if roots else ': nothing to show'}")
        self._decode_meshes(used)
        self.order, self.worlds = self._worlds(roots)
        self.mats.prefetch()

    def _unsupported(self) -> None:
        gltf = self.src.gltf
        if len(gltf.scenes or []) > 1:
            self.note(f"only the default scene imported ({len(gltf.scenes)} scenes in the file)")
        if gltf.animations:
            self.note(f"{len(gltf.animations)} animation(s) not imported (the rest pose is)")
        if any(n.skin is not None for n in gltf.nodes or []):
            self.note("skins not imported (skinned meshes in their bind pose)")

    def run(self) -> ImportedScene:
        self._unsupported()
        roots, order, stem = self.roots, self.order, self.stem
        fx = FrustumNodes(self) if self.frustum else None
        built, extras, at_root = {}, {}, []
        # pre-order, explicitly stacked: (node, the camera it is on or below)
        stack = [(r, None) for r in reversed(roots)]
        while stack:
            i, cam = stack.pop()
            if i in built:
                continue
            made = fx.node(i) if fx is not None else None
            if made is None:
                made = self._node(i, cam, at_root)
            built[i], extras[i], cam = made
            stack.extend((c, cam) for c in reversed(self.src.gltf.nodes[i].children or []))
        for i in order:
            node = built[i]
            if node is None:
                continue  # (a node that only placed a light, now under the import root)
            if fx is None:
                kids = [built[c] for c in self.src.gltf.nodes[i].children or []] + extras[i]
            elif not (fx.reused(i) or fx.is_split(i)):
                kids = fx.children(i, built, extras)
            else:
                continue
            self._attach(node, [k for k in kids if k is not None], fx)
        root = Group(stem or "glTF")
        tops = [built[r] for r in roots if built[r] is not None]
        if fx is not None:
            tops = fx.unwrap(roots, tops)
        self._attach(root, at_root + tops, fx)
        return self._result(root, fx)

    def _attach(self, parent, children, fx) -> None:
        """Add ``children`` (each once) under ``parent``.  By the general rules the nodes are
        new and the glTF graph was checked to be acyclic, so they are linked directly, as
        ``renderer.scene.copy.clone`` links its copies (``add_child`` checks each insertion
        against the whole subtree: quadratic for a root with 10,000 children); in a Frustum
        file, where ids make nodes shared, through ``add_child``, which refuses a cycle."""
        have = {id(c) for c in parent._children}
        for c in children:
            if id(c) in have:
                continue
            have.add(id(c))
            if fx is None:
                parent._children.append(c)
                c._parents.append(parent)
                continue
            try:
                parent.add_child(c)
            except ValueError as exc:
                raise ValueError(f"{self.src.name}: extras.frustum: {exc}") from None

    def _node(self, i, cam, at_root):
        """``(node, extra children, camera context)`` for ``nodes[i]`` by the general rules:
        a Transform, with its mesh and camera as extra children; its light to ``at_root`` or,
        on or below a camera's node, under that camera."""
        gnode = self.src.gltf.nodes[i]
        name = gnode.name or f"node {i}"
        world = self.worlds[i]
        extras = []
        node = make_transform(self.src, i, name)
        if gnode.mesh is not None:
            mirrored = bool(np.linalg.det(world[:3, :3]) < 0)
            extras.append(self.mesh_node(gnode.mesh, mirrored))
        if gnode.camera is not None:
            c = self.src.gltf.cameras[gnode.camera]
            hint = None
            if (c.perspective is not None and c.perspective.zfar is None):  # (infinite)
                radius, centre = self._bounds()
                if radius is not None:
                    hint = 1.01 * (float(np.linalg.norm(world[:3, 3] - centre)) + radius)
            camera = self._camera(gnode.camera, c.name or name, hint)
            extras.append(camera)
            cam = (camera, world)
        light = node_light(self.src, i)
        if light is not None:
            alone = gnode.mesh is None and gnode.camera is None and not gnode.children
            if alone and cam is None:  # a node that only places a light (as Blender writes a
                # light object): the light, named after it (else after itself), is all there is
                self._light(light, name, world, cam, at_root, own_name=not gnode.name)
                return None, [], cam
            self._light(light, name, world, cam, at_root)
        return node, extras, cam

    def _camera(self, n: int, name: str, far_hint: float | None = None):
        from .gltf_materials import plain

        try:
            camera, notes = camera_from_gltf(plain(self.src.gltf.cameras[n]), name,
                                             where=f"cameras[{n}]", far_hint=far_hint)
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{self.src.name}: {' '.join(str(exc).split())}") from None
        for note in notes:
            self.note(note)
        self.cameras.append(camera)
        return camera

    def _light(self, n: int, name: str, world, cam, lights_at_root, own_name: bool = True) -> None:
        data = lights_of(self.src)[n]
        name = (data.get("name") if own_name else None) or name
        where = f"extensions.KHR_lights_punctual.lights[{n}]"
        try:
            if cam is None:
                light, notes = light_from_gltf(data, world, name, where=where)
                lights_at_root.append(light)
            else:  # a head-light: placed relative to the camera it moves with
                camera, cam_world = cam
                light, notes = light_from_gltf(data, np.linalg.solve(cam_world, world), name,
                                               where=where)
                camera.add_child(light)
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{self.src.name}: {' '.join(str(exc).split())}") from None
        for note in notes:
            self.note(note)
        self.lights.append(light)

    def _result(self, root, fx) -> ImportedScene:
        textures, nodes, materials = set(), 0, set()
        for n in root.walk():
            nodes += 1
            for t in (n, getattr(n, "texture", None)):
                if isinstance(t, Texture) and t.data is not None:
                    textures.add(id(t.data))
            for m in (n, getattr(n, "material", None)):
                if isinstance(m, Material):
                    materials.add(id(m))
        approx = tuple(self.mats.approximated + self.approx)
        # (a Frustum-written file's materials are Material nodes and geometries' own, made from
        # its extras rather than from glTF materials: count what is in the subtree)
        summary = ImportSummary(nodes=nodes, meshes=len({m for m, _ in self.prims}),
                                triangles=self.triangles,
                                materials=len(materials) if fx is not None else self.mats.count,
                                textures=len(textures), lights=len(self.lights),
                                cameras=len(self.cameras), approximated=approx)
        cameras, settings = list(self.cameras), {}
        if fx is not None:
            cameras, settings = fx.scene_extras(cameras)
        warnings = tuple(self.warnings + self.mats.warnings)
        return ImportedScene(root, tuple(cameras), tuple(self.lights), summary, warnings, settings)
