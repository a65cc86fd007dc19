"""What File > New starts with: a default camera with a head-light, as Blender and three.js
start with a camera and a light rather than an empty, black world.

The light is a child of the camera, so it lights the whole scene from the eye wherever the
camera goes (``renderer/scene/state.py``): a directional light along the view, GL_LIGHT0's
defaults.  The camera is the active one, so the first picture is through it; the first orbit,
pan or zoom switches to the free camera from the same pose.
"""

from __future__ import annotations

from renderer.scene import Camera, Group, Light, Scene

__all__ = ["new_scene"]


def new_scene() -> Scene:
    """A new scene: ``Root`` holding ``Camera`` (active) with a ``Head-light`` under it."""
    root = Group("Root")
    scene = Scene(root)
    cam = root.add_child(Camera("Camera", eye=(4.0, 3.0, 6.0), center=(0.0, 0.0, 0.0), near=0.1,
                                far=100.0, fovy=45.0))
    cam.add_child(Light("Head-light", position=(0.0, 0.0, 1.0, 0.0)))
    scene.active_camera = cam
    return scene
