"""The practical limit: a bare PyOpenGL 3.3 core program drawing a benchmark scene.

S1 and S3 are one ``glDrawElementsInstanced`` with a per-instance mat4 and colour (S3 adds one
``glBufferSubData`` a frame); S2 is one ``glDrawElements``.  Back faces are culled, and the
fragment shader does one Blinn-Phong light per pixel, the same work Frustum's Phong shading does.
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL

VS = """#version 330 core
layout(location=0) in vec3 a_pos;
layout(location=1) in vec3 a_nrm;
layout(location=2) in vec4 a_col;
layout(location=3) in mat4 a_model;
uniform mat4 u_viewproj;
out vec3 v_nrm; out vec3 v_wpos; out vec4 v_col;
void main() {
    vec4 wp = a_model * vec4(a_pos, 1.0);
    v_wpos = wp.xyz; v_nrm = mat3(a_model) * a_nrm; v_col = a_col;
    gl_Position = u_viewproj * wp;
}
"""
FS = """#version 330 core
in vec3 v_nrm; in vec3 v_wpos; in vec4 v_col;
uniform vec3 u_light_dir; uniform vec3 u_eye;
out vec4 frag;
void main() {
    vec3 n = normalize(v_nrm); vec3 l = normalize(u_light_dir);
    vec3 h = normalize(l + normalize(u_eye - v_wpos));
    float diff = max(dot(n, l), 0.0);
    float spec = diff > 0.0 ? pow(max(dot(n, h), 0.0), 32.0) : 0.0;
    frag = vec4(v_col.rgb * (0.15 + 0.85 * diff) + vec3(0.25 * spec), v_col.a);
}
"""


def _program():
    prog = GL.glCreateProgram()
    for kind, src in ((GL.GL_VERTEX_SHADER, VS), (GL.GL_FRAGMENT_SHADER, FS)):
        sh = GL.glCreateShader(kind)
        GL.glShaderSource(sh, src)
        GL.glCompileShader(sh)
        GL.glAttachShader(prog, sh)
    GL.glLinkProgram(prog)
    return prog


class BareDraw:
    def __init__(self, scene, light_dir):
        from renderer.geometry import build

        self.scene = scene
        self.prog = _program()
        self.vao = GL.glGenVertexArrays(1)
        GL.glBindVertexArray(self.vao)
        if scene.key == "S2":
            pos, nrm, idx = scene.vertices, scene.normals, scene.faces
            inst = np.eye(4, dtype=np.float32).reshape(1, 16)
            cols = np.array([[0.8, 0.55, 0.3, 1.0]], dtype=np.float32)
        else:
            cube = build("cube")
            pos, nrm, idx = cube.positions, cube.normals, cube.indices
            inst = scene.matrices_at(0).transpose(0, 2, 1).reshape(-1, 16).astype(np.float32)
            cols = scene.colors.astype(np.float32)
        for loc, arr in ((0, pos), (1, nrm)):
            b = GL.glGenBuffers(1)
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, b)
            GL.glBufferData(GL.GL_ARRAY_BUFFER, arr.nbytes, np.ascontiguousarray(arr), GL.GL_STATIC_DRAW)
            GL.glEnableVertexAttribArray(loc)
            GL.glVertexAttribPointer(loc, 3, GL.GL_FLOAT, GL.GL_FALSE, 0, None)
        self.count = int(idx.size)
        ebo = GL.glGenBuffers(1)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, ebo)
        GL.glBufferData(GL.GL_ELEMENT_ARRAY_BUFFER, idx.nbytes, np.ascontiguousarray(idx), GL.GL_STATIC_DRAW)
        cb = GL.glGenBuffers(1)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, cb)
        GL.glBufferData(GL.GL_ARRAY_BUFFER, cols.nbytes, cols, GL.GL_STATIC_DRAW)
        GL.glEnableVertexAttribArray(2)
        GL.glVertexAttribPointer(2, 4, GL.GL_FLOAT, GL.GL_FALSE, 0, None)
        GL.glVertexAttribDivisor(2, 1)
        self.ibo = GL.glGenBuffers(1)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.ibo)
        GL.glBufferData(GL.GL_ARRAY_BUFFER, inst.nbytes, inst, GL.GL_DYNAMIC_DRAW)
        for c in range(4):
            GL.glEnableVertexAttribArray(3 + c)
            GL.glVertexAttribPointer(3 + c, 4, GL.GL_FLOAT, GL.GL_FALSE, 64, ctypes.c_void_p(16 * c))
            GL.glVertexAttribDivisor(3 + c, 1)
        self.instances = len(inst)
        GL.glBindVertexArray(0)
        self.light_dir = light_dir

    def update(self, frame):
        m = self.scene.matrices_at(frame).transpose(0, 2, 1).reshape(-1, 16).astype(np.float32)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.ibo)
        GL.glBufferSubData(GL.GL_ARRAY_BUFFER, 0, m.nbytes, m)

    def draw(self, view, proj, eye):
        GL.glClearColor(0.1, 0.1, 0.12, 1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glEnable(GL.GL_CULL_FACE)
        GL.glUseProgram(self.prog)
        vp = (proj @ view).astype(np.float32)
        GL.glUniformMatrix4fv(GL.glGetUniformLocation(self.prog, "u_viewproj"), 1, GL.GL_TRUE, vp)
        GL.glUniform3f(GL.glGetUniformLocation(self.prog, "u_light_dir"), *self.light_dir)
        GL.glUniform3f(GL.glGetUniformLocation(self.prog, "u_eye"), *eye)
        GL.glBindVertexArray(self.vao)
        GL.glDrawElementsInstanced(GL.GL_TRIANGLES, self.count, GL.GL_UNSIGNED_INT, None, self.instances)
        GL.glBindVertexArray(0)
        GL.glDisable(GL.GL_CULL_FACE)
