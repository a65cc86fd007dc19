"""Blending and transparency: translucent spheres, a glass pane and a cut-out, drawn as OpenGL
draws them.

The course gives ``glColor4f``'s fourth value as the opacity (section 1.3.1) and paints
back to front in the painter's algorithm (section 2.6.1); OpenGL blends each fragment into the
colour buffer with ``glBlendFunc`` and only gets the right picture when what is behind is drawn
first.  The scene lists its translucent spheres near first on purpose: Frustum draws the opaque
objects, then the translucent ones farthest first (by the eye-space depth of each one's box
centre), so the tree order does not matter.  Built by ``example_blend`` and registered in
``renderer.examples.EXAMPLES``.
"""

from __future__ import annotations

from .scene import Camera, Geometry, Group, Light, Material, RenderState, Scene, Texture, Transform

__all__ = ["example_blend"]

TRANSLUCENT = dict(blend=True, blend_src="src_alpha", blend_dst="one_minus_src_alpha")


def _at(parent, xyz, node, rotation=(0.0, 0.0, 0.0), name=None):
    t = parent.add_child(Transform(translation=xyz, rotation=rotation, name=name))
    return t.add_child(node)


def example_blend() -> Scene:
    """Three overlapping translucent spheres (diffuse alpha 0.45) behind a glass pane (alpha
    0.25, no depth writes), an opaque box and floor, and a cut-out star (alpha test)."""
    root = Group("Root")
    scene = Scene(root)
    scene.settings.clear_color = (0.12, 0.12, 0.16, 1.0)
    cam = root.add_child(Camera("Camera", fovy=45, near=0.5, far=50, eye=(1.6, 2.2, 7.5),
                                center=(0.0, 0.2, 0.0)))
    scene.active_camera = cam
    root.add_child(Light("GL_LIGHT0", position=(-2.0, 4.0, 3.0, 0.0), specular=(0.8, 0.8, 0.8, 1.0)))
    # the opaque objects: a floor below the grid's plane and a box behind the spheres
    floor = Geometry("plane", "floor", params={"width": 8.0, "depth": 8.0, "divisions": 8},
                     material=Material("floor", diffuse=(0.55, 0.55, 0.5, 1.0)))
    _at(root, (0.0, -1.01, 0.0), floor)
    box = Geometry("cube", "opaque box", params={"size": 1.2},
                   material=Material.preset("gold", "gold"))
    _at(root, (-1.2, -0.4, -1.6), box, rotation=(0.0, 30.0, 0.0))
    # the translucent spheres, near first in the tree (sorting puts them far first)
    glass = root.add_child(RenderState("glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA)",
                                       **TRANSLUCENT))
    for name, xyz, diffuse in (("red (near)", (0.55, 0.0, 0.9), (0.9, 0.15, 0.1, 0.45)),
                               ("green (middle)", (-0.25, 0.1, 0.0), (0.15, 0.8, 0.2, 0.45)),
                               ("blue (far)", (0.3, 0.2, -0.9), (0.15, 0.3, 0.95, 0.45))):
        m = glass.add_child(Material(f"{name.split()[0]} glass", diffuse=diffuse,
                                     ambient=(0.1, 0.1, 0.1, 1.0), specular=(0.9, 0.9, 0.9, 1.0),
                                     shininess=60.0))
        _at(m, xyz, Geometry("sphere", name, params={"radius": 0.8, "slices": 40, "stacks": 30}))
    # the glass pane in front: translucent and not writing depth (glDepthMask(GL_FALSE))
    pane = glass.add_child(RenderState("glDepthMask(GL_FALSE)", depth_write=False, lighting=False))
    _at(pane, (0.6, 0.2, 2.3), Geometry("plane", "glass pane", params={"width": 2.0, "depth": 2.4,
                                                                         "divisions": 1},
                                        color=(0.6, 0.85, 1.0, 0.25)),
        rotation=(90.0, -15.0, 0.0), name="upright")
    # a cut-out: the decal's transparent texels discarded by the alpha test, no blending
    cut = root.add_child(RenderState("glAlphaFunc(GL_GREATER, 0.5)", alpha_test="greater",
                                     alpha_ref=0.5, cull="none"))
    tex = cut.add_child(Texture("star decal", image="builtin:decal", env_mode="modulate",
                                mag_filter="linear", min_filter="linear_mipmap_linear"))
    _at(tex, (1.9, 0.1, -0.8), Geometry("plane", "cut-out star", params={"width": 1.6, "depth": 1.6,
                                                                         "divisions": 1}),
        rotation=(90.0, -20.0, 0.0), name="upright")
    return scene
