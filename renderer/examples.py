"""The course's example programs, rebuilt as Frustum scenes with the course's parameters.

Each builder returns a ``Scene`` whose active camera reproduces the example's projection and
``gluLookAt``; where the course animates an angle ``theta`` (1a, the colour cube, 1j) a ``Spin``
node turns it from ``THETA`` at ``RATE`` degrees a second; other examples fix it at ``THETA``.
``EXAMPLES`` maps a short key to an ``Example``: it unpacks as ``(title, builder)`` and has the
course ``section`` and ``figure`` it comes from (``where``); ``build_example("6")`` makes one.  The
texture-mapping examples of section 3.2 (Example 7, figures 3.2 to 3.5) are built in
``renderer.examples_texture``; 1b, 1e/1f (animated by ``Scene.update``), 1g, figure 1.9b's open
sphere, the appendix's colour cube and Example 4's graph in ``renderer.examples_course``.
"""

from __future__ import annotations

import math

from . import examples_blend as bl
from . import examples_course as course
from . import examples_hsr as hsr
from . import examples_shapes as shp
from . import examples_texture as tx
from . import math as fm
from .example_parts import _camera, _identity_camera, _scene
from .examples_csg import example_csg
from .scene import Geometry, Group, Light, RenderState, Scene, Spin, Transform

__all__ = ["EXAMPLES", "Example", "build_example", "THETA"]

THETA = 30.0  # the course's animated rotation angle at time 0 (and where static examples fix it)
RATE = 60.0  # degrees per second: the course's theta += 1 a frame, at 60 frames a second
GREEN, BLUE, RED = (0.0, 1.0, 0.0, 1.0), (0.0, 0.0, 1.0, 1.0), (1.0, 0.0, 0.0, 1.0)


def example_1a() -> Scene:
    """Example 1a: the RGB triangle, rotated theta about (1, 1, 0), smooth colours."""
    root = Group("Root")
    s = _scene(root, clear=(0.0, 0.0, 0.0, 0.5), lighting=False)
    _identity_camera(root, s)
    t = root.add_child(Spin("glRotatef(theta, 1, 1, 0)", axis=(1, 1, 0), rate=RATE, phase=THETA))
    t.add_child(Geometry("rgb_triangle", "RGB triangle"))
    return s


def _wire_sphere_scene(camera_kw, extra=None, name="Sphere") -> Scene:
    root = Group("Root")
    s = _scene(root, lighting=False, polygon_mode="line")
    _camera(root, s, **camera_kw)
    parent = root
    if extra is not None:
        parent = root.add_child(extra)
    parent.add_child(Geometry("course_sphere", name, params={"radius": 0.75, "step": 10.0},
                              color=(1.0, 0.0, 0.0, 1.0)))
    return s


def example_1c() -> Scene:
    """Example 1c: drawGLSphere(0.75, 10) by quad strips and fans, in wireframe."""
    root = Group("Root")
    s = _scene(root, lighting=False, polygon_mode="line")
    _identity_camera(root, s)
    t = root.add_child(Transform(fm.rotate(THETA, 1, 1, 0), name="glRotatef(theta, 1, 1, 0)"))
    t.add_child(Geometry("course_sphere", "drawGLSphere(0.75, 10)",
                         params={"radius": 0.75, "step": 10.0}, color=(1.0, 0.0, 0.0, 1.0)))
    return s


def example_1d_ortho() -> Scene:
    """Example 1d (figure 1.16a): glOrtho(-1, 2, -1.5, 1.5, -1, 1)."""
    return _wire_sphere_scene(dict(projection="orthographic", left=-1, right=2, bottom=-1.5, top=1.5,
                                   near=-1, far=1, eye=(0, 0, 0), center=(0, 0, -1)))


def example_1d_translate() -> Scene:
    """Example 1d (figure 1.16b) as the course writes it: glOrtho(-1, 2, -1.5, 1.5, -1, 1) then
    glTranslatef(0.5, 0.5, 0), both on the projection stack, so GL_PROJECTION_MATRIX = Ortho T
    (the camera's extra projection call); the modelview stays the identity."""
    return _wire_sphere_scene(dict(projection="orthographic", left=-1, right=2, bottom=-1.5, top=1.5,
                                   near=-1, far=1, eye=(0, 0, 0), center=(0, 0, -1),
                                   extra_projection="glTranslatef(0.5, 0.5, 0)"))


def example_1d_perspective() -> Scene:
    """Example 1d: gluPerspective(60, 1, 2, 10) with gluLookAt(0, 0, 5, 0, 0, 0, 0, 1, 0)."""
    return _wire_sphere_scene(dict(fovy=60, near=2, far=10, eye=(0, 0, 5)))


def example_1d_narrow() -> Scene:
    """Example 1d (figure 1.16c): gluPerspective(50, 1, 3, 7) instead."""
    return _wire_sphere_scene(dict(fovy=50, near=3, far=7, eye=(0, 0, 5)))


def _three_spheres(lit: bool) -> Scene:
    root = Group("Root")
    s = _scene(root, lighting=lit, polygon_mode="fill" if lit else "line",
               global_ambient=(0.1, 0.1, 0.1, 1.0))
    _camera(root, s, fovy=60, near=1, far=20, eye=(0, 0, 3))
    if lit:
        root.add_child(Light("GL_LIGHT0", position=(-1.0, 1.0, 2.0, 1.0), ambient=(0, 0, 0, 1)))
    spin = root.add_child(Transform(fm.rotate(THETA, 1, 1, 0), name="glRotatef(theta, 1, 1, 0)"))
    for label, x, col in (("green (middle)", 0.0, GREEN), ("blue (right)", 1.0, BLUE),
                          ("red (left)", -1.0, RED)):
        t = spin.add_child(Transform(translation=(x, 0, 0), name=f"glTranslatef({x:g}, 0, 0)"))
        g = t.add_child(Geometry("course_sphere", f"Sphere {label}",
                                 params={"radius": 0.4, "step": 10.0}, color=col))
        if lit:
            m = g.get_material()
            m.ambient, m.diffuse = (0.2 * col[0], 0.2 * col[1], 0.2 * col[2], 1), col
            m.specular, m.shininess = (1, 1, 1, 1), 50.0
    return s


def example_1e() -> Scene:
    """Example 1e: one display-listed sphere drawn three times (green, blue, red) without
    push/pop, theta advancing per redisplay (``renderer.examples_course``); 1f is beside it."""
    return course.example_1e()


def example_1j() -> Scene:
    """Example 1j: the three spheres lit by a point light at (-1, 1, 2) and ambient light 0.1,
    turning about (1, 1, 0) into the light's beam (figure 1.37)."""
    s = _three_spheres(lit=True)
    return _spinning(s, "glRotatef(theta, 1, 1, 0)", axis=(1, 1, 0))


def _spinning(s: Scene, name: str, axis) -> Scene:
    """``s`` with its Transform ``name`` (``glRotatef(THETA, ...)``) replaced by a Spin that
    starts there and turns ``RATE`` degrees a second, over the same children."""
    t = next((n for n in s.nodes if n.name == name and isinstance(n, Transform)), None)
    if t is None:  # (nothing of that name: the scene stays still; tests say so)
        return s
    parent = t.parents[0]
    index = parent.remove_child(t)
    spin = Spin(name, axis=axis, rate=RATE, phase=THETA)
    for c in t.children:
        t.remove_child(c)
        spin.add_child(c)
    parent.add_child(spin, index)
    return s


def example_1k() -> Scene:
    """Example 1k: the Red Book icosahedron with one normal per face, lit."""
    root = Group("Root")
    s = _scene(root, shading="flat")
    _camera(root, s, fovy=60, near=1, far=20, eye=(0, 0, 3))
    root.add_child(Light("GL_LIGHT0", position=(-1.0, 1.0, 2.0, 1.0)))
    t = root.add_child(Transform(fm.rotate(THETA, 1, 1, 0), name="glRotatef(theta, 1, 1, 0)"))
    ico = t.add_child(Geometry("icosahedron", "Icosahedron"))
    ico.get_material().diffuse = (0.8, 0.6, 0.2, 1.0)
    ico.material.specular, ico.material.shininess = (0.5, 0.5, 0.5, 1.0), 20.0
    return s


def example_color_cube() -> Scene:
    """The colour-cube exercise: a rotating RGB colour solid, colours blended across faces."""
    root = Group("Root")
    s = _scene(root, lighting=False, cull="back")
    _camera(root, s, fovy=45, near=1, far=20, eye=(0, 0, 4))
    # rotation (THETA, 1.5 THETA, 0) at time 0, both angles turning: R_y(1.5 theta) R_x(theta)
    t = root.add_child(Spin("spin about y", axis=(0, 1, 0), rate=1.5 * RATE, phase=1.5 * THETA))
    t = t.add_child(Spin("spin about x", axis=(1, 0, 0), rate=RATE, phase=THETA))
    t.add_child(Geometry("color_cube", "Colour cube", params={"size": 1.4}))
    return s


P = (1.5, 2.5, 3.5)


def example_3b() -> Scene:
    """Example 3b: rotate 45 degrees about y at the fixed point P = (1.5, 2.5, 3.5), C = T(P) R T(-P).

    OpenGL's matrix has translation (-2.0355, 0, 2.0858); the course prints (-2.74, 0, -7.21),
    which no order of the listing's factors gives, and its listing calls glRotatef(0, 45, 0, 1)
    (angle and axis swapped: as written, the identity).  F1 on the C node says so in a note
    (``renderer.ctm.course_note``)."""
    root = Group("Root")
    s = _scene(root, lighting=False, cull="back")
    _camera(root, s, fovy=45, near=1, far=50, eye=(1.5, 6.0, 12.0), center=P)
    ghost = root.add_child(Transform(translation=P, name="unrotated, at P"))
    ghost.add_child(RenderState("wireframe", polygon_mode="line")).add_child(
        Geometry("cube", "unrotated cube", params={"size": 2.0}, color=(0.6, 0.6, 0.6, 1.0)))
    c = fm.translate(*P) @ fm.rotate(45, 0, 1, 0) @ fm.translate(-P[0], -P[1], -P[2])
    t = root.add_child(Transform(c, name="C = T(P) R(45, y) T(-P): translation (-2.0355, 0, 2.0858)"))
    t.add_child(Transform(translation=P, name="cube at P")).add_child(
        Geometry("color_cube", "rotated cube", params={"size": 2.0}))
    return s


def example_3c() -> Scene:
    """Example 3c: the same rotation by the call sequence (three nested transforms) and by the
    explicit matrix C = T^-1 R T of isRawMatrixMode; the two cubes coincide."""
    root = Group("Root")
    s = _scene(root, lighting=False)
    _camera(root, s, fovy=45, near=1, far=50, eye=(1.5, 6.0, 12.0), center=P)
    calls = root.add_child(Group("glTranslatef / glRotatef / glTranslatef"))
    t1 = calls.add_child(Transform(translation=P, name="glTranslatef(1.5, 2.5, 3.5)"))
    t2 = t1.add_child(Transform(rotation=(0, 45, 0), name="glRotatef(45, 0, 1, 0)"))
    t3 = t2.add_child(Transform(translation=(-P[0], -P[1], -P[2]), name="glTranslatef(-1.5, -2.5, -3.5)"))
    cube = Geometry("color_cube", "cube at P", params={"size": 2.0})
    t3.add_child(Transform(translation=P, name="at P")).add_child(cube)
    raw = root.add_child(Group("isRawMatrixMode"))
    th = math.radians(45.0)
    c = fm.translate(*P) @ fm.rotate_y(math.degrees(th)) @ fm.translate(-P[0], -P[1], -P[2])
    rt = raw.add_child(Transform(c, name="glMultMatrixf(C)"))
    rt.add_child(RenderState("outline", polygon_mode="line")).add_child(
        Transform(translation=P, name="at P")).add_child(
        Geometry("cube", "outline", params={"size": 2.02}, color=(1, 1, 1, 1)))
    return s


def course_primitive_sphere(size: float, divisions: int, name: str, **kw) -> Geometry:
    """``Primitive(SPHERE, size, divisions)`` drawn by the course's ``Primitive::drawSphere``:
    ``step = 360 / divisions`` degrees, ``radius = size / 2``, quad strips from -80 to +80
    degrees closed by two fans (``drawGLSphere``'s loops), not GLUT's slices and stacks."""
    return Geometry("course_sphere", name, params={"radius": size / 2, "step": 360.0 / divisions}, **kw)


def _example_5_6(version: str) -> Scene:
    """``Primitive(SPHERE, size, divisions)``: size is the diameter (like glutSolidCube's edge), so
    the small sphere nested at (0, 1.25, 0) sits on top of the left sphere, as the course shows."""
    root = Group("Root")
    lit = version != "5"
    s = _scene(root, clear=(1.0, 1.0, 1.0, 1.0), lighting=lit, polygon_mode="line" if not lit else "fill")
    _camera(root, s, fovy=60, near=0.1, far=100, eye=(0, 0, 10))
    root.add_child(Group("Dummy A"))
    root.add_child(Group("Dummy B"))
    if lit:
        root.add_child(Light("Light"), 1)
    p = root.add_child(course_primitive_sphere(1.0, 36, "Primitive(SPHERE, 1.0, 36)", color=GREEN))
    t1 = root.add_child(Transform(translation=(2, 0, 0), name="makeTranslate(2, 0, 0)"))
    p1 = t1.add_child(course_primitive_sphere(2.5, 20, "Primitive(SPHERE, 2.5, 20)", color=GREEN))
    # Example 5 has no push/pop: the second transform is applied on top of the first, so the
    # third sphere lands back at the origin, as the course's figure 2.3 shows.
    t2 = (t1 if version == "5" else root).add_child(Transform(translation=(-2, 0, 0),
                                                              name="makeTranslate(-2, 0, 0)"))
    p2 = t2.add_child(course_primitive_sphere(2.5, 10, "Primitive(SPHERE, 2.5, 10)", color=GREEN))
    if lit:
        p.get_material().diffuse = (0.18, 0.81, 0.31, 1.0)  # green
        p1.get_material()  # blue by default (the course's Material())
        p2.get_material().diffuse = (0.89, 0.25, 0.14, 1.0)  # red
    if version == "6b":
        t3 = p2.add_child(Transform(translation=(0, 1.25, 0), name="makeTranslate(0, 1.25, 0)"))
        p3 = t3.add_child(course_primitive_sphere(0.5, 10, "Primitive(SPHERE, 0.5, 10)"))
        p3.get_material().diffuse = (0.89, 0.25, 0.14, 1.0)
    return s


def example_5() -> Scene:
    """Example 5: Primitive and Transform nodes without push/pop (transforms accumulate)."""
    return _example_5_6("5")


def example_6() -> Scene:
    """Example 6: transforms relative to the parent (push/pop), a light and materials."""
    return _example_5_6("6")


def example_6b() -> Scene:
    """Example 6, altered: a small red sphere nested under the left sphere at (0, 1.25, 0)."""
    return _example_5_6("6b")


class Example(tuple):
    """One example: unpacks (and indexes) as ``(title, builder)``, and says where the course
    has it: ``section`` (its number and heading, "1.3.5 OpenGL Viewing"), ``figure`` (the
    figure showing its output, "figure 1.16a", or "") and ``course_name`` (how the course
    names the program, "Example1d", or the exercise's name)."""

    def __new__(cls, title: str, builder, section: str, figure: str = "", course_name: str = ""):
        self = super().__new__(cls, (title, builder))
        self.title, self.builder = title, builder
        self.section, self.figure, self.course_name = section, figure, course_name
        return self

    @property
    def where(self) -> str:
        """"1.3.5 OpenGL Viewing, figure 1.16a": the course section (and figure) to read."""
        return ", ".join(x for x in (self.section, self.figure) if x)


_VIEWING = "1.3.5 OpenGL Viewing"
_TEXTURE = "3.2 Texture Mapping in OpenGL"
_CTM = "1.5.7 The OpenGL Current Transformation Matrix (CTM)"
_BETTER = "2.2.3 Making it Better: The Scene Graph with OpenGL"
_HSR = "2.6 Hidden Surface Removal"
_PAINTER = "2.6.1 The Painter's Algorithm and BSP"

EXAMPLES = {
    "1a": Example("The RGB triangle", example_1a,
                  "1.3.2 OpenGL Full Source Code Example", "figure 1.11", "Example1a"),
    "1c": Example("The hand-built sphere, wireframe, step 10", example_1c,
                  "1.3.1 OpenGL Primitives and Attributes", "figure 1.9c", "Example1c"),
    "1d-ortho": Example("glOrtho(-1, 2, -1.5, 1.5, -1, 1)", example_1d_ortho,
                        _VIEWING, "figure 1.16a", "Example1d"),
    "1d-translate": Example("glOrtho then glTranslatef(0.5, 0.5, 0), both on GL_PROJECTION",
                            example_1d_translate,
                            _VIEWING, "figure 1.16b", "Example1d"),
    "1d-perspective": Example("gluPerspective(60, 1, 2, 10) and gluLookAt", example_1d_perspective,
                              _VIEWING, "figure 1.16", "Example1d"),
    "1d-narrow": Example("gluPerspective(50, 1, 3, 7)", example_1d_narrow,
                         _VIEWING, "figure 1.16c", "Example1d"),
    "1j": Example("Point light plus ambient light", example_1j,
                  "1.6.5 Lighting", "figure 1.37", "Example1j"),
    "1k": Example("The icosahedron with face normals", example_1k,
                  "1.6.3 The Normal Vector", "figure 1.34", "Example1k"),
    "colorcube": Example("The colour cube exercise", example_color_cube,
                         "1.3.4 Exercise: A Rotating Colour Solid", "figure 1.12", "Colour Cube Exercise"),
    "3b": Example("Rotation about the fixed point (1.5, 2.5, 3.5); the course's printed C is wrong (F1)",
                  example_3b, _CTM, "", "Example3b"),
    "3c": Example("Call sequence and raw matrix agree (isRawMatrixMode)", example_3c,
                  _CTM, "figure 1.28", "Example3c"),
    "5": Example("Scene graph without push/pop", example_5,
                 "2.2.2 Putting it Together: The Scene Graph with OpenGL", "figure 2.3", "Example 5"),
    "6": Example("Scene graph with push/pop, light and materials", example_6,
                 _BETTER, "figure 2.4a", "Example 6"),
    "6b": Example("Example 6 with the small sphere nested at (0, 1.25, 0)", example_6b,
                  _BETTER, "figure 2.4b", "Example 6"),
    "7": Example("Textured cube (per-vertex coordinates) and sphere (object-linear texgen, "
                 "s (0.25, 0, 0, 0), t (0, 0.5, 0, 0))", tx.example_7, _TEXTURE, "figure 3.2",
                 "Example 7"),
    "7-texgen-a": Example("Object-linear texgen, s (0.25, 0, 0, 0), t (0, 0.25, 0, 0)",
                          tx.example_texgen_a, _TEXTURE, "figure 3.3a", "GL_OBJECT_LINEAR"),
    "7-texgen-b": Example("Object-linear texgen, s (0.125, 0, 0, 0), t (0, 0.125, 0, 0)",
                          tx.example_texgen_b, _TEXTURE, "figure 3.3b", "GL_OBJECT_LINEAR"),
    "7-texgen-c": Example("Object-linear texgen, s (0.125, 0.125, 0, 0), t (0, 0.125, 0.125, 0)",
                          tx.example_texgen_c, _TEXTURE, "figure 3.3c", "GL_OBJECT_LINEAR"),
    "7-eye-linear": Example("Eye-linear texgen (figure 3.3b's planes)", tx.example_eye_linear,
                            _TEXTURE, "figure 3.4a", "GL_EYE_LINEAR"),
    "7-sphere-map": Example("Sphere-map texgen", tx.example_sphere_map,
                            _TEXTURE, "figure 3.4b", "GL_SPHERE_MAP"),
    "mipmap": Example("Receding checkerboards: GL_LINEAR shimmers (b), GL_LINEAR_MIPMAP_LINEAR "
                      "does not (c)", tx.example_mipmap, "3.2.1 Mipmapping", "figure 3.5",
                      "gluBuild2DMipmaps"),
    "zbuffer": Example("A test scene and its z-buffer (View > Depth buffer)", hsr.example_zbuffer,
                       _HSR, "figure 2.11", "glEnable(GL_DEPTH_TEST)"),
    "cyclic-overlap": Example("Three mutually overlapping polygons: the depth sort paints them wrong, "
                              "the BSP order and the z-buffer right",
                              hsr.example_cyclic_overlap, _PAINTER, "figure 2.12", "Painter's Algorithm"),
    "csg": Example("CSG tree (A - B) U (C n D): a box minus a sphere, united with a cylinder and "
                   "a sphere's intersection", example_csg,
                   "2.3 Constructive Solid Geometry (CSG)", "figure 2.6", "CSG tree"),
    "textured-model": Example("A textured model: per-vertex texture coordinates and its own texture",
                              tx.example_textured_model, _TEXTURE, "", "glTexCoord2d"),
    "blend": Example("Translucent spheres, a glass pane and a cut-out: glBlendFunc, back to front",
                     bl.example_blend, "2.6.1 The Painter's Algorithm and BSP", "", "glColor4f"),
    "shapes": Example("The shapes tutor: every glBegin primitive type, figure 1.6's concave, "
                      "non-simple and non-planar polygons, provoking vertices, front/back polygon modes",
                      shp.example_shapes, "1.3.1 OpenGL Primitives and Attributes", "figure 1.6",
                      "glBegin"),
}



def _in_course_order(examples: dict, extra: dict) -> dict:
    """``examples`` with each of ``extra`` (renderer.examples_course's) listed after the
    example it follows in the course (``course.AFTER``)."""
    out = {}

    def put(key, ex):
        out[key] = ex
        for k in (k for k, after in course.AFTER.items() if after == key):
            put(k, Example(*extra[k]))

    for key, ex in examples.items():
        put(key, ex)
    for k, v in extra.items():
        out.setdefault(k, Example(*v))
    return out


EXAMPLES = _in_course_order(EXAMPLES, course.COURSE_EXAMPLES)


def build_example(key: str) -> Scene:
    try:
        return EXAMPLES[key][1]()
    except KeyError:
        raise ValueError(f"unknown example {key!r}; try one of: {', '.join(EXAMPLES)}") from None
