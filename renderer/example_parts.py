"""Pieces private to the example builders (``renderer.examples`` and ``examples_course``): a scene
with its settings, a camera made active, and OpenGL's default view."""

from __future__ import annotations

from .scene import Camera, Scene

__all__ = ["_scene", "_camera", "_identity_camera"]


def _scene(root, clear=(0.0, 0.0, 0.0, 1.0), **settings) -> Scene:
    s = Scene(root)
    s.settings.clear_color = clear
    for k, v in settings.items():
        setattr(s.settings, k, v)
    return s


def _camera(root, scene, **kw) -> Camera:
    cam = root.add_child(Camera("Camera", **kw), 0)
    scene.active_camera = cam
    return cam


def _identity_camera(root, scene) -> Camera:
    """OpenGL's default view: no projection set, looking down -z from the origin (ortho 2x2x2)."""
    return _camera(root, scene, projection="orthographic", near=-1.0, far=1.0, eye=(0, 0, 0),
                   center=(0, 0, -1))
