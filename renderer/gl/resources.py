"""The one place that creates, uploads and deletes GL buffers and vertex arrays.

Scene objects never hold GL ids.  ``GpuCache`` maps a ``MeshData`` (by its ``id``) to its
vertex and index buffers, uploaded once and reused by every draw group that draws the mesh;
each group owns an instance buffer and a vertex array object.  After the render list is
rebuilt, ``collect`` frees whatever no group uses any more.  Frees are queued and carried out
by ``flush`` while the context is current (never from ``__del__``).
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL

__all__ = ["GpuCache", "MeshBuffers", "GroupBuffers"]

_F = 4  # sizeof(float)
INSTANCE_FLOATS = 29  # mat4 model + mat3 normal + vec4 colour


class MeshBuffers:
    def __init__(self, mesh):
        self.mesh_id = mesh.id
        self.vbos: dict[int, int] = {}  # attribute location -> buffer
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


class GroupBuffers:
    """The VAO and instance buffer of one draw group."""

    def __init__(self, mesh: MeshBuffers):
        self.mesh = mesh
        self.vao = GL.glGenVertexArrays(1)
        self.instance_vbo = GL.glGenBuffers(1)
        self.capacity = 0
        self.count = 0
        GL.glBindVertexArray(self.vao)
        for loc, (buf, size) in mesh.vbos.items():
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buf)
            GL.glEnableVertexAttribArray(loc)
            GL.glVertexAttribPointer(loc, size, GL.GL_FLOAT, GL.GL_FALSE, 0, None)
        for loc in range(4, 12):
            GL.glEnableVertexAttribArray(loc)
            GL.glVertexAttribDivisor(loc, 1)
        self.first = -1
        self.point_instances(0)
        GL.glBindVertexArray(0)

    def point_instances(self, first: int) -> None:
        """Make instance ``first`` of the buffer the first one drawn, with the VAO bound.

        OpenGL 3.3 has no base instance: a draw of a sub-range of instances (the selected ones,
        which the selection outline draws apart) re-points the per-instance attributes."""
        if first == self.first:
            return
        self.first = first
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.instance_vbo)
        stride = INSTANCE_FLOATS * _F
        base = first * INSTANCE_FLOATS
        for col in range(4):  # model matrix columns
            self._instance_attr(4 + col, 4, base + col * 4, stride)
        for col in range(3):  # normal matrix columns
            self._instance_attr(8 + col, 3, base + 16 + col * 3, stride)
        self._instance_attr(11, 4, base + 25, stride)

    @staticmethod
    def _instance_attr(loc, size, offset_floats, stride):
        GL.glVertexAttribPointer(loc, size, GL.GL_FLOAT, GL.GL_FALSE, stride,
                                 ctypes.c_void_p(offset_floats * _F))

    def upload(self, data: np.ndarray) -> None:
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.instance_vbo)
        if data.nbytes > self.capacity:
            GL.glBufferData(GL.GL_ARRAY_BUFFER, data.nbytes, data, GL.GL_DYNAMIC_DRAW)
            self.capacity = data.nbytes
        else:
            GL.glBufferSubData(GL.GL_ARRAY_BUFFER, 0, data.nbytes, data)
        self.count = len(data)


class GpuCache:
    def __init__(self):
        self.meshes: dict[int, MeshBuffers] = {}
        self.groups: dict[int, GroupBuffers] = {}  # id(DrawGroup) -> buffers
        self._doomed_buffers: list[int] = []
        self._doomed_vaos: list[int] = []
        self.targets: dict[str, object] = {}  # name -> MaskTarget (renderer.gl.outline)
        self._empty_vao = 0

    def mesh(self, mesh) -> MeshBuffers:
        mb = self.meshes.get(mesh.id)
        if mb is None:
            mb = self.meshes[mesh.id] = MeshBuffers(mesh)
        return mb

    def group(self, group) -> GroupBuffers:
        gb = self.groups.get(id(group))
        if gb is None:
            gb = self.groups[id(group)] = GroupBuffers(self.mesh(group.mesh))
        return gb

    def empty_vao(self) -> int:
        """A VAO with no attributes, for full-screen passes that make their vertices from
        ``gl_VertexID`` (a core context draws nothing without a VAO bound)."""
        if not self._empty_vao:
            self._empty_vao = GL.glGenVertexArrays(1)
        return self._empty_vao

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
        """Queue the deletion of every group buffer and mesh not used by ``live_groups``."""
        live = {id(g) for g in live_groups}
        for key in [k for k in self.groups if k not in live]:
            gb = self.groups.pop(key)
            self._doomed_vaos.append(gb.vao)
            self._doomed_buffers.append(gb.instance_vbo)
        used = {g.mesh.id for g in live_groups}
        for key in [k for k in self.meshes if k not in used]:
            self._doomed_buffers += self.meshes.pop(key).buffers()

    def flush(self) -> None:
        """Delete what ``collect`` queued; the context must be current."""
        if self._doomed_vaos:
            GL.glDeleteVertexArrays(len(self._doomed_vaos), self._doomed_vaos)
            self._doomed_vaos = []
        if self._doomed_buffers:
            GL.glDeleteBuffers(len(self._doomed_buffers), self._doomed_buffers)
            self._doomed_buffers = []

    def release_all(self) -> None:
        self.collect([])
        for t in self.targets.values():
            t.release()
        self.targets.clear()
        if self._empty_vao:
            self._doomed_vaos.append(self._empty_vao)
            self._empty_vao = 0
        self.flush()
