"""From a scene to draw groups: visibility, inherited state, lights in scope, instancing.

This module makes no GL call.  It walks the flattened instances of ``WorldCache`` in preorder
(skipping hidden subtrees and the inactive children of a Switch), resolves the state each
geometry inherits (nearest ``RenderState`` values, nearest ``Material`` or the geometry's own,
the lights whose scope covers it), and groups draws that share mesh, material, state and
lights into one ``DrawGroup`` drawn instanced with per-instance matrices and colours.

Each geometry's program key is the tuple of the shader features' keys (``renderer.gl.features``).
Groups that differ only in their texture's pixels are merged into one that samples a texture
array (``features.texture``: ``signature``, ``TextureKey.array``), each instance with its
texture's layer.  Groups are sorted by program, then material, then mesh, so that state
changes are few.  The
list is rebuilt only when the scene's topology or a feature field changes; a change of matrices
only refreshes each group's instance data (``instance_data``), and a uniform-only field
(``Node.uniform_field``: a material colour, a fog density) changes nothing here at all: the
groups hold the nodes and read those values when they are drawn.

A group whose resolved state has ``blend`` on is transparent (``DrawGroup.transparent``;
``RenderList.opaque`` and ``RenderList.transparent`` split the list): it is drawn after every
opaque group, its instances in the back-to-front order ``back_to_front`` gives each frame (the
eye-space depth of each instance's bounding-box centre, farthest first, across all the
transparent groups), so that what is behind is blended first, as the painter paints.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field, replace

import numpy as np

from .. import math as fm
from ..scene.state import STATE_DEFAULTS, STATE_FIELDS, UNIFORM_STATE_FIELDS, Material
from ..spatial.visibility import visibility
from .draw_state import node_states
from .features import BuildContext, ProgramKey, program_key
from .features.lighting import MAX_LIGHTS
from .features.texture import MAX_LAYERS, batchable, signature

__all__ = ["DrawGroup", "RenderList", "build_render_list", "back_to_front", "MAX_LIGHTS",
           "ProgramKey"]

_GL_DEFAULT_MATERIAL = Material.opengl_default().values()
SAME = "same"  # DrawGroup.back_material_node: the back material is the front one
_FEATURE_STATE = tuple(k for k in STATE_FIELDS if k not in UNIFORM_STATE_FIELDS)


def rigid_3x3(m: np.ndarray) -> bool:
    """Is the upper 3x3 ``A`` of every matrix of the stack ``m`` (k, 4, 4) a rotation times a
    uniform scale: ``A A^T = s I`` (to within ``1e-9`` times the largest ``s``) and ``det A > 0``?

    The six entries of ``A A^T`` and the determinant written out over the stack's columns
    (a few dozen products of k numbers: no per-matrix BLAS calls, no temporaries of k x 9)."""
    if not len(m):
        return True
    t = np.ascontiguousarray(m[:, :3, :3].reshape(-1, 9).T)  # (9, k): each entry's k values
    r = [[t[3 * i + j] for j in range(3)] for i in range(3)]  # r[i][j]: entry (i, j) of each A

    def dot(i, j):
        a, b = r[i], r[j]
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

    g00, g11, g22 = dot(0, 0), dot(1, 1), dot(2, 2)
    s = (g00 + g11 + g22) / 3.0
    atol = 1e-9 * max(1.0, float(s.max()))
    dev = np.abs(g00 - s)
    for e in (np.abs(g11 - s), np.abs(g22 - s), np.abs(dot(0, 1)), np.abs(dot(0, 2)), np.abs(dot(1, 2))):
        np.maximum(dev, e, out=dev)
    if not dev.max() <= atol:  # (NaN fails too)
        return False
    (a, b, c), (d, e, f), (g, h, i) = r
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return bool((det > 0).all())


@dataclass(eq=False)
class DrawGroup:
    """Instances drawn with one program, mesh, material, state, lights and texture.

    ``key`` is stable across list rebuilds (the scene's serial and node ids, not object
    identities), so the GPU cache keeps the group's instance buffer when the same group comes
    back.  Uniform-only values are
    not copied here: ``material`` and ``uniform_state`` read them from the nodes."""

    mesh: object  # MeshData
    material_node: object  # Material node in scope (or the geometry's own), or None
    state: tuple  # sorted (name, value) pairs of the resolved feature state
    state_nodes: tuple  # the RenderState nodes in scope, outermost first
    base_state: dict  # the scene settings with the display overrides
    lights: tuple[int, ...]  # instance indices of the lights in scope
    program: ProgramKey
    texture: object = None  # Texture node in scope (or the geometry's own), or None
    texture_instance: int = -1  # its instance (the frame of its eye planes)
    key: tuple = ()
    instances: list[int] = field(default_factory=list)  # instance indices into WorldCache
    colors: list[tuple] = field(default_factory=list)  # the Geometry colour per instance
    node_ids: list[str] = field(default_factory=list)
    # a batch of textures (``TextureKey.array``): the Texture nodes, layer order (``texture``
    # is the first), the layer of each instance, and the signature they shared when built
    textures: tuple = ()
    layers: list[int] = field(default_factory=list)
    signature: tuple = ()
    # the scene's settings node and the display overrides: ``base_state`` is made from them
    # when the list is built, ``uniform_state`` re-reads the settings' uniform-only values
    settings_node: object = None
    display: dict = field(default_factory=dict)
    # the back material (glMaterial(GL_BACK)): a Material node, None for OpenGL's default, or
    # SAME when it is the front one (read for back faces with two-sided lighting only)
    back_material_node: object = "same"
    # what the geometry sets itself (a shape's point size, its face's cull and polygon mode:
    # ``renderer.gl.draw_state``), applied over the resolved state
    node_state: dict = field(default_factory=dict)

    @property
    def transparent(self) -> bool:
        """Blending is on in the group's resolved state: it is drawn after the opaque groups,
        its instances back to front (``renderer.gl.passes.TransparentPass``)."""
        return bool(dict(self.state).get("blend", False))

    @property
    def material(self) -> tuple:
        """(ambient, diffuse, specular, emission, shininess) as they are now."""
        m = self.material_node
        return m.values() if m is not None else _GL_DEFAULT_MATERIAL

    @property
    def back_material(self) -> tuple:
        """The back material's (ambient, diffuse, specular, emission, shininess) as they are now."""
        m = self.back_material_node
        if m == SAME:
            return self.material
        return m.values() if m is not None else _GL_DEFAULT_MATERIAL

    def uniform_state(self) -> dict:
        """The resolved state with the uniform-only values as they are now."""
        s = self.settings_node
        stamp = (-1 if s is None else s.version,) + tuple(n.version for n in self.state_nodes)
        c = self.__dict__.get("_ust")
        if c is None or c[0] != stamp:
            st = dict(self.base_state)
            if s is not None:  # a uniform-only scene setting edited since the build
                st.update(s.overrides())
            for n in self.state_nodes:
                st.update(n.overrides())
            st.update(self.state)
            st.update(self.node_state)
            st.update(self.display)
            if "edge_faces" in self.node_state:  # one face of a split shape: its own cull
                st["cull"] = self.node_state["cull"]  # (draw_state made it from the display's)
            c = self._ust = (stamp, st)
        return c[1]

    @property
    def settings(self) -> dict:
        return self.uniform_state()

    rigid = False  # set per upload: every instance a rotation times a uniform scale

    def frame_program(self, world_space: bool) -> ProgramKey:
        """The program key with this frame's switches (rigid view, rigid normals)."""
        c = self.__dict__.get("_eff")
        if c is None or c[0] != (world_space, self.rigid):
            c = self._eff = ((world_space, self.rigid), self.program.for_frame(world_space, self.rigid))
        return c[1]

    def rigid_normals(self, world: np.ndarray) -> bool:
        """True when every instance's 3x3 is a rotation times a uniform scale (no shear), so the
        model matrix itself transforms normals correctly up to length."""
        return rigid_3x3(world.take(self._index(), 0))

    def _index(self) -> np.ndarray:
        if getattr(self, "_idx", None) is None or len(self._idx) != len(self.instances):
            self._idx = np.asarray(self.instances, dtype=np.int64)
            self._colors = np.asarray(self.colors, dtype=np.float32).reshape(-1, 4)
            self._layers = np.asarray(self.layers, dtype=np.float32)
        return self._idx

    def centres(self, world: np.ndarray, stamp=None) -> np.ndarray:
        """``(k, 3)`` world position of each instance's bounding-box centre (the mesh's box
        centre through the instance's matrix), cached while ``stamp`` (the world version)
        stays the same."""
        c = self.__dict__.get("_centres")
        if c is None or stamp is None or c[0] != stamp or len(c[1]) != len(self.instances):
            w = world[self._index()]
            local = np.append(np.asarray(self.mesh.aabb, dtype=np.float64).mean(axis=0), 1.0)
            h = w @ local  # (k, 4)
            c = self._centres = (stamp, h[:, :3] / h[:, 3:4])
        return c[1]

    def content_key(self) -> bytes:
        """What the instance data is made of besides the matrices (instances and colours)."""
        c = self.__dict__.get("_content")
        if c is None:
            self._index()
            c = self._content = self._idx.tobytes() + self._colors.tobytes() + self._layers.tobytes()
        return c

    @property
    def buffer_key(self) -> tuple:
        """The instance buffer's key: the scene and the instances with their colours.  A group
        whose program, material or texture changed draws the same instance data, so its buffer
        (and its upload) survives the rebuild."""
        return (self.key[0], self.content_key())

    def instance_data(self, world: np.ndarray, with_normals: bool = True, rows=None) -> np.ndarray:
        """``(k, 29)`` float32: model matrix (column-major), normal matrix (column-major),
        colour; ``(k, 20)`` without the normal matrix (rigid instances do not read it); one
        more column, the texture-array layer, for a batch of textures.  ``rows`` (positions
        in ``instances``) gives only those, in that order (``instance_data(world)[rows]``)."""
        idx = self._index()
        colors, layers = self._colors, self._layers
        if rows is not None:
            rows = np.asarray(rows, dtype=np.int64)
            idx, colors = idx.take(rows), colors.take(rows, 0)
            layers = layers.take(rows) if self.textures else layers
        w = world.take(idx, 0)
        k = len(w)
        c = 16 if not with_normals else 25
        out = np.empty((k, c + 4 + bool(self.textures)), dtype=np.float32)
        out[:, :16] = w.transpose(0, 2, 1).reshape(k, 16)
        if with_normals:
            out[:, 16:25] = fm.cofactor_normal_matrix(w).transpose(0, 2, 1).reshape(k, 9)
        out[:, c:c + 4] = colors
        if self.textures:
            out[:, c + 4] = layers
        return out


_list_serials = itertools.count(1)


@dataclass
class RenderList:
    groups: list[DrawGroup]  # every group, opaque and transparent
    lights: list[int]  # every enabled light instance in the scene
    nodes_visited: int
    lights_dropped: int = 0  # lights beyond MAX_LIGHTS for some geometry

    def __post_init__(self):
        self.serial = next(_list_serials)  # never reused (an id() may be, after collection)
        self.opaque = [g for g in self.groups if not g.transparent]
        self.transparent = [g for g in self.groups if g.transparent]


def _light_scopes(cache, visible: np.ndarray):
    """For each enabled, visible light instance: the instance range it lights."""
    out = []
    for i, node in enumerate(cache.nodes):
        if node.kind != "light" or not node.enabled or not visible[i]:
            continue
        p = int(cache.parent[i])
        if p < 0:
            out.append((i, 0, len(cache.nodes)))
        elif cache.nodes[p].kind == "camera":  # a head-light lights the whole scene
            out.append((i, 0, len(cache.nodes)))
        else:
            out.append((i, p, int(cache.end[p])))
    return out


def build_render_list(scene, overrides: dict | None = None) -> RenderList:
    """Draw groups for ``scene``; ``overrides`` (a viewport's display toggles such as
    ``polygon_mode``) beat every RenderState in the scene, without changing the scene."""
    cache = scene.cache
    overrides = dict(overrides or {})
    cache.update()
    nodes, end = cache.nodes, cache.end
    n = len(nodes)
    visible = visibility(cache)
    scopes = _light_scopes(cache, visible)
    state_overrides = {k: v for k, v in overrides.items() if k in STATE_FIELDS}
    base_state = dict(STATE_DEFAULTS)
    base_state.update(scene.settings.overrides())
    base_state.update(state_overrides)
    # scope stack entries: (end, state dict, feature state tuple, RenderState nodes,
    #                       (front material, back material), (texture, its instance))
    stack: list[tuple] = [(n, base_state, _feature_tuple(base_state), (), (None, None), (None, -1))]
    groups: dict[tuple, DrawGroup] = {}
    visited = dropped = 0
    for i in range(n):
        if not visible[i]:
            continue
        visited += 1
        while stack[-1][0] <= i:
            stack.pop()
        top = stack[-1]
        _, state, fst, rs_nodes, material, tex = top
        node = nodes[i]
        kind = node.kind
        if kind == "render_state":
            ov = {k: v for k, v in node.overrides().items() if k not in state_overrides}
            new = {**state, **ov} if ov else state  # (in scope even when empty: a uniform-only
            stack.append((int(end[i]), new, _feature_tuple(new) if ov else fst,  # value set later
                          rs_nodes + (node,), material, tex))  # needs no rebuild)
        elif kind == "material":
            stack.append((int(end[i]), state, fst, rs_nodes, node.applied(*material), tex))
        elif kind == "texture":
            stack.append((int(end[i]), state, fst, rs_nodes, material, (node, i)))
        elif kind == "geometry":
            # a shape's own point size, line width and front/back polygon modes: one state, or
            # two when its faces are drawn in different modes (renderer.gl.draw_state)
            for pstate in node_states(node, state, state_overrides):
                own = {k: v for k, v in pstate.items() if k not in state or state[k] != v
                       or k == "cull" and "edge_faces" in pstate}  # (a face keeps its cull)
                pfst = _feature_tuple(pstate) if own else fst
                own_key = tuple(sorted(own.items()))
                mesh = node.mesh_for(pstate["shading"], pstate.get("unfilled", False)) \
                    if hasattr(node, "mesh_for") else node.mesh
                mat, back = node.material.applied(*material) if node.material is not None else material
                tnode, ti = (node.texture, i) if node.texture is not None else tex
                lights = tuple(li for li, lo, hi in scopes if lo <= i < hi)
                if len(lights) > MAX_LIGHTS:
                    dropped += len(lights) - MAX_LIGHTS
                    lights = lights[:MAX_LIGHTS]
                ctx = BuildContext(pstate, mesh, tuple(nodes[li] for li in lights), mat, tnode, overrides)
                prog = program_key(ctx)
                lit = prog.part("lighting") is not None
                tkey = prog.part("texture")
                if tkey is None:
                    tnode, ti = None, -1
                elif not tkey.eye_linear:
                    ti = -1  # only eye planes depend on where the texture node sits
                mat_id = mat.id if mat is not None else None
                if back is mat:
                    back = SAME
                else:  # (a back material of its own: a group of its own)
                    mat_id = (mat_id, back.id if back is not None else None)
                key = (scene.serial, mesh.id, mat_id, pfst,
                       tuple(r.id for r in rs_nodes), lights if lit else (), prog,
                       tnode.id if tnode is not None else None, ti, own_key)
                g = groups.get(key)
                if g is None:
                    g = groups[key] = DrawGroup(mesh, mat, pfst, rs_nodes, base_state,
                                                lights if lit else (), prog, tnode, ti, key,
                                                settings_node=scene.settings, display=state_overrides,
                                                back_material_node=back, node_state=own)
                g.instances.append(i)
                g.colors.append(node.color)
                g.node_ids.append(node.id)
    ordered = sorted(_batch_textures(groups), key=lambda g: (repr(g.program), repr(g.key[2:]), g.mesh.id))
    return RenderList(ordered, [li for li, _, _ in scopes], visited, dropped)


def _feature_tuple(state: dict) -> tuple:
    return tuple((k, state[k]) for k in _FEATURE_STATE)


ARRAY_BYTES = 256 << 20  # one texture array holds at most this much of its layers' level 0


def _batch_textures(groups: dict) -> list[DrawGroup]:
    """The groups with those that differ only in their texture's pixels merged, up to
    ``MAX_LAYERS`` textures (and ``ARRAY_BYTES``) per merged group
    (``features.texture.signature``)."""
    out, buckets = [], {}
    for key, g in groups.items():
        tkey = g.program.part("texture")
        if tkey is None or g.texture_instance != -1 or not batchable(tkey):
            out.append(g)
            continue
        sig = signature(g.texture)
        buckets.setdefault(key[:7] + (sig, key[9:]), []).append(g)  # (key[9:]: a shape's own state)
    for bkey, gs in buckets.items():
        if len(gs) == 1:
            out.append(gs[0])
            continue
        first = gs[0]
        program = _array_program(first.program)
        w, h, channels = bkey[7][:3]  # at most ARRAY_BYTES of level 0 in one array
        step = max(1, min(MAX_LAYERS, ARRAY_BYTES // max(1, w * h * channels)))
        for lo in range(0, len(gs), step):
            part = gs[lo:lo + step]
            if len(part) == 1:
                out.append(part[0])
                continue
            textures = tuple(g.texture for g in part)
            m = DrawGroup(first.mesh, first.material_node, first.state, first.state_nodes,
                          first.base_state, first.lights, program, textures[0], -1,
                          bkey[:6] + (program, tuple(t.id for t in textures), -1) + bkey[8],
                          textures=textures, signature=bkey[7], settings_node=first.settings_node,
                          display=first.display, back_material_node=first.back_material_node,
                          node_state=first.node_state)
            for layer, g in enumerate(part):
                m.instances += g.instances
                m.colors += g.colors
                m.node_ids += g.node_ids
                m.layers += [layer] * len(g.instances)
            out.append(m)
    return out


def _array_program(key: ProgramKey) -> ProgramKey:
    parts = tuple((n, replace(k, array=True)) if n == "texture" else (n, k) for n, k in key.parts)
    return replace(key, parts=parts)


def back_to_front(groups, world, view, stamp=None, flags=None):
    """The draw order of the transparent ``groups`` seen through ``view``: farthest first.

    Every instance is an object at its bounding-box centre (``DrawGroup.centres``), sorted by
    its eye-space z (most negative, the farthest, first; ties keep the groups' and the
    instances' order).  Returns ``(orders, runs)``: per group, its instance positions
    (indices into ``group.instances``) in that order, which is how its instance buffer is to
    be filled; and the draws, ``(group index, first, count, flag)`` each a run of consecutive
    buffer entries of one group, in the global order.  ``flags`` (per group, a bool per
    instance, e.g. selected or not) cuts runs where the flag changes."""
    view = np.asarray(view, dtype=np.float64)
    zs = [g.centres(world, stamp) @ view[2, :3] + view[2, 3] for g in groups]
    counts = np.array([len(z) for z in zs], dtype=np.int64)
    if counts.sum() == 0:
        return [np.zeros(0, np.int64) for _ in groups], []
    gid = np.repeat(np.arange(len(groups)), counts)
    loc = np.concatenate([np.arange(n) for n in counts])
    seq = np.lexsort((loc, gid, np.concatenate(zs)))
    gs, ls = gid[seq], loc[seq]
    by_group = np.argsort(gs, kind="stable")
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    orders = np.split(ls[by_group], np.cumsum(counts)[:-1])
    rank = np.empty(len(seq), dtype=np.int64)
    rank[by_group] = np.arange(len(seq)) - np.repeat(starts, counts)
    flag = np.zeros(len(seq), dtype=bool)
    if flags is not None:
        flag = np.concatenate([np.asarray(f, dtype=bool) for f in flags])[starts[gs] + ls]
    cut = np.flatnonzero((np.diff(gs) != 0) | (np.diff(flag) != 0)) + 1
    first = np.concatenate(([0], cut))
    size = np.diff(np.concatenate((first, [len(seq)])))
    runs = [(int(gs[i]), int(rank[i]), int(n), bool(flag[i])) for i, n in zip(first, size, strict=True)]
    return orders, runs
