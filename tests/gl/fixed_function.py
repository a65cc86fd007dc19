"""A reference drawer: the scene replayed through Mesa's real fixed-function pipeline.

It walks the graph as the course's section 2.2.3 does: a Transform pushes the modelview and
multiplies its matrix in, a Material or RenderState pushes the attribute stack, and post-visits
pop.  Lights are set with glLight at the modelview where their node sits (all lights are
enabled for the whole scene, so test scenes keep lights where that is their scope).
GL_NORMALIZE is on, as Frustum always renormalises normals.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL

from renderer.scene import STATE_DEFAULTS, Material, Visitor, traverse

_GL_DEFAULT = Material.opengl_default()


def _apply_state(st: dict) -> None:
    GL.glShadeModel(GL.GL_FLAT if st["shading"] == "flat" else GL.GL_SMOOTH)
    (GL.glEnable if st["lighting"] else GL.glDisable)(GL.GL_LIGHTING)
    (GL.glEnable if st["depth_test"] else GL.glDisable)(GL.GL_DEPTH_TEST)
    if st["cull"] == "none":
        GL.glDisable(GL.GL_CULL_FACE)
    else:
        GL.glEnable(GL.GL_CULL_FACE)
        GL.glCullFace({"back": GL.GL_BACK, "front": GL.GL_FRONT,
                       "front_and_back": GL.GL_FRONT_AND_BACK}[st["cull"]])
    GL.glPolygonMode(GL.GL_FRONT_AND_BACK, {"fill": GL.GL_FILL, "line": GL.GL_LINE,
                                            "point": GL.GL_POINT}[st["polygon_mode"]])
    GL.glLightModelfv(GL.GL_LIGHT_MODEL_AMBIENT, st["global_ambient"])
    GL.glLightModeli(GL.GL_LIGHT_MODEL_LOCAL_VIEWER, int(st["local_viewer"]))
    GL.glLightModeli(GL.GL_LIGHT_MODEL_TWO_SIDE, int(st["two_sided"]))
    if st["color_material"]:
        GL.glColorMaterial(GL.GL_FRONT_AND_BACK, GL.GL_AMBIENT_AND_DIFFUSE)
        GL.glEnable(GL.GL_COLOR_MATERIAL)
    else:
        GL.glDisable(GL.GL_COLOR_MATERIAL)
    if st["fog_mode"] == "off":
        GL.glDisable(GL.GL_FOG)
    else:
        GL.glEnable(GL.GL_FOG)
        modes = {"linear": GL.GL_LINEAR, "exp": GL.GL_EXP, "exp2": GL.GL_EXP2}
        GL.glFogi(GL.GL_FOG_MODE, modes[st["fog_mode"]])
        GL.glFogfv(GL.GL_FOG_COLOR, st["fog_color"])
        GL.glFogf(GL.GL_FOG_DENSITY, st["fog_density"])
        GL.glFogf(GL.GL_FOG_START, st["fog_start"])
        GL.glFogf(GL.GL_FOG_END, st["fog_end"])


def _material(values) -> None:
    a, d, s, e, sh = values
    for pname, v in ((GL.GL_AMBIENT, a), (GL.GL_DIFFUSE, d), (GL.GL_SPECULAR, s), (GL.GL_EMISSION, e)):
        GL.glMaterialfv(GL.GL_FRONT_AND_BACK, pname, v)
    GL.glMaterialf(GL.GL_FRONT_AND_BACK, GL.GL_SHININESS, sh)


def _draw_mesh(mesh, color, line_mode: bool) -> None:
    GL.glColor4f(*color)
    GL.glEnableClientState(GL.GL_VERTEX_ARRAY)
    GL.glVertexPointer(3, GL.GL_FLOAT, 0, mesh.positions)
    if mesh.normals is not None:
        GL.glEnableClientState(GL.GL_NORMAL_ARRAY)
        GL.glNormalPointer(GL.GL_FLOAT, 0, mesh.normals)
    if mesh.colors is not None:
        GL.glEnableClientState(GL.GL_COLOR_ARRAY)
        GL.glColorPointer(4, GL.GL_FLOAT, 0, mesh.colors)
    if line_mode and mesh.edges is not None:
        GL.glDrawElements(GL.GL_LINES, mesh.edges.size, GL.GL_UNSIGNED_INT, mesh.edges)
    else:
        GL.glDrawElements(GL.GL_TRIANGLES, mesh.indices.size, GL.GL_UNSIGNED_INT, mesh.indices)
    for c in (GL.GL_VERTEX_ARRAY, GL.GL_NORMAL_ARRAY, GL.GL_COLOR_ARRAY):
        GL.glDisableClientState(c)


class _Draw(Visitor):
    def __init__(self, state):
        self.state = [state]

    def pre(self, node, path):
        if hasattr(node, "_slot"):
            GL.glPushMatrix()
            GL.glMultMatrixd(np.ascontiguousarray(node.local_matrix.T))
        if node.kind == "material":
            GL.glPushAttrib(GL.GL_LIGHTING_BIT)
            _material(node.values())
        elif node.kind == "render_state":
            GL.glPushAttrib(GL.GL_ALL_ATTRIB_BITS)
            st = {**self.state[-1], **node.overrides()}
            self.state.append(st)
            _apply_state(st)
        elif node.kind == "geometry":
            own = node.material is not None
            if own:
                GL.glPushAttrib(GL.GL_LIGHTING_BIT)
                _material(node.material.values())
            _draw_mesh(node.mesh, node.color, self.state[-1]["polygon_mode"] == "line")
            if own:
                GL.glPopAttrib()
        return True

    def post(self, node, path):
        if node.kind in ("material", "render_state"):
            GL.glPopAttrib()
            if node.kind == "render_state":
                self.state.pop()
        if hasattr(node, "_slot"):
            GL.glPopMatrix()


def draw_fixed_function(scene, view, projection) -> None:
    """Draw ``scene`` with legacy GL into the bound framebuffer (compat context current)."""
    st = {**STATE_DEFAULTS, **scene.settings.overrides()}
    GL.glClearColor(*st["clear_color"])
    GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
    GL.glDepthFunc(GL.GL_LEQUAL)
    GL.glEnable(GL.GL_NORMALIZE)
    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glLoadMatrixd(np.ascontiguousarray(np.asarray(projection, dtype=np.float64).T))
    GL.glMatrixMode(GL.GL_MODELVIEW)
    _apply_state(st)
    _material(_GL_DEFAULT.values())
    for i in range(8):
        GL.glDisable(GL.GL_LIGHT0 + i)
    lights = [n for n in scene.nodes if n.kind == "light" and n.enabled]
    for i, light in enumerate(lights[:8]):
        GL.glLoadMatrixd(np.ascontiguousarray((view @ scene.world_matrix(light)).T))
        li = GL.GL_LIGHT0 + i
        GL.glLightfv(li, GL.GL_POSITION, light.position)
        GL.glLightfv(li, GL.GL_AMBIENT, light.ambient)
        GL.glLightfv(li, GL.GL_DIFFUSE, light.diffuse)
        GL.glLightfv(li, GL.GL_SPECULAR, light.specular)
        GL.glLightfv(li, GL.GL_SPOT_DIRECTION, light.spot_direction)
        GL.glLightf(li, GL.GL_SPOT_EXPONENT, light.spot_exponent)
        GL.glLightf(li, GL.GL_SPOT_CUTOFF, light.spot_cutoff)
        GL.glLightf(li, GL.GL_CONSTANT_ATTENUATION, light.constant_attenuation)
        GL.glLightf(li, GL.GL_LINEAR_ATTENUATION, light.linear_attenuation)
        GL.glLightf(li, GL.GL_QUADRATIC_ATTENUATION, light.quadratic_attenuation)
        GL.glEnable(li)
    GL.glLoadMatrixd(np.ascontiguousarray(np.asarray(view, dtype=np.float64).T))
    traverse(scene.root, _Draw(st), drawn_only=True)
    GL.glFinish()
    assert GL.glGetError() == GL.GL_NO_ERROR
