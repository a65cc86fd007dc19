"""A reference drawer: the scene replayed through Mesa's real fixed-function pipeline.

It walks the graph as the course's section 2.2.3 does: a Transform pushes the modelview and
multiplies its matrix in, a Material or RenderState pushes the attribute stack, and post-visits
pop.  Lights are set with glLight at the modelview where their node sits (all lights are
enabled for the whole scene, so test scenes keep lights where that is their scope).
GL_NORMALIZE is on, as Frustum always renormalises normals.

A Texture node is a state node too, drawn as an OpenGL 2.1 program would (``TextureStack``):
its pre-visit pushes GL_TEXTURE_BIT | GL_ENABLE_BIT | GL_TRANSFORM_BIT, makes a GL texture of
its image, sets the parameters, the environment and texgen (eye planes at the modelview current
there) and loads the texture matrix; its post-visit pops, reloads the outer texture matrix and
deletes the texture.  So the nearest Texture wins, and a geometry's own texture (applied the same
way around its draw, at its own modelview) beats them all.

Blending, the alpha test and the depth mask are OpenGL's own (glBlendFunc, glBlendColor,
glAlphaFunc, glDepthMask), pushed and popped with the rest of a RenderState.  Drawn as the course
and OpenGL's guides say translucent scenes are drawn: first every geometry whose state has
blending off, then those with blending on one at a time, farthest first, each at the eye-space
z of its bounding-box centre taken from GL's own modelview matrix when it is met (a whole
traversal per translucent draw, drawing only that path, so each gets its state from the
push/pop walk as any draw does).  ``sort_transparent=False`` draws everything in tree order.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL

from renderer.imaging import mipmap_chain
from renderer.scene import STATE_DEFAULTS, Material, Visitor, traverse

_GL_DEFAULT = Material.opengl_default()


_FACTORS = {
    "zero": GL.GL_ZERO, "one": GL.GL_ONE, "src_color": GL.GL_SRC_COLOR,
    "one_minus_src_color": GL.GL_ONE_MINUS_SRC_COLOR, "dst_color": GL.GL_DST_COLOR,
    "one_minus_dst_color": GL.GL_ONE_MINUS_DST_COLOR, "src_alpha": GL.GL_SRC_ALPHA,
    "one_minus_src_alpha": GL.GL_ONE_MINUS_SRC_ALPHA, "dst_alpha": GL.GL_DST_ALPHA,
    "one_minus_dst_alpha": GL.GL_ONE_MINUS_DST_ALPHA, "constant_color": GL.GL_CONSTANT_COLOR,
    "one_minus_constant_color": GL.GL_ONE_MINUS_CONSTANT_COLOR,
    "constant_alpha": GL.GL_CONSTANT_ALPHA, "one_minus_constant_alpha": GL.GL_ONE_MINUS_CONSTANT_ALPHA,
    "src_alpha_saturate": GL.GL_SRC_ALPHA_SATURATE,
}
_ALPHA_FUNC = {"never": GL.GL_NEVER, "less": GL.GL_LESS, "equal": GL.GL_EQUAL,
               "lequal": GL.GL_LEQUAL, "greater": GL.GL_GREATER, "notequal": GL.GL_NOTEQUAL,
               "gequal": GL.GL_GEQUAL, "always": GL.GL_ALWAYS}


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
    (GL.glEnable if st["blend"] else GL.glDisable)(GL.GL_BLEND)
    GL.glBlendFunc(_FACTORS[st["blend_src"]], _FACTORS[st["blend_dst"]])
    GL.glBlendColor(*st["blend_color"])
    if st["alpha_test"] == "always":
        GL.glDisable(GL.GL_ALPHA_TEST)
    else:
        GL.glEnable(GL.GL_ALPHA_TEST)
        GL.glAlphaFunc(_ALPHA_FUNC[st["alpha_test"]], st["alpha_ref"])
    GL.glDepthMask(GL.GL_TRUE if st["depth_write"] else GL.GL_FALSE)


_FACE = {"front_and_back": GL.GL_FRONT_AND_BACK, "front": GL.GL_FRONT, "back": GL.GL_BACK}


def _material(values, face: str = "front_and_back") -> None:
    a, d, s, e, sh = values
    f = _FACE[face]
    for pname, v in ((GL.GL_AMBIENT, a), (GL.GL_DIFFUSE, d), (GL.GL_SPECULAR, s), (GL.GL_EMISSION, e)):
        GL.glMaterialfv(f, pname, v)
    GL.glMaterialf(f, GL.GL_SHININESS, sh)


def _faces(pair, node) -> tuple:
    """The (front, back) material values after Material ``node`` (glMaterial(node.face))."""
    front, back = pair
    v = node.values()
    return (v if node.face != "back" else front, v if node.face != "front" else back)


def _draw_mesh(mesh, color, line_mode: bool) -> None:
    GL.glColor4f(*color)
    if mesh.uvs is not None:
        GL.glEnableClientState(GL.GL_TEXTURE_COORD_ARRAY)
        GL.glTexCoordPointer(2, GL.GL_FLOAT, 0, mesh.uvs)
    else:
        GL.glTexCoord4f(0.0, 0.0, 0.0, 1.0)  # the initial current texture coordinate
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
    for c in (GL.GL_VERTEX_ARRAY, GL.GL_NORMAL_ARRAY, GL.GL_COLOR_ARRAY, GL.GL_TEXTURE_COORD_ARRAY):
        GL.glDisableClientState(c)


_POLYGON_MODE = {"fill": GL.GL_FILL, "line": GL.GL_LINE, "point": GL.GL_POINT}


def _draw_shape(node, st) -> None:
    """A ``Shape`` as OpenGL draws it: glPointSize, glLineWidth, glPolygonMode(GL_FRONT) and
    (GL_BACK) separately, then glBegin(mode) with glColor, glNormal, glTexCoord, glVertex."""
    own = node.draw_state()
    GL.glPushAttrib(GL.GL_POLYGON_BIT | GL.GL_POINT_BIT | GL.GL_LINE_BIT | GL.GL_CURRENT_BIT)
    GL.glPointSize(own.get("point_size", st["point_size"]))
    GL.glLineWidth(own.get("line_width", st["line_width"]))
    GL.glPolygonMode(GL.GL_FRONT, _POLYGON_MODE[own.get("polygon_front", st["polygon_mode"])])
    GL.glPolygonMode(GL.GL_BACK, _POLYGON_MODE[own.get("polygon_back", st["polygon_mode"])])
    GL.glBegin(getattr(GL, "GL_" + node.draw_mode.upper()))
    for v in node.vertices:
        GL.glColor4f(*v[3:7])
        GL.glNormal3f(*v[7:10])
        GL.glTexCoord2f(*v[10:12])
        GL.glVertex3f(*v[0:3])
    GL.glEnd()
    GL.glPopAttrib()


# --- textures -----------------------------------------------------------------------------------
_WRAP = {"repeat": GL.GL_REPEAT, "clamp": GL.GL_CLAMP, "clamp_to_edge": GL.GL_CLAMP_TO_EDGE,
         "clamp_to_border": GL.GL_CLAMP_TO_BORDER, "mirrored_repeat": GL.GL_MIRRORED_REPEAT}
_FILTER = {"nearest": GL.GL_NEAREST, "linear": GL.GL_LINEAR,
           "nearest_mipmap_nearest": GL.GL_NEAREST_MIPMAP_NEAREST,
           "linear_mipmap_nearest": GL.GL_LINEAR_MIPMAP_NEAREST,
           "nearest_mipmap_linear": GL.GL_NEAREST_MIPMAP_LINEAR,
           "linear_mipmap_linear": GL.GL_LINEAR_MIPMAP_LINEAR}
_ENV = {"modulate": GL.GL_MODULATE, "decal": GL.GL_DECAL, "blend": GL.GL_BLEND,
        "replace": GL.GL_REPLACE, "add": GL.GL_ADD, "combine": GL.GL_COMBINE}
_COMBINE = {"replace": GL.GL_REPLACE, "modulate": GL.GL_MODULATE, "add": GL.GL_ADD,
            "add_signed": GL.GL_ADD_SIGNED, "interpolate": GL.GL_INTERPOLATE,
            "subtract": GL.GL_SUBTRACT, "dot3_rgb": GL.GL_DOT3_RGB, "dot3_rgba": GL.GL_DOT3_RGBA}
_SOURCE = {"texture": GL.GL_TEXTURE, "constant": GL.GL_CONSTANT,
           "primary_color": GL.GL_PRIMARY_COLOR, "previous": GL.GL_PREVIOUS}
_OPERAND = {"src_color": GL.GL_SRC_COLOR, "one_minus_src_color": GL.GL_ONE_MINUS_SRC_COLOR,
            "src_alpha": GL.GL_SRC_ALPHA, "one_minus_src_alpha": GL.GL_ONE_MINUS_SRC_ALPHA}
_SRC_RGB = (GL.GL_SRC0_RGB, GL.GL_SRC1_RGB, GL.GL_SRC2_RGB)
_SRC_ALPHA = (GL.GL_SRC0_ALPHA, GL.GL_SRC1_ALPHA, GL.GL_SRC2_ALPHA)
_OPERAND_RGB = (GL.GL_OPERAND0_RGB, GL.GL_OPERAND1_RGB, GL.GL_OPERAND2_RGB)
_OPERAND_ALPHA = (GL.GL_OPERAND0_ALPHA, GL.GL_OPERAND1_ALPHA, GL.GL_OPERAND2_ALPHA)
_TEXGEN = {"object_linear": GL.GL_OBJECT_LINEAR, "eye_linear": GL.GL_EYE_LINEAR,
           "sphere_map": GL.GL_SPHERE_MAP}
_COORDS = (("s", GL.GL_S, GL.GL_TEXTURE_GEN_S), ("t", GL.GL_T, GL.GL_TEXTURE_GEN_T),
           ("r", GL.GL_R, GL.GL_TEXTURE_GEN_R), ("q", GL.GL_Q, GL.GL_TEXTURE_GEN_Q))
_MAX_ANISOTROPY_EXT = 0x84FE  # GL_TEXTURE_MAX_ANISOTROPY_EXT
_MAX_TEXTURE_MAX_ANISOTROPY_EXT = 0x84FF
_TEXTURE_BITS = GL.GL_TEXTURE_BIT | GL.GL_ENABLE_BIT | GL.GL_TRANSFORM_BIT


def _max_anisotropy() -> float | None:
    """The context's largest anisotropy, or None without GL_EXT_texture_filter_anisotropic."""
    exts = (GL.glGetString(GL.GL_EXTENSIONS) or b"").split()
    if b"GL_EXT_texture_filter_anisotropic" not in exts:
        return None
    return float(GL.glGetFloatv(_MAX_TEXTURE_MAX_ANISOTROPY_EXT))


def _upload(texture) -> int:
    """A new GL texture object holding ``texture``'s image (and its mipmaps), bound, with the
    texture's parameters set."""
    px = np.ascontiguousarray(texture.resolve().pixels, dtype=np.uint8)
    fmt = GL.GL_RGBA if px.shape[2] == 4 else GL.GL_RGB
    mipmapped = texture.min_filter not in ("nearest", "linear")
    # as the renderer makes them: GLU's sizes and rounding, without GLU's blank-row bug
    levels = mipmap_chain(px, texture.mipmap_filter, exact=False) if mipmapped else [px]
    name = int(GL.glGenTextures(1))
    GL.glBindTexture(GL.GL_TEXTURE_2D, name)
    GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
    for level, a in enumerate(levels):
        a = np.ascontiguousarray(a, dtype=np.uint8)
        GL.glTexImage2D(GL.GL_TEXTURE_2D, level, fmt, a.shape[1], a.shape[0], 0, fmt,
                        GL.GL_UNSIGNED_BYTE, a)
    GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 4)
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAX_LEVEL, len(levels) - 1)
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_S, _WRAP[texture.wrap_s])
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_T, _WRAP[texture.wrap_t])
    GL.glTexParameterfv(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_BORDER_COLOR, texture.border_color)
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAG_FILTER, _FILTER[texture.mag_filter])
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, _FILTER[texture.min_filter])
    most = _max_anisotropy()
    if most is not None:
        GL.glTexParameterf(GL.GL_TEXTURE_2D, _MAX_ANISOTROPY_EXT, min(texture.anisotropy, most))
    return name


def _environment(texture) -> None:
    env = GL.GL_TEXTURE_ENV
    GL.glTexEnvi(env, GL.GL_TEXTURE_ENV_MODE, _ENV[texture.env_mode])
    GL.glTexEnvfv(env, GL.GL_TEXTURE_ENV_COLOR, texture.env_color)
    GL.glTexEnvi(env, GL.GL_COMBINE_RGB, _COMBINE[texture.combine_rgb])
    GL.glTexEnvi(env, GL.GL_COMBINE_ALPHA, _COMBINE[texture.combine_alpha])
    for i in range(3):
        GL.glTexEnvi(env, _SRC_RGB[i], _SOURCE[texture.rgb_sources[i]])
        GL.glTexEnvi(env, _SRC_ALPHA[i], _SOURCE[texture.alpha_sources[i]])
        GL.glTexEnvi(env, _OPERAND_RGB[i], _OPERAND[texture.rgb_operands[i]])
        GL.glTexEnvi(env, _OPERAND_ALPHA[i], _OPERAND[texture.alpha_operands[i]])
    GL.glTexEnvf(env, GL.GL_RGB_SCALE, texture.rgb_scale)
    GL.glTexEnvf(env, GL.GL_ALPHA_SCALE, texture.alpha_scale)


def _texgen(texture) -> None:
    """glTexGen for s, t, r, q; the eye planes are taken at the current modelview, as GL does."""
    for c, coord, enable in _COORDS:
        mode = getattr(texture, "texgen_" + c)
        if mode == "off":
            GL.glDisable(enable)
            continue
        GL.glTexGeni(coord, GL.GL_TEXTURE_GEN_MODE, _TEXGEN[mode])
        if mode != "sphere_map":
            GL.glTexGenfv(coord, GL.GL_OBJECT_PLANE, getattr(texture, "object_plane_" + c))
            GL.glTexGenfv(coord, GL.GL_EYE_PLANE, getattr(texture, "eye_plane_" + c))
        GL.glEnable(enable)


def _load_texture_matrix(m) -> None:
    GL.glMatrixMode(GL.GL_TEXTURE)
    GL.glLoadMatrixd(np.ascontiguousarray(np.asarray(m, dtype=np.float64).T))
    GL.glMatrixMode(GL.GL_MODELVIEW)


class TextureStack:
    """The Texture nodes in scope, applied to GL as they are entered and undone as they are left.

    ``push`` saves GL_TEXTURE_BIT | GL_ENABLE_BIT | GL_TRANSFORM_BIT and applies the texture at
    the current modelview; ``pop`` restores them (which rebinds the outer texture), reloads the
    outer texture matrix (the matrix is in no attribute group) and deletes the GL texture.
    """

    def __init__(self):
        self._entries: list[tuple[int | None, np.ndarray]] = []

    @property
    def depth(self) -> int:
        return len(self._entries)

    def push(self, texture) -> None:
        GL.glPushAttrib(_TEXTURE_BITS)
        name = None
        if texture.enabled:
            name = _upload(texture)
            _environment(texture)
            _texgen(texture)
            GL.glEnable(GL.GL_TEXTURE_2D)
            matrix = np.array(texture.texture_matrix, dtype=np.float64)
        else:
            GL.glDisable(GL.GL_TEXTURE_2D)
            matrix = self._entries[-1][1] if self._entries else np.eye(4)
        _load_texture_matrix(matrix)
        self._entries.append((name, matrix))

    def pop(self) -> None:
        name, _ = self._entries.pop()
        GL.glPopAttrib()
        _load_texture_matrix(self._entries[-1][1] if self._entries else np.eye(4))
        if name is not None:
            GL.glDeleteTextures([name])


class _Draw(Visitor):
    """One traversal: ``only`` None draws the geometry with blending off and lists the rest in
    ``transparent`` as (eye z of the box centre, path ids); a path's ids draw that one only."""

    def __init__(self, state, only=None):
        self.state = [state]
        self.materials = [(_GL_DEFAULT.values(), _GL_DEFAULT.values())]  # (front, back)
        self.textures = TextureStack()
        self.only = only
        self.transparent: list[tuple[float, tuple]] = []

    def _wanted(self, node, path) -> bool:
        if self.only is not None:
            return tuple(n.id for n in path) == self.only
        if self.state[-1]["blend"] and self.only is None and self.collect:
            mv = np.asarray(GL.glGetDoublev(GL.GL_MODELVIEW_MATRIX), dtype=np.float64).T
            eye = mv @ np.append(np.asarray(node.mesh.aabb).mean(axis=0), 1.0)
            self.transparent.append((eye[2] / eye[3], tuple(n.id for n in path)))
            return False
        return True

    collect = True  # False: draw in tree order, translucent or not

    def pre(self, node, path):
        if hasattr(node, "_slot"):
            GL.glPushMatrix()
            GL.glMultMatrixd(np.ascontiguousarray(node.local_matrix.T))
        if node.kind == "material":
            GL.glPushAttrib(GL.GL_LIGHTING_BIT)
            _material(node.values(), node.face)
            self.materials.append(_faces(self.materials[-1], node))
        elif node.kind == "render_state":
            GL.glPushAttrib(GL.GL_ALL_ATTRIB_BITS)
            st = {**self.state[-1], **node.overrides()}
            self.state.append(st)
            _apply_state(st)
        elif node.kind == "texture":
            self.textures.push(node)
        elif node.kind == "geometry":
            if not self._wanted(node, path):
                return True
            own = node.material is not None
            GL.glPushAttrib(GL.GL_LIGHTING_BIT)
            # the material in scope, set again: Mesa's glPopAttrib(GL_LIGHTING_BIT) restores
            # the material it saved but not what the next draw reads (a sibling's material
            # leaks to a geometry after it, seen with a blended material then a texture)
            front, back = _faces(self.materials[-1], node.material) if own else self.materials[-1]
            _material(front, "front")
            _material(back, "back")
            if node.texture is not None:
                self.textures.push(node.texture)
            if hasattr(node, "draw_mode"):  # a Shape: its glBegin(mode) block as written
                _draw_shape(node, self.state[-1])
            else:
                _draw_mesh(node.mesh, node.color, self.state[-1]["polygon_mode"] == "line")
            if node.texture is not None:
                self.textures.pop()
            GL.glPopAttrib()
        return True

    def post(self, node, path):
        if node.kind == "texture":
            self.textures.pop()
        elif node.kind in ("material", "render_state"):
            GL.glPopAttrib()
            if node.kind == "render_state":
                self.state.pop()
            else:
                self.materials.pop()
        if hasattr(node, "_slot"):
            GL.glPopMatrix()


def _reset() -> None:
    """Undo what an earlier draw that raised half-way left on the session's context: pushed
    attributes and matrices, a texture bound or enabled, a texture matrix."""
    for _ in range(int(GL.glGetIntegerv(GL.GL_ATTRIB_STACK_DEPTH))):
        GL.glPopAttrib()
    for mode, depth in ((GL.GL_MODELVIEW, GL.GL_MODELVIEW_STACK_DEPTH),
                        (GL.GL_TEXTURE, GL.GL_TEXTURE_STACK_DEPTH)):
        GL.glMatrixMode(mode)
        for _ in range(int(GL.glGetIntegerv(depth)) - 1):
            GL.glPopMatrix()
        GL.glLoadIdentity()
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
    for cap in (GL.GL_TEXTURE_2D, *(enable for _, _, enable in _COORDS)):
        GL.glDisable(cap)


def draw_fixed_function(scene, view, projection, sort_transparent: bool = True) -> None:
    """Draw ``scene`` with legacy GL into the bound framebuffer (compat context current):
    opaque geometry first, then the translucent (blending on) farthest first, or with
    ``sort_transparent=False`` everything in tree order."""
    _reset()
    st = {**STATE_DEFAULTS, **scene.settings.overrides()}
    GL.glDepthMask(GL.GL_TRUE)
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
    drawer = _Draw(st)
    drawer.collect = sort_transparent
    traverse(scene.root, drawer, drawn_only=True)
    assert drawer.textures.depth == 0
    for _z, ids in sorted(drawer.transparent, key=lambda t: t[0]):  # stable: ties in tree order
        GL.glLoadMatrixd(np.ascontiguousarray(np.asarray(view, dtype=np.float64).T))
        _apply_state(st)
        one = _Draw(st, only=ids)
        traverse(scene.root, one, drawn_only=True)
        assert one.textures.depth == 0
    GL.glFinish()
    assert GL.glGetError() == GL.GL_NO_ERROR
