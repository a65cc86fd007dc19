"""The one place that creates, uploads and deletes GL buffers, vertex arrays and textures.

Scene objects never hold GL ids.  ``GpuCache`` keeps

* per mesh (``MeshData.id``): its vertex and index buffers, uploaded once;
* per (mesh, vertex layout): a vertex array object.  The layout is the set of attributes the
  program reads; the per-instance attributes are re-pointed at a group's instance buffer when
  a different group draws with it (``VertexArray.point``), so VAOs survive render-list rebuilds;
* per draw group content (``DrawGroup.buffer_key``: the scene, the instances and their colours,
  so it is stable across rebuilds that change programs, materials or textures): an instance
  buffer, re-uploaded only when its matrices, its instances or their colours changed;
* per Texture node: a texture object (``renderer.gl.textures``), re-uploaded when its image or
  mipmap levels change, its sampler parameters set when they change; per batch of Texture
  nodes that a draw group samples as one array (``DrawGroup.textures``): a texture array, one
  layer per node, a layer re-uploaded when its node's image changes.

``collect`` queues the deletion of whatever no live group uses; ``flush`` carries the deletions
out while the context is current (never from ``__del__``).
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL

from .features.texture import array_shape
from .textures import LevelTint, TextureArray, TextureObject

__all__ = ["GpuCache", "MeshBuffers", "VertexArray", "InstanceBuffer", "PainterBuffers"]

_F = 4  # sizeof(float)
INSTANCE_FLOATS = 29  # mat4 model + mat3 normal + vec4 colour (20 without the normal matrix)
_ATTR = {"normal": 1, "uv": 2, "color": 3}
_LAYER = 12  # the per-instance texture-array layer (a group that batches textures)


class MeshBuffers:
    def __init__(self, mesh):
        self.mesh_id = mesh.id
        self.vbos: dict[int, tuple[int, int]] = {}  # attribute location -> (buffer, size)
        for loc, arr in ((0, mesh.positions), (1, mesh.normals), (2, mesh.uvs), (3, mesh.colors)):
            if arr is None:
                continue
            buf = GL.glGenBuffers(1)
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buf)
            GL.glBufferData(GL.GL_ARRAY_BUFFER, arr.nbytes, arr, GL.GL_STATIC_DRAW)
            self.vbos[loc] = (buf, arr.shape[1])
        self.ebo = GL.glGenBuffers(1)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, self.ebo)
        GL.glBufferData(GL.GL_ELEMENT_ARRAY_BUFFER, mesh.indices.nbytes, mesh.indices, GL.GL_STATIC_DRAW)
        self.count = int(mesh.indices.size)
        self.prim = {"triangles": GL.GL_TRIANGLES, "lines": GL.GL_LINES, "points": GL.GL_POINTS}[mesh.mode]
        self.edge_ebo, self.edge_count = 0, 0
        if mesh.edges is not None:
            self.edge_ebo = GL.glGenBuffers(1)
            GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, self.edge_ebo)
            GL.glBufferData(GL.GL_ELEMENT_ARRAY_BUFFER, mesh.edges.nbytes, mesh.edges, GL.GL_STATIC_DRAW)
            self.edge_count = int(mesh.edges.size)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, 0)

    def buffers(self) -> list[int]:
        return [b for b, _ in self.vbos.values()] + [b for b in (self.ebo, self.edge_ebo) if b]


class InstanceBuffer:
    """One draw group's per-instance data: ``width`` floats per instance: the model matrix,
    the normal matrix (left out when the instances are rigid and it is not read: ``normals``),
    the colour, and the texture-array layer when the group batches textures (``layered``)."""

    def __init__(self):
        self.vbo = GL.glGenBuffers(1)
        self.capacity = 0
        self.count = 0
        self.width = INSTANCE_FLOATS
        self.normals = True
        self.layered = False
        self.stamp = None  # what the data was made from (world version, content, order)
        self.uploads = 0

    def upload(self, data: np.ndarray, normals: bool = True, layered: bool = False) -> None:
        if not len(data):  # every instance culled: nothing to draw, nothing to send
            self.count, self.normals, self.layered = 0, normals, layered
            self.width = 20 + 9 * normals + layered
            self.uploads += 1
            return
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.vbo)
        if data.nbytes > self.capacity:
            GL.glBufferData(GL.GL_ARRAY_BUFFER, data.nbytes, data, GL.GL_DYNAMIC_DRAW)
            self.capacity = data.nbytes
        else:
            GL.glBufferSubData(GL.GL_ARRAY_BUFFER, 0, data.nbytes, data)
        self.count, self.width = len(data), int(data.shape[1])
        self.normals, self.layered = normals, layered
        assert self.width == 20 + 9 * normals + layered, (self.width, normals, layered)
        self.uploads += 1


class VertexArray:
    """A VAO for one mesh and vertex layout; ``point`` aims its instance attributes."""

    def __init__(self, mesh: MeshBuffers, layout: tuple[str, ...]):
        self.mesh = mesh
        self.layout = layout
        self.vao = GL.glGenVertexArrays(1)
        GL.glBindVertexArray(self.vao)
        for loc, (buf, size) in mesh.vbos.items():
            if loc != 0 and not any(_ATTR[a] == loc for a in layout):
                continue
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buf)
            GL.glEnableVertexAttribArray(loc)
            GL.glVertexAttribPointer(loc, size, GL.GL_FLOAT, GL.GL_FALSE, 0, None)
        for loc in range(4, _LAYER + 1):
            GL.glVertexAttribDivisor(loc, 1)
        for loc in (4, 5, 6, 7, 11):
            GL.glEnableVertexAttribArray(loc)
        self.aimed = None  # (instance buffer, its width, first instance)
        GL.glBindVertexArray(0)

    def point(self, buf: InstanceBuffer, first: int = 0) -> None:
        """Aim the per-instance attributes at instance ``first`` of ``buf`` (the VAO bound).

        OpenGL 3.3 has no base instance: a draw of a sub-range of instances (the selected ones,
        which the selection outline draws apart) re-points the attributes too."""
        normals, layered = buf.normals, buf.layered
        aim = (buf.vbo, normals, layered, first)
        if aim == self.aimed:
            return
        if self.aimed is None or self.aimed[1] != normals:
            for loc in (8, 9, 10):
                (GL.glEnableVertexAttribArray if normals else GL.glDisableVertexAttribArray)(loc)
        if self.aimed is None or self.aimed[2] != layered:
            (GL.glEnableVertexAttribArray if layered else GL.glDisableVertexAttribArray)(_LAYER)
        self.aimed = aim
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buf.vbo)
        stride = buf.width * _F
        base = first * buf.width
        for col in range(4):  # model matrix columns
            _attr(4 + col, 4, base + col * 4, stride)
        if normals:
            for col in range(3):  # normal matrix columns
                _attr(8 + col, 3, base + 16 + col * 3, stride)
        color = 16 + 9 * normals
        _attr(11, 4, base + color, stride)
        if layered:
            _attr(_LAYER, 1, base + color + 4, stride)


class PainterBuffers:
    """The painter's algorithm's copy of one draw group (``renderer.gl.painter``): its
    triangles unindexed, three vertices each, in the instance's own coordinates, each vertex
    carrying its instance's row of instance data as plain vertex attributes (divisor 0), so one
    draw can paint triangles of many instances in any order.  ``upload`` refills the buffers."""

    def __init__(self):
        self.vbos: dict[int, int] = {}  # attribute location -> buffer (0-3: mesh, 4: instance rows)
        self.vao = GL.glGenVertexArrays(1)
        self.layout: tuple | None = None
        self.count = 0

    def upload(self, arrays: dict, rows: np.ndarray, layout: tuple[str, ...]) -> None:
        """``arrays``: positions (and normals, uvs, colors when the mesh has them) per vertex;
        ``rows``: the instance data row of each vertex (``DrawGroup.instance_data`` with normals)."""
        GL.glBindVertexArray(self.vao)
        names = {0: "positions", 1: "normals", 2: "uvs", 3: "colors"}
        wanted = [0] + [loc for loc in (1, 2, 3) if any(_ATTR[a] == loc for a in layout)]
        for loc in range(13):
            GL.glDisableVertexAttribArray(loc)
        for loc in wanted + [4]:
            arr = rows if loc == 4 else arrays.get(names[loc])
            if arr is None:
                continue
            arr = np.ascontiguousarray(arr, dtype=np.float32)
            buf = self.vbos.get(loc)
            if buf is None:
                buf = self.vbos[loc] = int(GL.glGenBuffers(1))
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buf)
            GL.glBufferData(GL.GL_ARRAY_BUFFER, arr.nbytes, arr, GL.GL_STATIC_DRAW)
            if loc < 4:
                GL.glEnableVertexAttribArray(loc)
                GL.glVertexAttribDivisor(loc, 0)
                GL.glVertexAttribPointer(loc, arr.shape[1], GL.GL_FLOAT, GL.GL_FALSE, 0, None)
                continue
            width = arr.shape[1]
            stride = width * _F
            for col in range(4):
                _row_attr(4 + col, 4, col * 4, stride)
            for col in range(3):
                _row_attr(8 + col, 3, 16 + col * 3, stride)
            _row_attr(11, 4, 25, stride)
            if width > INSTANCE_FLOATS:
                _row_attr(_LAYER, 1, 29, stride)
        GL.glBindVertexArray(0)
        self.layout = layout
        self.count = len(rows)

    def buffers(self) -> list[int]:
        return list(self.vbos.values())


def _row_attr(loc, size, offset_floats, stride):
    GL.glEnableVertexAttribArray(loc)
    GL.glVertexAttribDivisor(loc, 0)
    _attr(loc, size, offset_floats, stride)


def _attr(loc, size, offset_floats, stride):
    GL.glVertexAttribPointer(loc, size, GL.GL_FLOAT, GL.GL_FALSE, stride,
                             ctypes.c_void_p(offset_floats * _F))


def _array_key(group) -> tuple:
    """A texture array's key: its layers' Texture ids and its shape
    (``features.texture.array_shape``), so the same textures with images of another size or
    format, or mipmapped now, get a new array, never the old one."""
    return (tuple(t.id for t in group.textures), array_shape(group.signature))


class GpuCache:
    def __init__(self):
        self.meshes: dict[int, MeshBuffers] = {}
        self.vaos: dict[tuple, VertexArray] = {}  # (mesh id, layout) -> VAO
        self.instances: dict[tuple, InstanceBuffer] = {}  # DrawGroup.buffer_key -> buffer
        self.textures: dict[str, TextureObject] = {}  # Texture node id -> texture object
        self.arrays: dict[tuple, TextureArray] = {}  # Texture node ids (the layers) -> array
        self.tints: dict[tuple, LevelTint] = {}
        self._doomed_buffers: list[int] = []
        self._doomed_vaos: list[int] = []
        self._doomed_textures: list[int] = []
        self.targets: dict[str, object] = {}  # name -> render target (renderer.gl.targets)
        self._empty_vao = 0
        self.painters: dict[tuple, PainterBuffers] = {}  # (painter, slot) -> copy of a group
        self.painter_ebo = 0  # their per-frame order of triangles
        self._max_texture_size = 0
        self.warnings: list[str] = []  # one line per upload that had to change an image

    def mesh(self, mesh) -> MeshBuffers:
        mb = self.meshes.get(mesh.id)
        if mb is None:
            mb = self.meshes[mesh.id] = MeshBuffers(mesh)
        return mb

    def vao(self, mesh, layout: tuple[str, ...]) -> VertexArray:
        key = (mesh.id, layout)
        va = self.vaos.get(key)
        if va is None:
            va = self.vaos[key] = VertexArray(self.mesh(mesh), layout)
        return va

    def instance_buffer(self, group) -> InstanceBuffer:
        key = group.buffer_key
        ib = self.instances.get(key)
        if ib is None:
            ib = self.instances[key] = InstanceBuffer()
        return ib

    @property
    def max_texture_size(self) -> int:
        if not self._max_texture_size:
            self._max_texture_size = int(GL.glGetIntegerv(GL.GL_MAX_TEXTURE_SIZE))
        return self._max_texture_size

    def texture(self, node) -> TextureObject:
        """The texture object of Texture ``node``, uploaded and with its parameters current."""
        t = self.textures.get(node.id)
        if t is None:
            t = self.textures[node.id] = TextureObject()
        t.refresh(node, self.max_texture_size)
        if t.warnings:
            self.warnings += t.warnings
            t.warnings = []
        return t

    def texture_array(self, group) -> TextureArray:
        """The texture array of a group that batches textures (``group.textures``, alike in
        size, format, levels and parameters), uploaded and with its parameters current."""
        key = _array_key(group)
        t = self.arrays.get(key)
        if t is None:
            t = self.arrays[key] = TextureArray(len(group.textures))
        t.refresh(group.textures, self.max_texture_size)
        if t.warnings:
            self.warnings += t.warnings
            t.warnings = []
        return t

    def level_tint(self, tex, array: bool = False) -> LevelTint:
        """A texture with ``tex``'s level sizes and sampler state, each level one colour (an
        array of one layer for a texture array)."""
        key = (tex.width, tex.height, tex.levels, array)
        t = self.tints.get(key)
        if t is None:
            t = self.tints[key] = LevelTint(tex.width, tex.height, tex.levels, array)
        t.copy_sampler(tex)
        return t

    def empty_vao(self) -> int:
        """A VAO with no attributes, for full-screen passes that make their vertices from
        ``gl_VertexID`` (a core context draws nothing without a VAO bound)."""
        if not self._empty_vao:
            self._empty_vao = GL.glGenVertexArrays(1)
        return self._empty_vao

    def painter(self, key: tuple) -> PainterBuffers:
        """The painter's buffers ``key`` = (painter, slot) (made on first use)."""
        p = self.painters.get(key)
        if p is None:
            p = self.painters[key] = PainterBuffers()
        return p

    def painter_order(self, indices: np.ndarray) -> int:
        """Upload the painter's triangle order (uint32 vertex indices); returns the buffer."""
        if not self.painter_ebo:
            self.painter_ebo = int(GL.glGenBuffers(1))
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, self.painter_ebo)
        GL.glBufferData(GL.GL_ELEMENT_ARRAY_BUFFER, indices.nbytes, indices, GL.GL_STREAM_DRAW)
        return self.painter_ebo

    def edge_order(self, indices: np.ndarray) -> int:
        """Upload (and bind, to the bound VAO) the outline edges one face of a shape draws this
        frame (``renderer.gl.face_edges``: uint32 vertex pairs); returns the buffer."""
        if not getattr(self, "edge_ebo", 0):
            self.edge_ebo = int(GL.glGenBuffers(1))
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, self.edge_ebo)
        GL.glBufferData(GL.GL_ELEMENT_ARRAY_BUFFER, indices.nbytes, indices, GL.GL_STREAM_DRAW)
        return self.edge_ebo

    def drop_painters(self, painter=None, keep: int = 0) -> None:
        """Queue the deletion of painter ``painter``'s buffers from slot ``keep`` on (all of
        every painter's, and the order buffer, when ``painter`` is None)."""
        for key in [k for k in self.painters if painter is None or (k[0] == painter and k[1] >= keep)]:
            p = self.painters.pop(key)
            self._doomed_vaos.append(p.vao)
            self._doomed_buffers += p.buffers()
        if painter is None and self.painter_ebo:
            self._doomed_buffers.append(self.painter_ebo)
            self.painter_ebo = 0

    def target(self, name: str, width: int, height: int, make):
        """The render target ``name`` at ``width`` x ``height``: ``make(width, height)`` builds it
        (and the old one is released) when there is none yet or its size changed."""
        t = self.targets.get(name)
        if t is None or (t.width, t.height) != (width, height):
            if t is not None:
                t.release()
            t = self.targets[name] = make(width, height)
        return t

    def collect(self, live_groups) -> None:
        """Queue the deletion of every buffer, VAO and texture not used by ``live_groups``."""
        live_groups = list(live_groups)
        keys = {g.buffer_key for g in live_groups}
        for key in [k for k in self.instances if k not in keys]:
            self._doomed_buffers.append(self.instances.pop(key).vbo)
        used = {g.mesh.id for g in live_groups}
        for key in [k for k in self.vaos if k[0] not in used]:
            self._doomed_vaos.append(self.vaos.pop(key).vao)
        for key in [k for k in self.meshes if k not in used]:
            self._doomed_buffers += self.meshes.pop(key).buffers()
        textures = {g.texture.id for g in live_groups if g.texture is not None and not g.textures}
        for key in [k for k in self.textures if k not in textures]:
            self._doomed_textures += self.textures.pop(key).names()
        arrays = {_array_key(g) for g in live_groups if g.textures}
        for key in [k for k in self.arrays if k not in arrays]:
            self._doomed_textures += self.arrays.pop(key).names()
        if not textures and not arrays:
            for t in self.tints.values():
                self._doomed_textures += t.names()
            self.tints.clear()

    def flush(self) -> None:
        """Delete what ``collect`` queued; the context must be current."""
        if self._doomed_vaos:
            GL.glDeleteVertexArrays(len(self._doomed_vaos), self._doomed_vaos)
            self._doomed_vaos = []
        if self._doomed_buffers:
            GL.glDeleteBuffers(len(self._doomed_buffers), self._doomed_buffers)
            self._doomed_buffers = []
        if self._doomed_textures:
            GL.glDeleteTextures(self._doomed_textures)
            self._doomed_textures = []

    def release_all(self) -> None:
        self.collect([])
        self.drop_painters()
        for t in self.targets.values():
            t.release()
        self.targets.clear()
        if self._empty_vao:
            self._doomed_vaos.append(self._empty_vao)
            self._empty_vao = 0
        if getattr(self, "edge_ebo", 0):
            self._doomed_buffers.append(self.edge_ebo)
            self.edge_ebo = 0
        self.flush()
