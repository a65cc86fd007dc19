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


def framing_camera(scene: Scene, name: str = "Camera", fovy: float = 45.0,
                   min_aspect: float = 0.6) -> Camera:
    """A ``fovy`` camera looking from ``FRAMING_DIRECTION`` at the centre of ``scene``'s bounds,
    as close as it can be with every corner of the bounds in view, for any viewport aspect
    (width / height) from ``min_aspect`` up: the Scene dock beside a 1024-pixel window leaves a
    tall, narrow viewport, the 800x600 render a wide one."""
    bounds = scene.bounds()
    if bounds is None or not np.all(np.isfinite(bounds)):
        bounds = np.array([[-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]])
    lo, hi = np.asarray(bounds, dtype=np.float64)
    center = (lo + hi) / 2.0
    back = np.asarray(FRAMING_DIRECTION, dtype=np.float64)
    back /= np.linalg.norm(back)  # from the centre towards the eye
    right = np.cross((0.0, 1.0, 0.0), back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    tan_v = np.tan(np.radians(fovy) / 2.0)
    tan_h = tan_v * min_aspect
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])]) - center
    x, y, z = np.abs(corners @ right), np.abs(corners @ up), corners @ back
    radius = max(float(np.linalg.norm(hi - lo)) / 2.0, 1e-6)
    dist = float(np.max(z + np.maximum(x / tan_h, y / tan_v))) * 1.05
    dist = max(dist, radius * 1.05)
    eye = center + back * dist
    return Camera(name, eye=tuple(map(float, eye)), center=tuple(map(float, center)),
                  near=float(max(dist - 2.0 * radius, dist * 0.01)), far=float(dist + 3.0 * radius),
                  fovy=fovy)  # (room to orbit: the model stays between near and far)


def model_scene(path, warnings: list | None = None, *, within=None, viewing: bool = True) -> Scene:
    """The model file ``path`` as a new scene (see the module docstring); ``warnings`` gets
    the import's one-line notes.  ``viewing=False`` adds no framing camera or head-light (a
    file converted by ``frustum export`` keeps only what it had).  Raises ``ValueError`` as
    ``import_scene`` does."""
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
    if cam is None and viewing:
        cam = root.add_child(framing_camera(scene))
    scene.active_camera = cam
    if not imported.lights and viewing:
        cam.add_child(Light("Head-light", position=(0.0, 0.0, 1.0, 0.0)))
    return scene
