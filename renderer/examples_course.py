"""The course's chapter 1 and 2 examples that ``renderer.examples`` did not have: 1b, figure
1.9b's open sphere, 1e/1f (display lists without and with push/pop), 1g (input events), the
appendix's colour cube and Example 4's scene graph.  Registered in ``renderer.examples.EXAMPLES``
through ``COURSE_EXAMPLES``.

1e and 1f animate as the course's loop does (``theta += 1.0f`` per redisplay) through a
``Redisplay`` node, which ``Scene.update(dt)`` advances.  The course says 1f gives "the exact
same output" as 1e: both reset the modelview (``glLoadIdentity``) at every redisplay, and they
differ only inside one redisplay (1e's red sphere is translated by -2 from the blue one, 1f's by
-1 from the origin).  ``1e-drift`` is 1e with the reset taken out, which is where the lack of
push/pop shows: every redisplay leaves ``R(theta) T(-1, 0, 0)`` on the modelview, the next one
starts from there, and the spheres drift off.

Example 1g's event handlers (``EVENTS_1G``) are shown over the viewport while the example is
open (``Scene.course_events``); its keys do what the listing's do (a / left arrow narrow the
field of view, s / right arrow widen it, the right button resets the view).
"""

from __future__ import annotations

import numpy as np

from . import math as fm
from .example_parts import _camera, _identity_camera, _scene
from .geometry.mesh import MeshData
from .scene import Geometry, Group, Light, Material, Redisplay, Scene, Transform

__all__ = ["example_1b", "example_1c_open", "example_1e", "example_1e_drift", "example_1f",
           "example_1g", "example_course_color_cube", "example_4", "example_two_sided", "EVENTS_1G",
           "COURSE_EXAMPLES"]

THETA = 30.0  # the value the examples' theta starts at (renderer.examples.THETA)
RED, GREEN, BLUE = (1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 1.0), (0.0, 0.0, 1.0, 1.0)

# Example 1g (section 1.3.8): each event its WndProc handles and what it does, as the listing has it
EVENTS_1G = (
    ("Esc (WM_KEYDOWN, VK_ESCAPE)", "PostQuitMessage(0): quit (Frustum: not bound, the app stays)"),
    ("Left arrow (VK_LEFT)", "decreaseFOV(): narrow the field of view (zoom in)"),
    ("Right arrow (VK_RIGHT)", "increaseFOV(): widen the field of view (zoom out)"),
    ("a (WM_CHAR)", "decreaseFOV()"),
    ("s (WM_CHAR)", "increaseFOV()"),
    ("Right button (WM_RBUTTONDOWN)", "setFOV(60), xOffset = yOffset = 0: reset the view"),
    ("Left button (WM_LBUTTONDOWN)", "remember (downX, downY)"),
    ("Left drag (WM_MOUSEMOVE, MK_LBUTTON)", "xOffset, yOffset += (x - downX, y - downY) / 10: "
     "move the view"),
)


def _spun(root, name="glRotatef(theta, 1, 1, 0)") -> Transform:
    return root.add_child(Transform(fm.rotate(THETA, 1, 1, 0), name=name))


def example_1b() -> Scene:
    """Example 1b (figure 1.8): ``glColor4f(1, 0, 0, 1); glutWireSphere(0.95, 10, 10)``: GLUT's
    sphere of 10 slices about the z axis and 10 stacks along it, drawn as lines."""
    root = Group("Root")
    s = _scene(root, lighting=False, polygon_mode="line")
    _identity_camera(root, s)
    _spun(root).add_child(Geometry("sphere", "glutWireSphere(0.95, 10, 10)",
                                   params={"radius": 0.95, "slices": 10, "stacks": 10}, color=RED))
    return s


def example_1c_open() -> Scene:
    """Figure 1.9b: ``drawGLSphere(0.75, 10)``'s quad strips alone, the ends not yet closed."""
    root = Group("Root")
    s = _scene(root, lighting=False, polygon_mode="line")
    _identity_camera(root, s)
    _spun(root).add_child(Geometry("course_sphere_open", "drawGLSphere(0.75, 10), ends open",
                                   params={"radius": 0.75, "step": 10.0}, color=RED))
    return s


def example_two_sided() -> Scene:
    """Section 1.6.4's two-sided shading: an open tube (``gluCylinder``, no caps) seen at an
    angle, with a gold front material (``glMaterialfv(GL_FRONT, ...)``), a blue back one
    (``glMaterialfv(GL_BACK, ...)``) and ``glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE)``:
    the inside shows blue.  With two-sided lighting off (the render state's two sided) the
    inside takes the front material, lit as if it faced the other way, as in OpenGL."""
    root = Group("Root")
    s = _scene(root, two_sided=True)
    _camera(root, s, fovy=45, near=0.5, far=10, eye=(0.0, 2.2, 2.2), center=(0, 0, 0))
    root.add_child(Light("GL_LIGHT0", position=(1.0, 2.0, 3.0, 1.0)))
    front = root.add_child(Material.preset("gold", "glMaterialfv(GL_FRONT, ...): gold"))
    front.face = "front"
    back = front.add_child(Material("glMaterialfv(GL_BACK, ...): blue", face="back",
                                    ambient=(0.0, 0.05, 0.2, 1.0), diffuse=(0.1, 0.3, 0.9, 1.0),
                                    specular=(0.6, 0.6, 0.6, 1.0), shininess=40.0))
    tilt = back.add_child(Transform(fm.rotate(-90.0, 1, 0, 0) @ fm.translate(0.0, 0.0, -0.6),
                                    name="glRotatef(-90, 1, 0, 0); glTranslatef(0, 0, -0.6)"))
    tilt.add_child(Geometry(mesh=_tube(0.6, 1.2, 32), name="gluCylinder(0.6, 0.6, 1.2, 32, 1): no caps"))
    return s


def _tube(radius: float, height: float, slices: int) -> MeshData:
    """``gluCylinder(radius, radius, height, slices, 1)``: the side alone along +z, normals out,
    counter-clockwise seen from outside."""
    a = np.linspace(0.0, 2.0 * np.pi, slices, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a), np.zeros(slices)], -1)
    pos = np.vstack([ring * radius, ring * radius + (0.0, 0.0, height)])
    i = np.arange(slices)
    j = (i + 1) % slices
    tris = np.concatenate([np.stack([i, j, j + slices], -1), np.stack([i, j + slices, i + slices], -1)])
    return MeshData(pos, tris, normals=np.vstack([ring, ring]), name="tube")


def _sphere(name, colour) -> Geometry:
    # the display list SPHERE: defineGLSphere(0.4, 10)
    return Geometry("course_sphere", name, params={"radius": 0.4, "step": 10.0}, color=colour)


def _display_list_scene(push_pop: bool, reset: bool = True, rate: float = 60.0) -> tuple[Scene, Redisplay]:
    root = Group("Root")
    s = _scene(root, lighting=False, polygon_mode="line")
    _camera(root, s, fovy=60, near=1, far=20, eye=(0, 0, 3))  # gluPerspective(60, 1, 1, 20), gluLookAt
    name = "drawGLScene(theta): glRotatef(theta, 1, 1, 0)" if reset else \
        "drawGLScene(theta) without glLoadIdentity: the modelview carries over"
    spin = root.add_child(Redisplay(name, reset=reset, rate=rate, theta0=THETA))
    spin.add_child(_sphere("glCallList(SPHERE) green (middle)", GREEN))
    if push_pop:  # Example 1f: each sphere between glPushMatrix and glPopMatrix
        for x, label, colour in ((1.0, "blue (right)", BLUE), (-1.0, "red (left)", RED)):
            t = spin.add_child(Transform(translation=(x, 0, 0),
                                         name=f"glPushMatrix; glTranslatef({x:g}, 0, 0)"))
            t.add_child(_sphere(f"glCallList(SPHERE) {label}", colour))
    else:  # Example 1e: the translations accumulate, so red is -2 from blue
        right = spin.add_child(Transform(translation=(1.0, 0, 0), name="glTranslatef(1, 0, 0)"))
        right.add_child(_sphere("glCallList(SPHERE) blue (right)", BLUE))
        left = right.add_child(Transform(translation=(-2.0, 0, 0), name="glTranslatef(-2, 0, 0)"))
        left.add_child(_sphere("glCallList(SPHERE) red (left)", RED))
    return s, spin


def example_1e() -> Scene:
    """Example 1e (figure 1.18): one display-listed sphere called three times without push/pop
    (blue at +1, red -2 from there); theta += 1 per redisplay as Scene.update plays."""
    return _display_list_scene(push_pop=False)[0]


def example_1f() -> Scene:
    """Example 1f: the same three spheres, each call between glPushMatrix and glPopMatrix (red
    at -1 from the origin); the same picture as 1e at every redisplay."""
    return _display_list_scene(push_pop=True)[0]


def example_1e_drift() -> Scene:
    """Example 1e without the glLoadIdentity at the top of drawGLScene: each redisplay starts
    from the modelview the last one left, R(theta) T(-1, 0, 0), so the spheres drift (two
    redisplays a second, to watch them go)."""
    return _display_list_scene(push_pop=False, reset=False, rate=2.0)[0]


def example_1g() -> Scene:
    """Example 1g (figure 1.19): the spheres of 1f, viewed with fov = 60; the viewport shows the
    listing's event handlers and its keys and buttons do what they do."""
    s, spin = _display_list_scene(push_pop=True)
    spin.step = 0.0  # 1g is about the view: the spheres stand still
    s.course_events = EVENTS_1G
    return s


def example_course_color_cube() -> Scene:
    """Appendix 4.2.1 (figure 4.1): ``drawGLColorCube(0.5f)``, corners coloured R = z > 0,
    G = x > 0, B = y > 0, turned to show three faces."""
    root = Group("Root")
    s = _scene(root, lighting=False)
    _camera(root, s, fovy=45, near=1, far=20, eye=(0, 0, 4))
    t = root.add_child(Transform(rotation=(THETA, THETA * 1.5, 0), name="glRotatef(theta, ...)"))
    t.add_child(Geometry("course_color_cube", "drawGLColorCube(0.5)", params={"dia": 0.5}))
    return s


def example_4() -> Scene:
    """Example 4's scene graph (figure 2.2): Dummy Root with A (AA, AB (ABA), AC) and B;
    Help > Course programs (or ``frustum traverse 4``) prints its traversals."""
    root = Group("Dummy Root")
    a = root.add_child(Group("Dummy A"))
    root.add_child(Group("Dummy B"))
    a.add_child(Group("Dummy AA"))
    a.add_child(Group("Dummy AB")).add_child(Group("Dummy ABA"))
    a.add_child(Group("Dummy AC"))
    return Scene(root)


_DISPLAY_LISTS = "1.3.6 OpenGL Display Lists"
_STACK = "1.3.7 OpenGL Stack"
_PRIMS = "1.3.1 OpenGL Primitives and Attributes"

# key -> (title, builder, section, figure, course name); renderer.examples makes them Examples
COURSE_EXAMPLES = {
    "1b": ("glutWireSphere(0.95, 10, 10): GLUT's wire sphere", example_1b, _PRIMS, "figure 1.8",
           "Example1b"),
    "1c-open": ("The hand-built sphere with the ends not closed", example_1c_open, _PRIMS,
                "figure 1.9b", "Example1c"),
    "1e": ("Three spheres from one display list, no push/pop (1e)", example_1e, _DISPLAY_LISTS,
           "figure 1.18", "Example1e"),
    "1f": ("Three spheres from one display list, with push/pop (1f)", example_1f, _STACK, "",
           "Example1f"),
    "1e-drift": ("1e without glLoadIdentity per redisplay: the spheres drift", example_1e_drift,
                 _STACK, "", "Example1e"),
    "1g": ("Input events: the listing's keys and mouse buttons", example_1g,
           "1.3.8 Input Events", "figure 1.19", "Example1g"),
    "colorcube-course": ("drawGLColorCube(0.5): the appendix's colour cube",
                         example_course_color_cube, "4.2.1 Solution: A Rotating Colour Solid",
                         "figure 4.1", "drawGLColorCube"),
    "4": ("Example 4's scene graph of dummy objects (its traversal printout)", example_4,
          "2.2.1 Traversing the Scene Graph", "figure 2.2", "Example Project 4"),
    "two-sided": ("Two-sided shading: a gold outside, a blue inside (GL_FRONT / GL_BACK)",
                  example_two_sided, "1.6.4 Shading", "", "two sided shading"),
}

# where each is listed: after this key of renderer.examples (in the course's order)
AFTER = {"1b": "1a", "1c-open": "1c", "1e": "1d-narrow", "1f": "1e", "1e-drift": "1f", "1g": "1e-drift",
         "colorcube-course": "colorcube", "4": "3c",
         "two-sided": "1k"}
