"""Render passes and the per-frame context they share.

A frame is a list of passes run in order over one ``Frame`` (the view, the projection, the
lights in the lighting frame, the render list, the GPU cache): today the main pass, then the
selection outline when asked (``renderer.gl.outline``); a shadow-map, impostor, mip-level or
picking pass is one more ``Pass`` whose ``run`` draws into a render target
(``renderer.gl.targets``), not a branch inside ``Renderer.render``.

``MainPass`` draws the opaque groups of the render list into the bound framebuffer: per group
it picks the program for the group's key and this frame (rigid view, rigid normals), lets each
of the key's features ``bind`` its uniforms, sets the fixed-function state that differs, aims
the mesh's VAO at the group's instance buffer and draws instanced (twice when some instances
are selected: the selected ones write stencil 1).

``TransparentPass`` then draws the groups with blending on, back to front by object
(``renderlist.back_to_front``: each instance at the eye-space depth of its bounding-box
centre, farthest first, across all of them).  Each such group's instance buffer is filled in
that order, so the draws are runs of consecutive instances (one instanced call per run; a run
ends where the next farther instance belongs to another group, or where the selection
changes); the buffer is re-uploaded only when the order or the instances changed, so a
camera that does not move (or moves without changing the order) uploads nothing.  The
renderer's own upload leaves these groups to this pass.  Where groups interleave in depth a
group is drawn in many runs: going back to a group rebinds its uniforms only when its program
(or, for a texture, the texture unit) served a group with other uniform inputs since (another
material, state, lights or texture: ``group_inputs``), and a run starts at its
first instance with ``glDrawElementsInstancedBaseInstance`` where the context has it (OpenGL
4.2; llvmpipe's 4.5 does), else by re-pointing the instance attributes (3.3).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from OpenGL import GL

from . import face_edges
from .renderlist import back_to_front

__all__ = ["Frame", "Pass", "MainPass", "TransparentPass", "bind_group", "group_inputs"]


@dataclass
class Frame:
    """Everything the passes of one frame share."""

    number: int
    scene: object
    cache: object  # the scene's WorldCache
    render_list: object
    gpu: object  # GpuCache
    programs: object  # ProgramCache
    state: object  # the fixed-function state tracker
    stats: object  # FrameStats
    view: np.ndarray
    projection: np.ndarray
    world_space: bool
    eye_lights: dict
    view32: np.ndarray = None
    view_n: np.ndarray = None
    viewproj32: np.ndarray = None
    eye_pos: np.ndarray = None
    eye_dir: np.ndarray = None
    view_z: np.ndarray = None
    time: float = 0.0  # seconds, for animated uniforms (a texture's scroll and spin)
    marks: dict = field(default_factory=dict)  # id(group) -> (order, k) of selected instances
    marking: bool = False


class Pass:
    """One step of a frame; ``run`` draws with the frame's context."""

    name = "pass"

    def run(self, frame: Frame) -> None:
        raise NotImplementedError


class MainPass(Pass):
    name = "main"

    def run(self, frame: Frame, groups=None) -> None:
        """Draw ``groups`` (the opaque groups of the render list when None) with the z-buffer."""
        stats, marks, marking = frame.stats, frame.marks, frame.marking
        current = None
        for g in frame.render_list.opaque if groups is None else groups:
            if not frame.gpu.instance_buffer(g).count:  # every instance culled
                continue
            current, ib, va, prim, count = _setup(frame, g, current)
            k = marks.get(id(g), (None, 0))[1] if marking else 0
            if face_edges.wanted(g, g.uniform_state()):  # one face of a shape in line mode
                stats.draw_calls += face_edges.draw(frame, g, ib, va, k, marking)
                stats.instances += ib.count
                continue
            if k:  # the selected instances (uploaded first): stencil 1
                va.point(ib, 0)
                GL.glStencilFunc(GL.GL_ALWAYS, 1, 0xFF)
                GL.glDrawElementsInstanced(prim, count, GL.GL_UNSIGNED_INT, None, k)
                stats.draw_calls += 1
            if k < ib.count:
                if marking:
                    GL.glStencilFunc(GL.GL_ALWAYS, 0, 0xFF)
                va.point(ib, k)
                GL.glDrawElementsInstanced(prim, count, GL.GL_UNSIGNED_INT, None, ib.count - k)
                stats.draw_calls += 1
            stats.instances += ib.count
            stats.triangles += g.mesh.triangle_count * ib.count
        GL.glBindVertexArray(0)
        GL.glUseProgram(0)


class TransparentPass(Pass):
    """The groups with blending on, after the opaque ones, farthest instance first."""

    name = "transparent"
    base_instance = None  # glDrawElementsInstancedBaseInstance usable (found on the first run)

    def run(self, frame: Frame) -> None:
        groups = frame.render_list.transparent
        if not groups:
            return
        if self.base_instance is None:
            self.base_instance = _has_base_instance()
        stats, cache = frame.stats, frame.cache
        flags = [_selected(g, frame.marks) for g in groups] if frame.marking else None
        orders, runs = back_to_front(groups, cache.world, frame.view, cache.world_version, flags)
        for g, order in zip(groups, orders, strict=True):
            stats.uploaded_instances += _upload_in_order(frame, g, order)
        current, drawn, holds, textured = None, None, {}, None
        base = self.base_instance
        for gi, first, n, flag in runs:
            g = groups[gi]
            if g is not drawn:
                prog = frame.programs.get(g.frame_program(frame.world_space))
                inputs = group_inputs(g)
                bind = holds.get(prog.id) != inputs or (g.texture is not None and textured != inputs)
                current, ib, va, prim, count = _setup(frame, g, current, bind)
                holds[prog.id] = inputs
                textured = inputs if g.texture is not None else textured
                drawn = g
                if base:
                    va.point(ib, 0)
            if frame.marking:
                GL.glStencilFunc(GL.GL_ALWAYS, int(flag), 0xFF)
            if base:
                GL.glDrawElementsInstancedBaseInstance(prim, count, GL.GL_UNSIGNED_INT, None, n, first)
            else:
                va.point(ib, first)
                GL.glDrawElementsInstanced(prim, count, GL.GL_UNSIGNED_INT, None, n)
            stats.draw_calls += 1
        for g in groups:
            stats.instances += len(g.instances)
            stats.triangles += g.mesh.triangle_count * len(g.instances)
        GL.glBindVertexArray(0)
        GL.glUseProgram(0)


def group_inputs(g) -> tuple:
    """What the features' ``bind`` of ``g`` reads (besides the frame): two groups of one program
    with equal inputs set the same uniforms and textures."""
    c = g.__dict__.get("_inputs")
    if c is None:
        c = g._inputs = (id(g.material_node), tuple(map(id, g.state_nodes)), g.state, g.lights,
                         id(g.texture), tuple(map(id, g.textures)), g.texture_instance,
                         id(g.settings_node), tuple(sorted(g.display.items())),
                         id(g.back_material_node))
    return c


def _has_base_instance() -> bool:
    """The context draws instanced from a base instance (OpenGL 4.2 or ARB_base_instance)."""
    try:
        version = (int(GL.glGetIntegerv(GL.GL_MAJOR_VERSION)), int(GL.glGetIntegerv(GL.GL_MINOR_VERSION)))
        return version >= (4, 2) and bool(GL.glDrawElementsInstancedBaseInstance)
    except Exception:  # (an old context, or PyOpenGL without the entry point)
        return False


def _selected(g, marks) -> np.ndarray:
    """A bool per instance of ``g`` (in ``g.instances`` order): selected or not (from the
    selection's ``outline.partition``: its order puts the ``k`` selected ones first)."""
    out = np.zeros(len(g.instances), dtype=bool)
    order, k = marks.get(id(g), (None, 0))
    if k:
        if order is None:
            out[:] = True
        else:
            out[order[:k]] = True
    return out


def _upload_in_order(frame: Frame, g, order: np.ndarray) -> int:
    """Fill ``g``'s instance buffer in ``order`` unless it already holds exactly that; returns
    how many instances were uploaded.  The instance data in tree order (and whether the
    instances are rigid) is kept while the matrices and instances stay the same, so a new
    order alone (the camera moved) is a permutation and an upload."""
    cache = frame.cache
    ib = frame.gpu.instance_buffer(g)
    made = (cache.world_version, g.content_key())
    stamp = made + (order.tobytes(),)
    if ib.stamp == stamp and ib.count == len(g.instances):
        g.rigid = not ib.normals
        return 0
    c = g.__dict__.get("_unsorted")
    if c is None or c[0] != made:
        rigid = "normal" not in g.program.layout or g.rigid_normals(cache.world)
        c = g._unsorted = (made, rigid, g.instance_data(cache.world, with_normals=not rigid))
    g.rigid = c[1]
    ib.upload(c[2][order], normals=not g.rigid, layered=bool(g.textures))
    ib.stamp = stamp
    return len(g.instances)


def bind_group(frame: Frame, g, current, bind: bool = True, depth_test: bool | None = None):
    """Make ``g``'s program current (``current`` is the one in use; frame uniforms set once per
    frame), let its features bind their uniforms (unless ``bind`` is False: the program still
    holds ``g``'s) and set its fixed-function state (``depth_test`` beats the group's own when
    given: the painter's algorithm draws with it off).  Returns the program."""
    prog = frame.programs.get(g.frame_program(frame.world_space))
    if prog is not current:
        GL.glUseProgram(prog.id)
        if prog.frame_set != frame.number:
            _frame_uniforms(prog, frame)
    if bind:
        for feature, _k in g.program.features():
            feature.bind(prog, g, frame)
    st = g.uniform_state()
    frame.state.set(st if depth_test is None else {**st, "depth_test": depth_test})
    return prog


def _setup(frame: Frame, g, current, bind: bool = True):
    """Make ``g`` drawable (``bind_group``), with its VAO and index buffer.  Returns
    ``(program, instance buffer, vertex array, primitive, index count)``."""
    prog = bind_group(frame, g, current, bind)
    st = g.uniform_state()
    ib = frame.gpu.instance_buffer(g)
    va = frame.gpu.vao(g.mesh, g.program.layout)
    mb = va.mesh
    GL.glBindVertexArray(va.vao)
    if st["polygon_mode"] == "line" and mb.edge_ebo and "edge_faces" not in st:
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, mb.edge_ebo)
        prim, count = GL.GL_LINES, mb.edge_count
    else:
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, mb.ebo)
        prim, count = mb.prim, mb.count
    return prog, ib, va, prim, count


def _frame_uniforms(prog, frame: Frame) -> None:
    GL.glUniformMatrix4fv(prog.loc("u_view"), 1, GL.GL_TRUE, frame.view32)
    GL.glUniformMatrix3fv(prog.loc("u_view_normal"), 1, GL.GL_TRUE, frame.view_n)
    GL.glUniformMatrix4fv(prog.loc("u_viewproj"), 1, GL.GL_TRUE, frame.viewproj32)
    GL.glUniform3f(prog.loc("u_eye_pos"), *frame.eye_pos)
    GL.glUniform3f(prog.loc("u_eye_dir"), *frame.eye_dir)
    GL.glUniform4f(prog.loc("u_view_z"), *frame.view_z)
    prog.frame_set = frame.number
