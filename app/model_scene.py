"""A model file opened as a document (``frustum FILE``, ``frustum render FILE``).

``model_scene`` imports the file (``renderer.interchange.import_scene``) and puts the subtree
under a new ``Root``.  The file's first camera is the active one; a file with no camera gets a
framing camera (the view that shows the whole model, from the same side as File > New's
camera) with a head-light under it; a file with no lights gets a head-light (under the active
camera: it lights the scene from the eye, wherever the camera goes).  A file that carries
Frustum's scene settings (a Frustum-written glTF) gets them back.
"""

from __future__ import annotations

import numpy as np

from renderer.scene import Camera, Group, Light, Scene

__all__ = ["model_scene", "framing_camera"]

FRAMING_DIRECTION = (4.0, 3.0, 6.0)  # File > New's camera looks from here


def framing_camera(scene: Scene, name: str = "Camera") -> Camera:
    """A 45-degree camera that shows all of ``scene`` from ``FRAMING_DIRECTION`` (its bounding
    sphere fits the vertical field of view: a square or landscape view shows all of it)."""
    from renderer.view import framing_view

    bounds = scene.bounds()
    if bounds is None or not np.all(np.isfinite(bounds)):
        center, radius = np.zeros(3), 1.0
    else:
        center, radius = scene.bounding_sphere()
    radius = max(float(radius), 1e-6)
    direction = np.asarray(FRAMING_DIRECTION) / np.linalg.norm(FRAMING_DIRECTION)
    _view, dist = framing_view(center, radius, 45.0, direction)
    eye = np.asarray(center, dtype=np.float64) + direction * dist
    return Camera(name, eye=tuple(map(float, eye)), center=tuple(map(float, center)),
                  near=float(max(dist - 2.0 * radius, dist * 0.01)), far=float(dist + 3.0 * radius),
                  fovy=45.0)  # (room to orbit: the model stays between near and far)


def model_scene(path, warnings: list | None = None, *, within=None) -> Scene:
    """The model file ``path`` as a new scene (see the module docstring); ``warnings`` gets
    the import's one-line notes.  Raises ``ValueError`` as ``import_scene`` does."""
    from renderer.interchange.importers import import_scene

    imported = import_scene(path, within=within)
    if warnings is not None:
        warnings.extend(imported.warnings)
    root = Group("Root")
    scene = Scene(root)
    root.add_child(imported.root)
    if imported.settings:
        scene.settings.set_fields(**imported.settings)
    cam = imported.cameras[0] if imported.cameras else None
    if cam is None:
        cam = root.add_child(framing_camera(scene))
    scene.active_camera = cam
    if not imported.lights:
        cam.add_child(Light("Head-light", position=(0.0, 0.0, 1.0, 0.0)))
    return scene
