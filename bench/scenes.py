"""The three standard benchmark scenes, as the peer benchmark in ``shared/bench-peers`` defines
them (same counts, spacing, seeds, camera): S1 10,000 cubes on a 100 x 100 grid, each with its
own transform and colour; S2 one icosphere of 1.31 M triangles with smooth normals; S3 1,000
cubes on a 10 x 10 x 10 grid, each spinning about its own axis.  +Z is up; the camera frames
the bounding sphere from elevation 30 and azimuth 45 degrees with a 45-degree field of view.
"""

from __future__ import annotations

import math

import numpy as np

from renderer import math as fm

WIDTH, HEIGHT = 1280, 720
SEED = 12345
LIGHT_DIR = np.array([0.4, 0.3, 1.0]) / np.linalg.norm([0.4, 0.3, 1.0])  # towards the light
DT = 1.0 / 60.0


def _rotations(axes, angles):
    x, y, z = axes.T
    c, s = np.cos(angles), np.sin(angles)
    t = 1 - c
    r = np.empty((len(angles), 3, 3))
    r[:, 0] = np.stack([c + x * x * t, x * y * t - z * s, x * z * t + y * s], 1)
    r[:, 1] = np.stack([y * x * t + z * s, c + y * y * t, y * z * t - x * s], 1)
    r[:, 2] = np.stack([z * x * t - y * s, z * y * t + x * s, c + z * z * t], 1)
    return r


class BenchScene:
    def __init__(self, key: str):
        self.key = key
        rng = np.random.default_rng(SEED + ("S1", "S2", "S3").index(key))
        if key == "S2":
            import trimesh

            m = trimesh.creation.icosphere(subdivisions=8, radius=1.0)
            self.vertices = np.asarray(m.vertices, dtype=np.float32)
            self.faces = np.asarray(m.faces, dtype=np.uint32)
            self.normals = np.asarray(m.vertex_normals, dtype=np.float32)
            self.n, self.radius = 1, 1.0
            self.animated = False
            return
        side, layers, spacing, max_deg = (100, 1, 1.5, 15.0) if key == "S1" else (10, 10, 2.0, 180.0)
        g = np.stack(np.meshgrid(np.arange(side), np.arange(side), np.arange(layers), indexing="ij"), -1)
        t = g.reshape(-1, 3).astype(np.float64)
        t -= [(side - 1) / 2, (side - 1) / 2, (layers - 1) / 2]
        self.translations = t * spacing
        self.n = len(t)
        axes = rng.normal(size=(self.n, 3))
        self.axes = axes / np.linalg.norm(axes, axis=1, keepdims=True)
        self.angles0 = np.radians(rng.uniform(-max_deg, max_deg, self.n))
        self.colors = np.ones((self.n, 4))
        self.colors[:, :3] = rng.uniform(0.25, 1.0, (self.n, 3))
        self.animated = key == "S3"
        self.omegas = (rng.uniform(0.5, 2.0, self.n) * rng.choice([-1.0, 1.0], self.n)) if self.animated \
            else np.zeros(self.n)
        self.radius = float(np.linalg.norm(self.translations, axis=1).max() + math.sqrt(3) / 2)

    @property
    def triangles(self) -> int:
        return len(self.faces) if self.key == "S2" else 12 * self.n

    def matrices_at(self, frame: int = 0) -> np.ndarray:
        m = np.zeros((self.n, 4, 4))
        m[:, :3, :3] = _rotations(self.axes, self.angles0 + self.omegas * frame * DT)
        m[:, :3, 3] = self.translations
        m[:, 3, 3] = 1.0
        return m

    def camera(self):
        """``(view, projection, eye)`` framing the bounding sphere."""
        dist = self.radius / math.sin(math.radians(22.5))
        el, az = math.radians(30.0), math.radians(45.0)
        eye = dist * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        view = fm.look_at(eye, (0, 0, 0), (0, 0, 1))
        near, far = max(dist - 1.5 * self.radius, dist * 0.01), dist + 1.5 * self.radius
        return view, fm.perspective(45.0, WIDTH / HEIGHT, near, far), eye
