"""What a frame derives from the camera and the lights alone, kept while they stay the same.

``Renderer`` hands the passes the view and projection as float32 uniforms, the normal matrix
of the view, the lighting frame (world coordinates when the view is rigid, OpenGL's eye
coordinates otherwise: ``_is_rigid``), the eye's position and axis in it, and every light's
parameters in it (``eye_lights``).  A camera that does not move (the animation benchmark's,
an app showing a moving scene from a still viewpoint) and lights that do not move make
all of that once: ``CameraParts`` keeps the last camera's parts (read-only arrays) and the
last lights' rows, keyed by the matrices' bytes, the scene and the lights' node versions.
"""

from __future__ import annotations

import math

import numpy as np

from .. import math as fm

__all__ = ["CameraParts", "eye_lights"]


def _is_rigid(m: np.ndarray) -> bool:
    """A rotation plus a translation: lighting in world space then equals OpenGL's eye space."""
    r = m[:3, :3]
    return bool(
        np.allclose(r @ r.T, np.eye(3), atol=1e-9)
        and np.linalg.det(r) > 0
        and np.allclose(m[3], (0.0, 0.0, 0.0, 1.0))
    )


class CameraParts:
    """The last camera's frame parts and the last lights' rows (see the module docstring)."""

    def __init__(self):
        self._views = None  # (camera key, what the frame derives from the camera)
        self._lit = None  # (camera, scene, lights' matrices and versions: the lights' rows)

    def view_parts(self, view, projection) -> dict:
        """What the frame derives from the camera alone (the lighting frame, the float32
        uniforms), kept while ``view`` and ``projection`` stay the same (read-only arrays)."""
        view = np.asarray(view, dtype=np.float64)
        projection = np.asarray(projection, dtype=np.float64)
        key = view.tobytes() + projection.tobytes()
        got = self._views
        if got is not None and got[0] == key:
            return got[1]
        view, projection = view.copy(), projection.copy()
        world_space = _is_rigid(view)
        if world_space:  # light in world coordinates: the eye and its (0, 0, 1) axis in world
            lframe = np.eye(4)
            eye_pos = -view[:3, :3].T @ view[:3, 3]
            eye_dir = view[2, :3].copy()
        else:  # OpenGL's eye coordinates
            lframe, eye_pos, eye_dir = view, np.zeros(3), np.array([0.0, 0.0, 1.0])
        parts = {"view": view, "projection": projection, "world_space": world_space,
                 "lframe": lframe, "eye_pos": eye_pos, "eye_dir": eye_dir,
                 "view32": view.astype(np.float32),
                 "view_n": fm.cofactor_normal_matrix(view).astype(np.float32),
                 "viewproj32": (projection @ view).astype(np.float32),
                 "view_z": view[2].astype(np.float32), "key": key}
        for a in parts.values():
            if isinstance(a, np.ndarray):
                a.flags.writeable = False
        self._views = (key, parts)
        return parts

    def lights(self, scene, vw, lights) -> dict:
        """``eye_lights`` for this frame, kept while the camera, the lights' world matrices
        and their nodes (``version``) stay the same."""
        cache = scene.cache
        world = cache.world
        nodes = cache.nodes
        key = (vw["key"], scene.serial,
               tuple((li, nodes[li].id, nodes[li].version, world[li].tobytes()) for li in lights))
        got = self._lit
        if got is None or got[0] != key:
            got = self._lit = (key, eye_lights(cache, vw["lframe"], lights, vw["eye_dir"]))
        return got[1]


def eye_lights(cache, frame, light_instances, eye_dir) -> dict[int, np.ndarray]:
    """Each light's parameters in the lighting frame (``frame`` @ world: eye space when
    ``frame`` is the view, world space when it is the identity)."""
    out = {}
    for li in light_instances:
        node = cache.nodes[li]
        mv = frame @ cache.world[li]
        pos = mv @ np.asarray(node.position)
        half = np.zeros(4)
        if pos[3] == 0.0:  # a direction: unit length, and its infinite-viewer half vector
            n = np.linalg.norm(pos[:3])
            pos[:3] = pos[:3] / n if n > 0 else (0.0, 0.0, 1.0)
            h = pos[:3] + eye_dir
            hn = np.linalg.norm(h)
            half[:3] = h / hn if hn > 0 else (0.0, 0.0, 1.0)
        d = mv[:3, :3] @ np.asarray(node.spot_direction)
        n = np.linalg.norm(d)
        d = d / n if n > 0 else np.array([0.0, 0.0, -1.0])
        cut = -2.0 if node.spot_cutoff == 180.0 else math.cos(math.radians(node.spot_cutoff))
        out[li] = np.array(
            [
                pos,
                node.ambient,
                node.diffuse,
                node.specular,
                (*d, cut),
                (
                    node.constant_attenuation,
                    node.linear_attenuation,
                    node.quadratic_attenuation,
                    node.spot_exponent,
                ),
                half,
            ],
            dtype=np.float32,
        )
    return out
