"""The viewport's camera: orbit, pan, zoom to the cursor, framing, presets, projections, fly.

Qt-free so that the rules can be tested directly.  The orbit camera looks at ``target`` from
``distance`` along the direction given by ``yaw`` (about +y) and ``pitch`` (above the xz
plane); +y is up, as in the course's ``gluLookAt(..., 0, 1, 0)``.  Fly mode moves the eye
itself (WASD, mouse look) and keeps the target ``distance`` ahead.

Projections: perspective (``fovy``), orthographic (its height follows the distance, so
switching keeps the size of what is at the target) and frustum (``left, right, bottom, top``
at the near plane, like glFrustum).  Near and far are fitted to the scene's bounds unless
``auto_clip`` is off.  The course's keys: arrows move the view (its xOffset/yOffset), ``a`` and
``s`` narrow and widen the field of view by one degree, a right click resets.

``extra_projection`` holds further calls on the projection stack after the camera's own, in GL
order (``glTranslatef(0.5, 0.5, 0)``: P = base T, as the course's Example 1d does), the same as
a scene camera's field of that name; ``projection_calls`` lists the whole sequence.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from renderer import math as fm
from renderer.math import glcalls
from renderer.view import drawn_bounds, fitted_near_far

__all__ = ["OrbitCamera", "PRESETS", "drawn_bounds"]  # drawn_bounds: from renderer.view

# name: (yaw, pitch) seen from; numpad keys as in Blender: 1 front, 3 right, 7 top (Ctrl: opposite)
PRESETS = {
    "front": (0.0, 0.0), "back": (180.0, 0.0), "right": (90.0, 0.0), "left": (-90.0, 0.0),
    "top": (0.0, 90.0), "bottom": (0.0, -90.0),
}


@dataclass
class OrbitCamera:
    target: np.ndarray = field(default_factory=lambda: np.zeros(3))
    distance: float = 10.0
    yaw: float = 0.0
    pitch: float = 0.0
    projection: str = "perspective"
    fovy: float = 45.0
    auto_clip: bool = True
    near: float = 0.1
    far: float = 100.0
    frustum: tuple = (-0.5, 0.5, -0.5, 0.5)  # l, r, b, t at the near plane (frustum mode)
    flying: bool = False
    extra_projection: str = ""  # GL calls after the base projection (see set_extra_projection)
    version: int = 0  # bumped on every change, so views know to redraw

    # placement --------------------------------------------------------------------------
    def _dir(self) -> np.ndarray:
        y, p = math.radians(self.yaw), math.radians(self.pitch)
        return np.array([math.sin(y) * math.cos(p), math.sin(p), math.cos(y) * math.cos(p)])

    @property
    def eye(self) -> np.ndarray:
        return self.target + self.distance * self._dir()

    def basis(self):
        """Camera right, up and back (towards the eye) unit vectors in world space."""
        back = self._dir()
        world_up = np.array([0.0, 1.0, 0.0])
        if abs(back[1]) > 0.9999:  # looking straight up or down: keep yaw for "up"
            y = math.radians(self.yaw)
            world_up = np.array([-math.sin(y), 0.0, -math.cos(y)]) * np.sign(back[1])
        right = np.cross(world_up, back)
        right /= np.linalg.norm(right)
        return right, np.cross(back, right), back

    def view_matrix(self) -> np.ndarray:
        right, up, back = self.basis()
        return fm.look_at(self.eye, self.target, up)

    def projection_calls(self, aspect: float, bounds=None) -> list:
        """The GL calls that build ``projection_matrix(aspect, bounds)``: ``glMatrixMode(
        GL_PROJECTION); glLoadIdentity();`` the base projection (near and far as fitted), then
        ``extra_projection``."""
        near, far = self.clip_planes(bounds)
        h = self.distance * math.tan(math.radians(self.fovy) / 2)
        box = (-h * aspect, h * aspect, -h, h) if self.projection == "orthographic" else self.frustum
        base = glcalls.base_projection_calls(self.projection, self.fovy, aspect, box, near, far)
        return base + list(glcalls.parse_calls(self.extra_projection, "view camera extra projection"))

    def projection_matrix(self, aspect: float, bounds=None) -> np.ndarray:
        near, far = self.clip_planes(bounds)
        if self.projection == "perspective":
            p = fm.perspective(self.fovy, aspect, near, far)
        elif self.projection == "orthographic":
            h = self.distance * math.tan(math.radians(self.fovy) / 2)
            p = fm.ortho(-h * aspect, h * aspect, -h, h, near, far)
        else:
            l, r, b, t = self.frustum
            p = fm.frustum(l, r, b, t, near, far)
        if self.extra_projection:
            p = glcalls.replay(glcalls.parse_calls(self.extra_projection), p)
        return p

    def set_extra_projection(self, calls) -> None:
        """Calls made on the projection after the base one (text, a 4x4 matrix, or ""/None for
        none); bad input is a one-line ``ValueError`` and changes nothing."""
        text = glcalls.canonical_calls(calls, "view camera extra projection")
        p = glcalls.replay(glcalls.parse_calls(text), fm.perspective(45.0, 1.0, 1.0, 10.0))
        if not fm.is_invertible(p):
            raise ValueError(f"view camera extra projection: {text[:60]!r} makes the projection singular")
        self.extra_projection = text
        self._touch()

    def clip_planes(self, bounds=None) -> tuple[float, float]:
        if not self.auto_clip:
            return self.near, self.far
        near, far = fitted_near_far(self.view_matrix(), bounds)
        if self.projection == "orthographic":
            near = min(near, 0.0) if bounds is not None else -far
            near = near if near != 0 else -1e-3
        if self.projection != "orthographic":
            near = max(near, far * 1e-4)
        return near, far

    def _touch(self) -> None:
        self.version += 1

    # editing ----------------------------------------------------------------------------
    def set_clip(self, near: float, far: float) -> None:
        if self.projection != "orthographic" and near <= 0:
            raise ValueError(f"near must be > 0 for a {self.projection} projection, got {near:g}")
        if far == near:
            raise ValueError(f"far == near ({near:g})")
        self.near, self.far, self.auto_clip = float(near), float(far), False
        self._touch()

    def set_fovy(self, fovy: float) -> None:
        if not 1.0 <= fovy <= 179.0:
            raise ValueError(f"field of view must be between 1 and 179 degrees, got {fovy:g}")
        self.fovy = float(fovy)
        self._touch()

    def set_projection(self, kind: str, aspect: float = 1.0, bounds=None) -> None:
        """Switch projection.  Going to ``frustum`` keeps the picture: near and far are fixed
        where they are fitted now, and left/right/bottom/top (at the near plane, as glFrustum
        takes them) come from the field of view and ``aspect``."""
        if kind not in ("perspective", "orthographic", "frustum"):
            raise ValueError(f"unknown projection {kind!r}")
        if kind == "frustum" and self.projection != "frustum":
            if self.projection == "orthographic":
                self.projection = "perspective"
            near, far = self.clip_planes(bounds)
            t = near * math.tan(math.radians(self.fovy) / 2)
            self.frustum = (-t * aspect, t * aspect, -t, t)
            self.near, self.far, self.auto_clip = near, far, False
        self.projection = kind
        self._touch()

    def set_frustum(self, l, r, b, t) -> None:
        if l == r or b == t:
            raise ValueError("frustum: left == right or bottom == top")
        self.frustum = (float(l), float(r), float(b), float(t))
        self._touch()

    def orbit(self, dx: float, dy: float) -> None:
        """Drag by (dx, dy) pixels: 0.4 degrees a pixel."""
        self.yaw = (self.yaw - 0.4 * dx) % 360.0
        self.pitch = float(np.clip(self.pitch + 0.4 * dy, -89.9, 89.9))
        self._touch()

    def units_per_pixel(self, height: int) -> float:
        return 2.0 * self.distance * math.tan(math.radians(self.fovy) / 2) / max(height, 1)

    def pan(self, dx: float, dy: float, height: int) -> None:
        """Drag by pixels: what is at the target follows the cursor."""
        right, up, _ = self.basis()
        k = self.units_per_pixel(height)
        self.target = self.target - right * dx * k + up * dy * k
        self._touch()

    def zoom(self, steps: float, ndc=(0.0, 0.0), aspect: float = 1.0) -> None:
        """Wheel steps (positive = in), towards the point under the cursor at ``ndc``."""
        factor = 0.85 ** steps
        right, up, _ = self.basis()
        h = self.distance * math.tan(math.radians(self.fovy) / 2)
        under = self.target + right * ndc[0] * h * aspect + up * ndc[1] * h
        self.target = under + (self.target - under) * factor
        self.distance = max(self.distance * factor, 1e-4)
        self._touch()

    def frame(self, bounds, aspect: float = 1.0, margin: float = 1.15) -> None:
        """Fit ``bounds`` (``[[min], [max]]``) in view, keeping the direction.

        The bounding sphere fits both the vertical and the horizontal field of view (a narrow
        viewport backs off further), the orthographic extents, or the narrowest side of the
        frustum; ``aspect`` is the viewport's width / height."""
        if bounds is None:
            return
        lo, hi = np.asarray(bounds, dtype=np.float64)
        self.target = (lo + hi) / 2
        r = margin * max(float(np.linalg.norm(hi - lo)) / 2, 1e-3)
        aspect = max(float(aspect), 1e-6)
        half_y = math.radians(self.fovy) / 2
        if self.projection == "orthographic":  # half height h = distance * tan(fovy / 2)
            self.distance = r / min(1.0, aspect) / math.tan(half_y)
        else:
            if self.projection == "frustum":
                near = max(self.near, 1e-9)
                sides = [s for s in (-self.frustum[0], self.frustum[1], -self.frustum[2], self.frustum[3])]
                half = math.atan(max(min(sides), 1e-6) / near)
            else:
                half = min(half_y, math.atan(math.tan(half_y) * aspect))
            self.distance = r / math.sin(half)
        self._touch()

    def preset(self, name: str) -> None:
        self.yaw, self.pitch = PRESETS[name]
        self.pitch = float(np.clip(self.pitch, -89.9, 89.9))
        self._touch()

    def look_from(self, eye, center) -> None:
        """Place the orbit camera at ``eye`` looking at ``center`` (e.g. a scene camera)."""
        d = np.asarray(eye, dtype=np.float64) - np.asarray(center, dtype=np.float64)
        dist = float(np.linalg.norm(d))
        if dist < 1e-9:
            raise ValueError("look_from: eye and center are the same point")
        self.target = np.asarray(center, dtype=np.float64)
        self.distance = dist
        d /= dist
        self.pitch = math.degrees(math.asin(np.clip(d[1], -1, 1)))
        self.yaw = math.degrees(math.atan2(d[0], d[2])) % 360.0
        self.pitch = float(np.clip(self.pitch, -89.9, 89.9))
        self._touch()

    # the course's keys and fly mode ------------------------------------------------------
    def nudge(self, dx: int, dy: int) -> None:
        """Arrow keys: move the view a tenth of the visible height, like the course's offsets."""
        step = 0.1 * self.distance * math.tan(math.radians(self.fovy) / 2) * 2
        right, up, _ = self.basis()
        self.target = self.target - right * dx * step - up * dy * step
        self._touch()

    def widen(self, degrees: float) -> None:
        """``s`` widens (+1), ``a`` narrows (-1); kept inside (0, 180) like the course's setFOV."""
        self.fovy = float(np.clip(self.fovy + degrees, 1.0, 179.0))
        self._touch()

    def fly_move(self, forward: float, strafe: float, rise: float = 0.0) -> None:
        right, up, back = self.basis()
        step = max(self.distance, 1.0) * 0.05
        move = (-back * forward + right * strafe + np.array([0, 1.0, 0]) * rise) * step
        self.target = self.target + move
        self._touch()

    def fly_look(self, dx: float, dy: float) -> None:
        """Turn the eye in place: the target swings round the eye.  Dragging up (``dy < 0``)
        looks up and dragging right looks right, as in Blender's walk mode."""
        eye = self.eye
        self.yaw = (self.yaw - 0.2 * dx) % 360.0
        self.pitch = float(np.clip(self.pitch + 0.2 * dy, -89.9, 89.9))  # pitch: eye above target
        self.target = eye - self.distance * self._dir()
        self._touch()
