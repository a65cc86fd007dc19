"""Render passes and the per-frame context they share.

A frame is a list of passes run in order over one ``Frame`` (the view, the projection, the
lights in the lighting frame, the render list, the GPU cache): today the main pass, then the
selection outline when asked (``renderer.gl.outline``); a shadow-map, impostor, mip-level or
picking pass is one more ``Pass`` whose ``run`` draws into a render target
(``renderer.gl.targets``), not a branch inside ``Renderer.render``.

``MainPass`` draws the render list into the bound framebuffer: per group it picks the program
for the group's key and this frame (rigid view, rigid normals), lets each of the key's features
``bind`` its uniforms, sets the fixed-function state that differs, aims the mesh's VAO at the
group's instance buffer and draws instanced (twice when some instances are selected: the
selected ones write stencil 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from OpenGL import GL

__all__ = ["Frame", "Pass", "MainPass", "bind_group"]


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


def bind_group(frame: Frame, g, current, depth_test: bool | None = None):
    """Make ``g``'s program current (``current`` is the one already in use), let its features
    bind their uniforms and set its fixed-function state (``depth_test`` beats the group's own
    when given: the painter's algorithm draws with it off).  Returns the program."""
    prog = frame.programs.get(g.frame_program(frame.world_space))
    if prog is not current:
        GL.glUseProgram(prog.id)
        if prog.frame_set != frame.number:
            _frame_uniforms(prog, frame)
    for feature, _k in g.program.features():
        feature.bind(prog, g, frame)
    st = g.uniform_state()
    frame.state.set(st if depth_test is None else {**st, "depth_test": depth_test})
    return prog


class MainPass(Pass):
    name = "main"

    def run(self, frame: Frame, groups=None) -> None:
        """Draw ``groups`` (the whole render list when None) with the z-buffer."""
        stats, gpu, marks, marking = frame.stats, frame.gpu, frame.marks, frame.marking
        current = None
        for g in frame.render_list.groups if groups is None else groups:
            ib = gpu.instance_buffer(g)
            if not ib.count:  # every instance culled
                continue
            current = bind_group(frame, g, current)
            st = g.uniform_state()
            va = gpu.vao(g.mesh, g.program.layout)
            mb = va.mesh
            GL.glBindVertexArray(va.vao)
            if st["polygon_mode"] == "line" and mb.edge_ebo:
                GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, mb.edge_ebo)
                prim, count = GL.GL_LINES, mb.edge_count
            else:
                GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, mb.ebo)
                prim, count = mb.prim, mb.count
            k = marks.get(id(g), (None, 0))[1] if marking else 0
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


def _frame_uniforms(prog, frame: Frame) -> None:
    GL.glUniformMatrix4fv(prog.loc("u_view"), 1, GL.GL_TRUE, frame.view32)
    GL.glUniformMatrix3fv(prog.loc("u_view_normal"), 1, GL.GL_TRUE, frame.view_n)
    GL.glUniformMatrix4fv(prog.loc("u_viewproj"), 1, GL.GL_TRUE, frame.viewproj32)
    GL.glUniform3f(prog.loc("u_eye_pos"), *frame.eye_pos)
    GL.glUniform3f(prog.loc("u_eye_dir"), *frame.eye_dir)
    GL.glUniform4f(prog.loc("u_view_z"), *frame.view_z)
    prog.frame_set = frame.number
