"""The course's CSG example (section 2.3, figures 2.5 and 2.6): the tree ``(A - B) U (C n D)``.

A is a box with a sphere B cut out of its middle (the box's corners remain, its faces are cut
through by round holes); C is a cylinder standing upright and D a sphere, whose intersection is
a cylinder with domed ends; the union joins the two where they overlap.  Each CSG node is a
node of the course's CSG tree: the operands stay in the scene tree (selectable and editable;
move B and the result follows), only the root's result is drawn, with its own material.
"""

from __future__ import annotations

from .scene import CSG, Camera, Geometry, Group, Light, Material, Scene, Transform

__all__ = ["example_csg"]


def example_csg() -> Scene:
    """The CSG tree (A - B) U (C n D) of figure 2.6: a box minus a sphere, united with the
    intersection of a cylinder and a sphere; lit, framed by the camera."""
    root = Group("Root")
    scene = Scene(root)
    scene.settings.clear_color = (0.12, 0.12, 0.14, 1.0)
    cam = root.add_child(Camera("Camera", fovy=40, near=0.5, far=40, eye=(4.2, 3.4, 6.4),
                                center=(0.55, 0.1, 0.0)))
    scene.active_camera = cam
    root.add_child(Light("Key light", position=(4.0, 6.0, 5.0, 1.0)))
    root.add_child(Light("Fill light", position=(-4.0, 1.0, 2.0, 0.0), diffuse=(0.35, 0.35, 0.4, 1.0),
                         specular=(0.0, 0.0, 0.0, 1.0)))
    top = root.add_child(CSG("union", "(A - B) U (C n D)"))
    top.material = Material("CSG result", ambient=(0.2, 0.12, 0.05, 1.0), diffuse=(0.85, 0.55, 0.25, 1.0),
                            specular=(0.6, 0.6, 0.6, 1.0), shininess=40.0)
    a_b = top.add_child(CSG("difference", "A - B"))
    a_b.add_child(Geometry("cube", "A (box)", params={"size": 2.0}))
    a_b.add_child(Geometry("sphere", "B (sphere)", params={"radius": 1.3, "slices": 48, "stacks": 32}))
    c_d = top.add_child(Transform(translation=(1.7, 0.0, 0.0), name="C n D at (1.7, 0, 0)"))
    inter = c_d.add_child(CSG("intersection", "C n D"))
    upright = inter.add_child(Transform(translation=(0.0, -1.3, 0.0), rotation=(-90.0, 0.0, 0.0),
                                        name="stand C upright"))
    upright.add_child(Geometry("cylinder", "C (cylinder)",
                               params={"radius": 0.8, "height": 2.6, "slices": 48}))
    inter.add_child(Geometry("sphere", "D (sphere)", params={"radius": 1.15, "slices": 48, "stacks": 32}))
    return scene
